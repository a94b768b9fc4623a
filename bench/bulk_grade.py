"""How fast the bulk grader grades answer arrays, and what a soak costs per 10^9 cases.

    python -m bench.bulk_grade [--family sphere/random] [--sizes 100000 1000000] [--rounds 3]
                               [--core-hour-cost 0.05]

One core, one process: conformance.bulk.grade.fold (the vectorized statuses, the tolerance
multiples, the errors in ulps and the outcomes matched, folded into a mergeable State) on
synthetic columns — the fresh cases of `--family` built by the exact generator
(columns.fresh_columns), repeated to each size with their outcome rows renumbered — and
answers that are their exact answers rounded once (every case passes: the grading alone is
timed, no failure goes to the runner).  The median rate over the rounds is printed, and
from it the core-hours and the cost of grading 10^9 cases at `--core-hour-cost` (a price
per core-hour: the reader's, not measured).  Generating the cases is not timed here: it is
the draw's (bench of the bulk lane); a soak's cost is the draw's plus this.
"""
import argparse
import statistics
import time

import numpy as np

from conformance.bulk import columns as bulk_columns
from conformance.bulk import grade

BASE = 1000
"""Fresh cases drawn by the exact generator, then repeated to each size."""


def synthetic(family, size, seed=1):
    """Columns of `size` cases: BASE fresh cases of `family` repeated, their serials 1..size."""
    base = bulk_columns.fresh_columns(family, seed, np.arange(1, BASE + 1), "binary64")
    times = -(-size // BASE)
    k = np.arange(times)
    outcomes = {name: np.tile(c, times) for name, c in base.outcomes.items()}
    outcomes["case"] = (base.outcomes["case"][None, :] + BASE * k[:, None]).ravel()
    keep = outcomes["case"] < size
    outcomes = {name: c[keep] for name, c in outcomes.items()}
    cut = lambda table: {name: np.tile(c, times)[:size] for name, c in table.items()}
    return bulk_columns.Columns(base.operation, family, "binary64", seed,
                                np.arange(1, size + 1, dtype=np.int64), cut(base.inputs),
                                cut(base.expected), outcomes, base.ids_of, np.tile(base.flags, times)[:size])


def rate(columns, answers, rounds):
    seconds = []
    for _ in range(rounds):
        start = time.perf_counter()
        state = grade.fold(columns, answers)
        seconds.append(time.perf_counter() - start)
    assert state.report.failures == 0, "the exact answers rounded once must all pass"
    return len(columns) / statistics.median(seconds)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--family", default="sphere/random")
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--core-hour-cost", type=float, default=None,
                        help="a price per core-hour, to print the cost of 10^9 cases")
    args = parser.parse_args(argv)
    for size in args.sizes:
        columns = synthetic(args.family, size)
        answers = {name: np.asarray(c) for name, c in columns.expected.items()}
        r = rate(columns, answers, args.rounds)
        hours = 1e9 / r / 3600
        cost = (f", {args.core_hour_cost * hours:.2f} at {args.core_hour_cost:g} a core-hour"
                if args.core_hour_cost is not None else "")
        print(f"{args.family}: N = {size}: {r / 1e6:.2f} M cases/s graded on one core "
              f"(median of {args.rounds}); 10^9 cases: {hours:.3f} core-hours{cost}")


if __name__ == "__main__":
    main()

"""How fast the bulk grader grades answer arrays, and what a soak costs per 10^9 cases.

    python -m bench.bulk_grade [--family sphere/random] [--sizes 100000 1000000] [--rounds 3]
                               [--soak 2000] [--core-hour-cost PRICE]

One core, one process: conformance.bulk.grade.fold (the vectorized statuses, the tolerance
multiples, the errors in ulps and the outcomes matched, folded into a mergeable State) on
synthetic columns — the fresh cases of `--family` built by the exact generator
(columns.fresh_columns), repeated to each size with their outcome rows renumbered — and
answers that are their exact answers rounded once (every case passes: the grading alone is
timed, no failure goes to the runner).  The median rates over the rounds are printed, by
the wall clock and by the process's CPU time (a shared machine's wall clock counts the
other processes' turns), and from the CPU rate the core-hours and the cost of grading 10^9
cases at `--core-hour-cost` (a price per core-hour: the reader's, not measured).

`--soak N` also times one whole shard of a bulk soak in this process (conformance.bulk.soak.
grade_shard: the draw of N fresh cases, the stable kernel below on their input columns, the
grading), which is what a worker of a cluster does per case: its rate, one core's, gives the
core-hours of 10^9 cases on any number of workers (spec/11, "A soak on a cluster").  The draw
is the soak's default, soak.fresh_at (the exact generator, case by case), or `--draw`
(conformance.bulk.soak:bulk_draw: the bulk draw, its fast path where it has one).
"""
import argparse
import statistics
import time

import numpy as np

from conformance.bulk import columns as bulk_columns
from conformance.bulk import grade, soak
from conformance.bulk.kernels import sphere, vector

BASE = 1000
"""Fresh cases drawn by the exact generator, then repeated to each size."""


def stable(inputs):
    """An array kernel on the sphere's input columns: the stable formulation (spec/05) at
    binary64, through conformance/bulk/kernels (the implementation under test of a soak)."""
    P = np.stack([inputs[f"origin{i}"] for i in range(3)], axis=1)
    D = np.stack([inputs[f"direction{i}"] for i in range(3)], axis=1)
    C = np.stack([inputs[f"center{i}"] for i in range(3)], axis=1)
    unit = inputs["normalize"] == 1
    if unit.any():
        D[unit] = vector.normalize(D[unit])
    count, t1, t2 = sphere.intersections_stable(P, D, C, inputs["radius"])
    return {"kind": np.zeros(len(count), dtype=np.int64), "count": np.asarray(count, dtype=np.int64),
            "value0": np.asarray(t1, dtype=np.float64), "value1": np.asarray(t2, dtype=np.float64)}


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
    """(cases a second by the wall clock, by this process's CPU time): medians over `rounds`
    (on a shared machine the wall clock counts the other processes' turns too)."""
    wall, cpu = [], []
    for _ in range(rounds):
        start, started = time.perf_counter(), time.process_time()
        state = grade.fold(columns, answers)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - started)
    assert state.report.failures == 0, "the exact answers rounded once must all pass"
    return len(columns) / statistics.median(wall), len(columns) / statistics.median(cpu)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--family", default="sphere/random")
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--core-hour-cost", type=float, default=None,
                        help="a price per core-hour, to print the cost of 10^9 cases")
    parser.add_argument("--soak", type=int, default=0, metavar="N",
                        help="also time one soak shard of N sphere/random cases (draw, kernel, grade)")
    parser.add_argument("--draw", default=None, metavar="MODULE:FUNCTION",
                        help="the shard's draw (default: the exact generator's fresh cases; "
                             "conformance.bulk.soak:bulk_draw: the bulk cases)")
    args = parser.parse_args(argv)
    for size in args.sizes:
        columns = synthetic(args.family, size)
        answers = {name: np.asarray(c) for name, c in columns.expected.items()}
        r, cpu = rate(columns, answers, args.rounds)
        print(f"{args.family}: N = {size}: {r / 1e6:.2f} M cases/s graded on one core "
              f"({cpu / 1e6:.2f} M/s of CPU time; medians of {args.rounds}); "
              f"{per_billion(cpu, args.core_hour_cost)}")
    if args.soak:
        start, started = time.perf_counter(), time.process_time()
        soak.grade_shard("sphere/random", 1, 1, args.soak, "binary64", stable, args.draw)
        r = args.soak / (time.perf_counter() - start)
        cpu = args.soak / (time.process_time() - started)
        drawn = args.draw or "exact-generator"
        print(f"soak shard ({drawn} draw, stable kernel, grading): N = {args.soak}: "
              f"{r:,.0f} cases/s on one core ({cpu:,.0f}/s of CPU time); "
              f"{per_billion(cpu, args.core_hour_cost)}")


def per_billion(rate_, core_hour_cost):
    """What 10^9 cases cost at `rate_` cases a second on one core: core-hours, and a price."""
    hours = 1e9 / rate_ / 3600
    cost = (f", {core_hour_cost * hours:,.2f} at {core_hour_cost:g} a core-hour"
            if core_hour_cost is not None else "")
    return f"10^9 cases: {hours:,.3f} core-hours{cost}"


if __name__ == "__main__":
    main()

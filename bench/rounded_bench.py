"""What rounding once costs: the numpy rounds-once evaluator beside the stable one, in one run.

    python -m bench.rounded_bench [--rays N] [--rounds R] [--error-rays M]

Times conformance.bulk.kernels.rounds_once (spec/15-rounding-once.md) and conformance.bulk.kernels's lab and
stable evaluators on the benchmark's well-conditioned rays (bench/cases.py),
interleaved round by round as bench.measure.time_rounds does, and prints each
method's throughput and the ratios rounds-once / stable at each precision
(median and range of the per-round ratios), the error of each against exact
roots on a sample (max / p99 / median ulp), and the share of rays each rung
of the rounds-once evaluator settled, per family.  A measurement, not a test:
the lead wires the method into bench.run later.
"""
import argparse
from types import SimpleNamespace

import numpy as np

from conformance.bulk import kernels as batch
from . import cases, measure
from conformance.bulk.kernels import rounds_once


def methods(group):
    """(name, precision, run) for every method timed: each returns the closest t, NaN for a miss."""
    P, D, C, r = group.P, group.D, group.center, group.radius

    def closest(result):
        count, t1, _ = result
        return np.where(count > 0, t1.astype(np.float64), np.nan)
    return [
        ("numpy-lab-32", "binary32", lambda: closest(batch.intersections_naive(P, D, C, r, np.float32))),
        ("numpy-stable-32", "binary32", lambda: closest(batch.intersections_stable(P, D, C, r, np.float32))),
        ("numpy-rounded-32", "binary32", lambda: closest(rounds_once.intersections_binary32(P, D, C, r, False))),
        ("numpy-lab-64", "binary64", lambda: closest(batch.intersections_naive(P, D, C, r, np.float64))),
        ("numpy-stable-64", "binary64", lambda: closest(batch.intersections_stable(P, D, C, r, np.float64))),
        ("numpy-rounded-64", "binary64", lambda: closest(rounds_once.intersections_binary64(P, D, C, r, False))),
    ]


def rung_shares(group):
    """Per precision, the share of the group's rays each rung settled."""
    out = {}
    for precision in ("binary32", "binary64"):
        _, rung = rounds_once.solve(group.P, group.D, group.center, group.radius, False, precision)
        out[precision] = {name: float((rung == code).mean()) for code, name in enumerate(rounds_once.RUNGS)}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rays", type=int, default=10 ** 6)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--error-rays", type=int, default=3000)
    args = parser.parse_args(argv)

    group = cases.family("well-conditioned", args.rays)[0]
    timed = methods(group)
    states = {name: None for name, _, _ in timed}
    runs = [SimpleNamespace(name=name, run=lambda _, f=f: f()) for name, _, f in timed]
    seconds = measure.time_rounds(runs, states, args.rounds)
    counts = {name: len(group.P) for name in states}
    print(f"{len(group.P):,} well-conditioned rays, {args.rounds} interleaved rounds")
    for name in states:
        print(f"  {name:18s} {counts[name] / np.median(seconds[name]) / 1e6:8.2f} M rays/s")
    for a, b in [("numpy-rounded-32", "numpy-stable-32"), ("numpy-rounded-64", "numpy-stable-64"),
                 ("numpy-stable-32", "numpy-lab-32"), ("numpy-stable-64", "numpy-lab-64")]:
        q = measure.ratio(seconds, counts, a, b)
        print(f"  {a} / {b}: {q['median']:.3f} [{q['min']:.3f} … {q['max']:.3f}]")

    sample = cases.family("well-conditioned", args.error_rays, seed=7)[0]
    t, kappa = measure.expected(sample)
    print(f"errors on {len(sample.P):,} of them against exact roots (max / p99 / median ulp):")
    for name, precision, run in methods(sample):
        s = measure.errors(run(), t, kappa, precision)
        print(f"  {name:18s} {s['max_ulps']:.3f} / {s['p99_ulps']:.3f} / {s['median_ulps']:.3f}"
              f"  wrong verdicts {s['wrong_verdict']}")

    print("rays settled by each rung (binary64 / double-word / exact):")
    for name in cases.FAMILIES:
        shares = rung_shares(cases.family(name, args.error_rays)[0]) if name != "far-sphere" else \
            rung_shares(_merged(cases.family(name, args.error_rays)))
        cells = "; ".join(f"{p}: " + " / ".join(f"{100 * v:.2f} %" for v in s.values())
                          for p, s in shares.items())
        print(f"  {name:18s} {cells}")


def _merged(groups):
    """One group of many spheres' rays (each ray paired with its own sphere)."""
    P = np.concatenate([g.P for g in groups])
    D = np.concatenate([g.D for g in groups])
    C = np.concatenate([np.broadcast_to(g.center, g.P.shape) for g in groups])
    r = np.concatenate([np.full(len(g.P), g.radius) for g in groups])
    return SimpleNamespace(P=P, D=D, center=C, radius=r)


if __name__ == "__main__":
    main()

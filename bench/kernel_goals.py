"""Issue 21's four speed goals, measured side by side in one process.

    python -m bench.kernel_goals [--rays N] [--rounds R]

Times, interleaved round by round (bench.measure.time_rounds), on the
benchmark's well-conditioned binary32 rays at a unit sphere (bench/cases.py):
the rounds-once binary32 and binary64 kernels (conformance.bulk.kernels.
jit_rounds_once), the stable binary32 and binary64 kernels
(conformance.bulk.kernels.jit), Mitsuba's llvm_ad_rgb sphere, the stable
binary32 kernel as it was at commit 08268bc (batch/jit.py, read from git
and loaded beside today's), and the memory-bound ceilings
(bench.methods.Stream).  It grades today's stable binary32 kernel on the
committed vectors (its failing cases are part of one goal) and prints each
goal of bench.goals.kernel_goals met or missed, with the median of the
per-round ratios and their range.  The machine may be shared: the numbers
are one run's.
"""
import argparse

import numpy as np

from . import cases, goals, measure, run
from .methods import BEFORE, Jit, JitBefore, JitRounded, MitsubaLLVM, Stream


def methods():
    return [JitRounded("binary32"), Jit("stable", "binary32"), MitsubaLLVM(),
            JitBefore(), JitRounded("binary64"),
            Jit("stable", "binary64"), Stream("binary32"), Stream("binary64")]


def measure_goals(n_rays, rounds, per_family=20):
    chosen = methods()
    [group] = cases.family("well-conditioned", n_rays)
    states, counts = {}, {}
    for m in chosen:
        states[m.name] = m.prepare(group)
        counts[m.name] = len(m.rays(group)[0])
    seconds = measure.time_rounds(chosen, states, rounds)
    graded = run.accuracy_vectors([m for m in chosen if m.name == "jit-stable-32"], per_family)
    failing = goals.failing(graded["jit-stable-32"]["all"]) if graded else None
    return goals.kernel_goals(seconds, counts, failing, BEFORE), seconds, counts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rays", type=int, default=10 ** 6)
    parser.add_argument("--rounds", type=int, default=9)
    args = parser.parse_args(argv)
    rows, seconds, counts = measure_goals(args.rays, args.rounds)
    print(f"{args.rays:,} well-conditioned binary32 rays, {args.rounds} interleaved rounds; "
          "rays/s, median over rounds [range]:")
    for name, s in seconds.items():
        rates = [counts[name] / x for x in s]
        print(f"  {name:28} {measure.per_second(float(np.median(rates)))}  "
              f"[{measure.per_second(min(rates))} ... {measure.per_second(max(rates))}]")
    print("goals (median of the per-round ratios [range]):")
    for line in goals.lines(rows):
        print(line)


if __name__ == "__main__":
    main()

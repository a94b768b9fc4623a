"""What the peers' bulk kernels cost: their rates, and the core-hours of 10^8 cases.

    python -m bench.peer_rates [--count 20000] [--seed 2026]

For each peer kernel of bench/bulk_kernels.py (Mitsuba's sphere, Embree through trimesh) on
the families it is graded on (RUNS), at binary32: the kernel alone on `--count` drawn cases
(its second call: the first compiles Dr.Jit's kernels and imports the peer), and one soak
shard in this process (conformance.bulk.soak.grade_shard: the bulk draw, the kernel, the
grading — each failure graded by the runner itself, about a millisecond), which is what a
worker does per case; from the shard's rate by the process's CPU time, the core-hours of
10^8 cases.  A shared machine's clocks are noisy: the rates are an order of magnitude, not
a benchmark's goal, and the run is not part of `make`.
"""
import argparse
import sys
import time

from conformance.bulk import api, soak

from bench import bulk_kernels

RUNS = (("sphere/random", "mitsuba32", 1), ("sphere/far-sphere", "mitsuba32", 1),
        ("plane/beam", "embree32", 1), ("plane/beam", "plane32", 1))
"""(family, kernel of bench.bulk_kernels, first serial): the peers, and the project's stable
plane on plane/beam beside Embree (the family itself is no cause of a failure)."""
TARGET = 10 ** 8


def rates(family, kernel, count, seed, first=1):
    """{kernel, shard, core_hours}: the kernel's cases/s alone and a soak shard's (wall and
    CPU), and the CPU core-hours of TARGET cases at the shard's rate."""
    function = getattr(bulk_kernels, kernel)
    columns = api.draw(family, count, seed=seed, precision="binary32", start=first)
    function(columns.inputs)
    wall, cpu = time.perf_counter(), time.process_time()
    function(columns.inputs)
    alone = count / (time.perf_counter() - wall), count / (time.process_time() - cpu)
    wall, cpu = time.perf_counter(), time.process_time()
    soak.grade_shard(family, seed, first, first + count - 1, "binary32",
                     f"bench.bulk_kernels:{kernel}", soak.default_draw(family))
    shard = count / (time.perf_counter() - wall), count / (time.process_time() - cpu)
    return {"kernel": alone, "shard": shard, "core_hours": TARGET / shard[1] / 3600}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.peer_rates",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=20000, help="cases per run")
    parser.add_argument("--seed", type=int, default=2026)
    args = parser.parse_args(argv)
    for family, kernel, first in RUNS:
        r = rates(family, kernel, args.count, args.seed, first)
        print(f"{family} {kernel}, {args.count:,} cases: kernel {r['kernel'][0]:,.0f} cases/s "
              f"(CPU {r['kernel'][1]:,.0f}); shard {r['shard'][0]:,.0f} cases/s (CPU "
              f"{r['shard'][1]:,.0f}): 10^8 cases {r['core_hours']:.1f} core-hours", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""What the stable kernel's time goes to: Dr.Jit throughput with parts swapped out.

    python -m bench.profile [--rays 1000000] [--rounds 7] [--threads N]

Not an evaluator: each variant replaces one part of batch.jit's stable
kernel by a cheaper one that gives different bits — the power-of-two
scalings by nothing, the division h = b/2a and the square root of l.l by
products — to measure how much of the cost each part is, beside the lab's
kernel.  Writes build/bench/profile.json, which `make report` puts in the
report's tables (bench/report/tables.py).
"""
import argparse
import json
from pathlib import Path

import numpy as np

from conformance.files import write_atomically

from . import cases, measure
from conformance.bulk.kernels import jit
from .methods import Jit

OUT = Path("build/bench/profile.json")


def _one(self, k):
    return self.Float(1.0)


def _roots_fewer_divisions(T, D, f, r):
    a = jit.dot(D, D)
    b = 2.0 * jit.dot(f, D)
    c = jit.dot(f, f) - r * r
    h = b * a                              # in place of b / (2a)
    l = (f[0] - D[0] * h, f[1] - D[1] * h, f[2] - D[2] * h)
    squares = jit.dot(l, l)
    return (*jit.finish_roots(a, b, c, h, r, squares), squares)   # l.l in place of |l|


def _no_guard(T, *args):
    return []


CHEAP = {"Types.pow2_normal": _one, "roots": _roots_fewer_divisions}
VARIANTS = {
    "stable (as shipped)": {},
    "stable, no flush guard": {"_flush_safe": _no_guard},
    "stable, no scaling products": {"Types.pow2_normal": _one},
    "stable, one division and one sqrt fewer": {"roots": _roots_fewer_divisions},
    "stable, both": CHEAP,
}


class Variant(Jit):
    def __init__(self, name, patch, precision):
        super().__init__("stable", precision)
        self.name, self.patch = f"{name}, {precision}", patch

    def run(self, state):
        def target(name):
            return (jit.Types, name[6:]) if name.startswith("Types.") else (jit, name)
        saved = {k: getattr(*target(k)) for k in self.patch}
        for k, f in self.patch.items():
            setattr(*target(k), f)
        try:
            return super().run(state)
        finally:
            for k, f in saved.items():
                setattr(*target(k), f)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.profile", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rays", type=int, default=10 ** 6)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--threads", type=int, default=None,
                        help="Dr.Jit's thread count for the run (default: Dr.Jit's own; "
                             "make report uses 1: on a shared machine a kernel on two "
                             "threads waits for the slower, and the parts' costs drown)")
    args = parser.parse_args(argv)
    import drjit as dr
    threads = dr.thread_count()
    if args.threads is not None:
        dr.set_thread_count(args.threads)
    try:
        return _run(args)
    finally:
        dr.set_thread_count(threads)


def _run(args):
    [group] = cases.family("well-conditioned", args.rays)
    methods = []
    for precision in ("binary32", "binary64"):
        methods += [Variant(name, patch, precision) for name, patch in VARIANTS.items()]
        lab = Jit("naive", precision)
        lab.name = f"lab, {precision}"
        methods.append(lab)
    states = {m.name: m.prepare(group) for m in methods}
    seconds = measure.time_rounds(methods, states, args.rounds)
    rate = {name: args.rays / float(np.median(s)) for name, s in seconds.items()}
    counts = {m.name: args.rays for m in methods}
    lab = {p: f"lab, {p}" for p in ("binary32", "binary64")}
    ratios = {}
    for m in methods:
        r = ratios[m.name] = measure.ratio(seconds, counts, lab[m.precision], m.name)
        print(f"{m.name:40} {rate[m.name] / 1e6:8.1f} M rays/s   lab / this: "
              f"{r['median']:.2f} [{r['min']:.2f} ... {r['max']:.2f}]")
    import drjit as dr
    write_atomically(args.out, json.dumps({"rays": args.rays, "rounds": args.rounds,
                                           "threads": dr.thread_count(),
                                           "variants": list(VARIANTS), "rays_per_second": rate,
                                           "lab_over": ratios}, indent=1))
    return rate


if __name__ == "__main__":
    main()

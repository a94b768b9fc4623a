"""What the stable kernel's time goes to: Dr.Jit throughput with parts swapped out.

    python -m bench.profile [--rays 1000000] [--rounds 7]

Not an evaluator: each variant replaces one step of batch.jit's stable
kernel by a cheaper one that gives different bits — the power-of-two
scalings of D and of (f, r) by nothing, the full-range unscaling by a plain
ldexp — to measure how much
of the cost each step is, beside the lab's kernel.  Writes
build/bench/profile.json.
"""
import argparse
import json
import os
from pathlib import Path

import numpy as np

from batch import jit

from . import cases, measure
from .methods import Jit

OUT = Path("build/bench/profile.json")


def _no_split(T, v):
    return v, jit.llvm.Int(0)


def _no_sphere_scaling(T, f, r):
    return f, r, jit.llvm.Int(0)


def _plain_ldexp(self, v, k):
    return self.ldexp(v, k)


CHEAP = {"_split_exponent": _no_split,
         "_scale_sphere": _no_sphere_scaling, "Types.ldexp_any": _plain_ldexp}
VARIANTS = {
    "stable (as shipped)": {},
    "stable, no split of D": {"_split_exponent": _no_split},
    "stable, no scaling of f and r": {"_scale_sphere": _no_sphere_scaling},
    "stable, unscale by a plain ldexp": {"Types.ldexp_any": _plain_ldexp},
    "stable, all three": CHEAP,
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
    args = parser.parse_args(argv)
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
    for m in methods:
        r = measure.ratio(seconds, counts, lab[m.precision], m.name)
        print(f"{m.name:40} {rate[m.name] / 1e6:8.1f} M rays/s   lab / this: "
              f"{r['median']:.2f} [{r['min']:.2f} ... {r['max']:.2f}]")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp")
    tmp.write_text(json.dumps({"rays": args.rays, "rays_per_second": rate}, indent=1))
    os.replace(tmp, args.out)
    return rate


if __name__ == "__main__":
    main()

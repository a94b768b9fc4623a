"""How fast the generator computes exact expected values, and how that scales with N.

    python -m bench.generator [--sizes 1000 10000 100000] [--json PATH]

One run, one core, every method on the same cases, side by side:

* exact (count, t1, t2) — conformance.generator.sphere.sphere_roots, the
  integer path: an isqrt bracket rounded by two integer divisions per root,
  exact.Value when a bracket straddles a rounding boundary;
* + points and normals — solve_sphere, six more roundings per root;
* whole case — sphere_case: the above plus tolerances and outcomes;
* Fraction + mpmath — the direct approach (exact rationals up to the square
  root, mpmath at 200 bits after it), the baseline the issue quotes.

Cases are drawn as the soak mode draws them (random, far spheres, both far
from the origin, grazing), inputs built before any timing starts.  Rates are
cases per second of wall time (time.perf_counter); the JSON goes under
build/, never to a committed path.  The cost-growth figure's generation
curve (bench.sweeps) is `growth` here: the generator is timed in this
module only.
"""
import argparse
import json
import random
import time
from fractions import Fraction
from pathlib import Path

import mpmath

from conformance.files import write_atomically
from conformance.generator.soak import draw
from conformance.generator.sphere import solve_sphere, sphere_case, sphere_roots

OUT = Path("build/bench/generator.json")


def fraction_mpmath(P, D, C, r, normalize):
    """The direct approach: Fractions to the discriminant, mpmath after it."""
    P, D, C, r = [Fraction(x) for x in P], [Fraction(x) for x in D], [Fraction(x) for x in C], Fraction(r)
    f = [P[i] - C[i] for i in range(3)]
    a = sum(x * x for x in D)
    b = sum(f[i] * D[i] for i in range(3))
    c = sum(x * x for x in f) - r * r
    disc = b * b - a * c
    if disc < 0:
        return 0, -1.0, -1.0
    with mpmath.workprec(200):
        root = mpmath.sqrt(mpmath.mpf(disc.numerator) / disc.denominator)
        scale = mpmath.sqrt(mpmath.mpf(a.numerator) / a.denominator) if normalize else 1
        mb, ma = mpmath.mpf(b.numerator) / b.denominator, mpmath.mpf(a.numerator) / a.denominator
        ts = [float((-mb - root) / ma * scale), float((-mb + root) / ma * scale)]
    valid = [t for t in ts if t >= 0]
    return len(valid), (valid + [-1.0, -1.0])[0], (valid + [-1.0, -1.0])[1]


def whole_case(c):
    return sphere_case("bench", "", c[0], c[1], c[4], c[2], c[3])


METHODS = [("exact (count, t1, t2)", lambda c: sphere_roots(*c), None),
           ("+ points and normals", lambda c: solve_sphere(*c), None),
           ("whole case (tolerances, outcomes)", whole_case, 10_000),
           ("Fraction + mpmath (baseline)", lambda c: fraction_mpmath(*c), 10_000)]


def cases(n, seed=0):
    """n sphere inputs (P, D, C, r, normalize), drawn as the soak mode draws them."""
    rand = random.Random(f"scenery/bench/{seed}")
    out = []
    for _ in range(n):
        kind, P, D, C, r, normalize = draw(rand)
        out.append((P, D, C, r, normalize))
    return out


def seconds(fn, batch):
    """Wall seconds of fn over every case of the batch, on one core."""
    start = time.perf_counter()
    for c in batch:
        fn(c)
    return time.perf_counter() - start


def growth(counts):
    """Seconds to build n whole sphere cases, for each n of counts (the cost-growth
    figure of bench.sweeps: linear in n if every case costs the same)."""
    drawn = cases(max(counts))
    return {"cases": list(counts), "seconds": [seconds(whole_case, drawn[:n]) for n in counts]}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.generator",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10_000, 100_000])
    parser.add_argument("--json", type=Path, default=OUT, help=f"results file (default {OUT})")
    args = parser.parse_args(argv)
    rows = []
    all_cases = cases(max(args.sizes))
    for name, fn, limit in METHODS:
        for n in args.sizes:
            if limit is not None and n > limit:
                continue
            rows.append({"method": name, "cases": n, "rate": n / seconds(fn, all_cases[:n])})
    base = {r["cases"]: r["rate"] for r in rows if r["method"].startswith("Fraction")}
    print(f"{'method':36} {'cases':>8} {'cases/s':>10}  vs baseline")
    for r in rows:
        ratio = f"{r['rate'] / base[r['cases']]:6.1f}x" if r["cases"] in base else "      -"
        print(f"{r['method']:36} {r['cases']:8d} {r['rate']:10.0f}  {ratio}")
    goal = [r for r in rows if r["method"].startswith("exact")]
    print(f"exact expected values: {min(r['rate'] for r in goal):.0f} ... "
          f"{max(r['rate'] for r in goal):.0f} cases/s on one core (goal 100000)")
    write_atomically(args.json, json.dumps({"rows": rows}, indent=1) + "\n")
    print(f"wrote {args.json}")
    return rows


if __name__ == "__main__":
    main()

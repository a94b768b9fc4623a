"""How fast the generator computes exact expected values, beside the path it replaced.

    python -m bench.generator [--sizes 1000 10000 100000] [--rounds 3] [--json PATH]

One run, one core, every method on the same cases, side by side, each timed
in interleaved rounds (before, today's, before, today's, ...: a noisy
stretch of the machine slows both alike) and reported as the median rate
over the rounds, with today's over before's as the median of the per-round
ratios:

* exact (count, t1, t2) — conformance.generator.sphere_exact.sphere_roots, the
  integer path: an isqrt bracket rounded by two integer divisions per root,
  exact.Value when a bracket straddles a rounding boundary;
* + points and normals — solve_sphere, six more roundings per root;
* whole case — sphere_case: the above plus tolerances, outcomes and flags
  (the `exact` flag's check included), in one pass (sphere_fast.py);
* Fraction + mpmath — the direct approach (exact rationals up to the square
  root, mpmath at 200 bits after it), the baseline the issue quotes.

"before" is the whole case built part by part — sphere_case(fast=False),
the definitions sphere_fast.py's one pass replaced, still in the generator
and as fast as the path was before it (the roots and the points, whose code
the pass did not change, have no "before"); the run first checks that the
two give identical case records (the JSON text) on every case it times,
and fails on the first that differs.  The goal, bench.goals.generator: at least
50,000 whole sphere cases per second on one core.  Then, where the time of
a whole case goes: the clock read at each fragment heading of
sphere_fast._whole_case (its `# ---- ... ----` lines), the reads' own cost
taken off.

Cases are drawn by conformance.generator.draws.draw (random, far spheres, both far
from the origin, grazing), inputs built before any timing starts.  Rates are
cases per second of wall time (time.perf_counter); the JSON goes under
build/, never to a committed path.  The cost-growth figure's generation
curve (bench.sweeps) is `growth` here: the generator is timed in this
module only.
"""
import argparse
import inspect
import json
import random
import re
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

import mpmath

from conformance.files import write_atomically
from conformance.generator import sphere, sphere_fast
from conformance.generator.draws import draw
from conformance.generator.sphere import sphere_case
from conformance.generator.sphere_exact import solve_sphere, sphere_roots

from . import goals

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


def whole_case_before(c):
    """The same case from the definitions, part by part: the path the one pass replaced."""
    return sphere_case("bench", "", c[0], c[1], c[4], c[2], c[3], fast=False)


WHOLE = "whole case (tolerances, outcomes, flags)"
# (name, before, today's, the largest number of cases timed)
METHODS = [("exact (count, t1, t2)", None, lambda c: sphere_roots(*c), None),
           ("+ points and normals", None, lambda c: solve_sphere(*c), 10_000),
           (WHOLE, whole_case_before, whole_case, 10_000),
           ("Fraction + mpmath (baseline)", None, lambda c: fraction_mpmath(*c), 10_000)]


def cases(n, seed=0):
    """n sphere inputs (P, D, C, r, normalize), drawn by conformance.generator.draws.draw."""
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


def check_identical(batch):
    """Today's sphere_case against the part-by-part definition on every case of the batch:
    the first case whose record differs, or None."""
    for c in batch:
        if json.dumps(whole_case(c)) != json.dumps(whole_case_before(c)):
            return c
    return None


def timed(old, new, batch, rounds):
    """{"before": [rate, ...], "today": [rate, ...]}: cases per second in each round, the
    two timed one after the other in every round."""
    rates = {"before": [], "today": []}
    for _ in range(rounds):
        for key, fn in (("before", old), ("today", new)):
            if fn is not None:
                rates[key].append(len(batch) / seconds(fn, batch))
    return rates


def spread(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


# ---- where the time of a whole case goes -------------------------------------

HEADING = re.compile(r"^(\s*)# ---- (.+?) ----")


def fragment_copy(insert, name):
    """A copy of sphere_fast (its module namespace, compiled as `name`) with the line
    insert(j, indent) placed before the j-th fragment heading of _whole_case (its
    `# ---- ... ----` lines) and, with j the number of headings, before its last return
    (insert returns None: nothing placed); and the headings' names."""
    out, names, inside = [], [], False
    for line in inspect.getsource(sphere_fast).split("\n"):
        if line.startswith("def "):
            inside = line.startswith("def _whole_case(")
        m = HEADING.match(line) if inside else None
        placed = None
        if m:
            placed = insert(len(names), m.group(1))
            names.append(re.split(r" \(|:", m.group(2))[0])
        elif inside and line.startswith("    return expected"):
            placed = insert(len(names), "    ")
        if placed is not None:
            out.append(placed)
        out.append(line)
    namespace = {"__name__": name, "__package__": "conformance.generator"}
    exec(compile("\n".join(out), f"{sphere_fast.__file__} ({name})", "exec"), namespace)
    return namespace, names


def instrumented():
    """A copy of sphere_fast whose _whole_case reads the clock at each fragment heading and
    before its last return; the reads land in its _MARKS."""
    namespace, names = fragment_copy(lambda j, indent: f"{indent}_MARKS.append(({j}, _clock()))",
                                     "bench.generator._instrumented")
    namespace["_MARKS"], namespace["_clock"] = [], time.perf_counter_ns
    return namespace, names


def stage_costs(batch, rounds=3):
    """[(stage, microseconds per case)] of today's whole case: the narrow test and the call
    (whole_case before its first fragment), each fragment of _whole_case, and the case
    dict sphere_case builds around it; the least over the rounds, each clock read's own
    cost (measured back to back) taken off."""
    ns, names = instrumented()
    marks, clock, fast = ns["_MARKS"], ns["_clock"], ns["whole_case"]
    floated = [(tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, C)), float(r), n)
               for P, D, C, r, n in batch]
    probe = time.perf_counter_ns
    read = min(_read_cost(marks, clock) for _ in range(5))
    best = None
    for _ in range(rounds):
        total = [0] * (len(names) + 1)
        for P, D, C, r, n in floated:
            marks.clear()
            start = probe()
            if fast(P, D, C, r, n) is None or not marks:
                continue
            total[0] += marks[0][1] - start - read
            for (i, a), (_, b) in zip(marks, marks[1:]):
                total[i + 1] += b - a - read
        per_case = [t / len(floated) / 1e3 for t in total]
        best = per_case if best is None else [min(x, y) for x, y in zip(best, per_case)]
    rows = [("the binary32 test and the call (whole_case)", best[0])]
    rows += [(name, us) for name, us in zip(names, best[1:])]
    rows.append(("the case dict (sphere_case)", _dict_cost(floated, rounds)))
    return rows


def _dict_cost(floated, rounds):
    """Microseconds per case of sphere_case around whole_case: sphere_case timed with its
    whole_case answering from a list of its answers, less the list's own cost."""
    answers = [sphere_fast.whole_case(*c) for c in floated]
    saved = sphere.whole_case
    best = None
    try:
        for _ in range(rounds):
            it = iter(answers)
            sphere.whole_case = lambda P, D, C, r, normalize: next(it)
            dressed = seconds(lambda c: sphere_case("bench", "", c[0], c[1], c[4], c[2], c[3]),
                              floated)
            it = iter(answers)
            bare = seconds(lambda c: next(it), floated)
            cost = (dressed - bare) / len(floated) * 1e6
            best = cost if best is None else min(best, cost)
    finally:
        sphere.whole_case = saved
    return max(0.0, best)


def _read_cost(marks, clock, n=2000):
    start = time.perf_counter_ns()
    for i in range(n):
        marks.append((i, clock()))
    cost = (time.perf_counter_ns() - start) / n
    marks.clear()
    return cost


# ---- the run ---------------------------------------------------------------------

def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.generator",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10_000, 100_000])
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    parser.add_argument("--json", type=Path, default=OUT, help=f"results file (default {OUT})")
    args = parser.parse_args(argv)
    all_cases = cases(max(args.sizes))
    whole_sizes = [n for n in args.sizes if n <= 10_000] or [min(args.sizes)]
    checked = all_cases[:max(whole_sizes)]
    differs = check_identical(checked)
    if differs is not None:
        print(f"error: today's sphere case differs from the part-by-part definition's on {differs!r}",
              file=sys.stderr)
        return 1
    print(f"today's whole case is the part-by-part definition's on all {len(checked)} cases "
          "(identical records)")
    rows = []
    for name, old, new, limit in METHODS:
        for n in args.sizes:
            if limit is not None and n > limit:
                continue
            rates = timed(old, new, all_cases[:n], args.rounds)
            row = {"method": name, "cases": n, "rate": statistics.median(rates["today"]),
                   "rates": rates["today"]}
            if rates["before"]:
                row["rate_before"] = statistics.median(rates["before"])
                row["ratio"] = spread([t / b for t, b in zip(rates["today"], rates["before"])])
            rows.append(row)
    base = {r["cases"]: r["rate"] for r in rows if r["method"].startswith("Fraction")}
    print(f"{'method':42} {'cases':>7} {'before/s':>9} {'today/s':>9} {'today/before':>13}"
          f" {'vs baseline':>11}")
    for r in rows:
        ratio = f"{r['ratio']['median']:12.1f}x" if "ratio" in r else f"{'-':>13}"
        vs = f"{r['rate'] / base[r['cases']]:10.1f}x" if r["cases"] in base else f"{'-':>11}"
        old = f"{r['rate_before']:9.0f}" if "rate_before" in r else f"{'-':>9}"
        print(f"{r['method']:42} {r['cases']:7d} {old} {r['rate']:9.0f} {ratio} {vs}")
    goal_row = max((r for r in rows if r["method"] == WHOLE), key=lambda r: r["cases"])
    result_goals = goals.generator(spread(goal_row["rates"]), goal_row["ratio"],
                                   goal_row["cases"])
    print(f"\ngoals (whole sphere cases, {goal_row['cases']} cases, median of {args.rounds} "
          "rounds [range]):")
    for line in goals.lines(result_goals):
        print(f"  {line}")
    stages = stage_costs(all_cases[:min(10_000, max(args.sizes))])
    print("\nwhere a whole case's time goes (us per case, today's path):")
    for name, us in stages:
        print(f"  {us:6.2f}  {name}")
    print(f"  {sum(us for _, us in stages):6.2f}  in all")
    write_atomically(args.json, json.dumps({"rows": rows, "goals": result_goals,
                                            "stages": [{"stage": n, "us": us} for n, us in stages]},
                                           indent=1) + "\n")
    print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

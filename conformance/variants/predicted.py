"""The third table of variants: the lab's C++ build, which must fail exactly where spec/05 predicts.

    python -m conformance.variants.predicted LAB_REPORT.json

(make check-cpp grades the lab build, conformance/clients/cpp, and runs this
on its report.)

spec/05-sphere.md, 'Where the lab's formulas lose accuracy', explains the
lab's errors by rounding in a, b, c and b^2 - 4ac.  This script turns that
into a per-case prediction at binary32: a first-order bound on the error of
the lab's roots (each dot product and sum rounded, as the C++ computes them,
from the inputs as given), compared with the case's tolerance.

* A case *may* fail when the bound reaches the tolerance (R >= 1), or the
  bound exceeds |b^2 - 4ac| (the count itself is undetermined), or one of
  a = D.D, b^2, 4ac, f.f, P.P, C.C, r^2 leaves binary32's range (problem 4).
  A failure anywhere else is UNEXPECTED: the build or a tolerance is wrong.
* Every family generated to provoke one of spec/05's problems (MUST_FAIL)
  must fail somewhere, or the tolerances do not discriminate.
Point_at and error cases use the same formulas in both builds and must not
fail at all.  Planes and normals differ: the stable build forms the plane's
products from frexp mantissas and scales a normal's vector before its length
(spec/04 and spec/01), the lab's build does not, so a plane or normal case
may fail in the lab's build exactly when one of its products, sums or squares
leaves binary32's range — problem 4, range, as for the sphere (lab_range).  The report also labels each failure with the
problems of spec/05 its inputs meet (conformance/runner/diagnose.py):
1 discriminant cancels (L/r >= 5), 2 far from the world origin, 3 origin
near the surface, 4 range.  Exit status 0 when the prediction holds.
"""
import json
import math
import sys
from collections import Counter, defaultdict
from pathlib import Path

from conformance import suite as vectors
from conformance.operations import OPERATIONS, spheres_of
from conformance.precision import BINARY32
from conformance.runner import diagnose

U = BINARY32.u      # the lab's float
MUST_FAIL = {   # families generated to provoke one of spec/05's problems (see the vectors' headers)
    "sphere/far-sphere": 1, "sphere/far-from-origin": 2, "sphere/direction-scale": 4,
    "sphere/huge-radius": 4, "sphere/tiny-radius": 4, "scene/far-room": 2,
    "sphere/range-binary32": 4, "plane/range-binary32": 4, "normal_at/magnitude": 4,
}
NUMBER = {diagnose.DISCRIMINANT: 1, diagnose.FAR_FROM_ORIGIN: 2, diagnose.NEAR_SURFACE: 3, diagnose.RANGE_TAG: 4}


def _dot(x, y):
    return math.fsum(a * b for a, b in zip(x, y))


def _adot(x, y):
    return math.fsum(abs(a * b) for a, b in zip(x, y))


def lab_bound(ray, sphere):
    """(bound ratio per root, count undetermined): the lab formulas' first-order error at binary32.

    Returns (roots, undetermined) with roots = [(t, error bound)] for the
    real roots of the lab's quadratic, computed in binary64 from the inputs.
    """
    P, D, C, r = ray["origin"], ray["direction"], sphere["center"], sphere["radius"]
    if ray["normalize"]:
        D = [x / math.sqrt(_dot(D, D)) for x in D]
    a, ea = _dot(D, D), 3 * U * _dot(D, D)
    b = 2 * (_dot(P, D) - _dot(D, C))
    eb = 6 * U * (_adot(P, D) + _adot(D, C)) + U * abs(b)
    c = _dot(P, P) + _dot(C, C) - 2 * _dot(P, C) - r * r
    ec = 5 * U * (_dot(P, P) + _dot(C, C) + 2 * _adot(P, C) + r * r)
    disc = b * b - 4 * a * c
    ed = 2 * abs(b) * eb + 4 * (a * ec + abs(c) * ea) + 2 * U * (b * b + 4 * abs(a * c))
    roots = []
    if disc > 0:
        sq = math.sqrt(disc)
        es = ed / (2 * sq) + U * sq
        for sign in (-1, 1):
            t = (-b + sign * sq) / (2 * a)
            roots.append((t, (eb + es + U * abs(-b + sign * sq)) / (2 * a) + abs(t) * (ea / a + 2 * U)))
    return roots, ed >= abs(disc)


FLT_MAX, FLT_TINY = float.fromhex("0x1.fffffep127"), 2.0 ** -126


def _leaves_range(*values):
    return any(abs(x) > FLT_MAX or 0 < abs(x) < FLT_TINY for x in values)


def lab_range(inputs):
    """Whether the lab's plane formula, or its normal v/|v| (v = N, or X - C),
    meets a product, sum or square outside binary32's normal range."""
    objects = [inputs, inputs.get("object", {})] + inputs.get("scene", {}).get("objects", [])
    planes = [o["plane"] for o in objects if "plane" in o]
    ray = inputs.get("ray")
    for plane in planes:
        N, d = plane["normal"], plane["distance"]
        if _leaves_range(*(x * x for x in N), _dot(N, N)):
            return True
        if ray is not None:
            P, D = ray["origin"], ray["direction"]
            if ray["normalize"]:
                D = [x / math.sqrt(_dot(D, D)) for x in D]
            if _leaves_range(*(a * b for a, b in zip(P, N)), *(a * b for a, b in zip(D, N)),
                             _dot(P, N), _dot(P, N) + d, _dot(D, N)):
                return True
    point = inputs.get("point")
    for sphere in [o["sphere"] for o in objects if "sphere" in o] if point is not None else []:
        v = [x - c for x, c in zip(point, sphere["center"])]
        if _leaves_range(*v, *(x * x for x in v), _dot(v, v)):
            return True
    return False


def _ratio(roots, intervals):
    """The largest bound / tolerance half-width over the roots that fall in the case's intervals."""
    worst = 0.0
    for t, error in roots:
        for lo, hi in intervals:
            if lo is not None and hi is not None and lo <= t <= hi:
                width = (hi - lo) / 2
                worst = max(worst, error / width if width else math.inf)
    return worst


def may_fail(case, precision):
    """Whether spec/05's analysis allows the lab's formulas to fail this case."""
    if diagnose.RANGE_TAG in diagnose.problems(case, precision) or lab_range(case.input):
        return True
    valid = case.results[precision][0]
    intervals = OPERATIONS[case.operation].layout.form.t_intervals(valid)
    for sphere in spheres_of(case.input):
        roots, undetermined = lab_bound(case.input["ray"], sphere)
        if undetermined or _ratio(roots, intervals) >= 1:
            return True
    return False


def check(report, suite):
    """(ok, lines): the lab build's failures against the prediction."""
    precision = report["precision"]
    failed = {f["id"] for f in report["failures"]}
    rows = defaultdict(lambda: {"cases": 0, "failed": 0, "may": 0, "why": Counter()})
    unexpected = []
    for case in suite.select(precision):
        row = rows[case.group]
        row["cases"] += 1
        if OPERATIONS[case.file].errors_only or not (spheres_of(case.input) or lab_range(case.input)):
            if case.id in failed:
                unexpected.append((case.id, "the lab's sphere formulas are not involved"))
            continue
        possible = may_fail(case, precision)
        row["may"] += possible
        if case.id in failed:
            row["failed"] += 1
            why = {NUMBER[t] for t in diagnose.problems(case, precision)}
            row["why"].update(why | ({4} if lab_range(case.input) else set()))
            if not possible:
                unexpected.append((case.id, "the error bound of the lab's formulas is below the tolerance"))
    lines = [f"  {'family':<28} {'cases':>6} {'failed':>7} {'may fail':>9}  spec/05 problems of the failures"]
    for group, row in sorted(rows.items()):
        why = ", ".join(f"{p}: {n}" for p, n in sorted(row["why"].items())) or "-"
        lines.append(f"  {group:<28} {row['cases']:>6} {row['failed']:>7} {row['may']:>9}  {why}")
    lines.append("  ('may fail': the first-order error bound of the lab's formulas reaches the tolerance, "
                 "or a range problem; problems: 1 discriminant cancels, 2 far from the world origin, "
                 "3 origin near the surface, 4 range)")
    must_fail = [g for g in MUST_FAIL if not rows.get(g, {}).get("failed")]
    for case_id, why in unexpected[:20]:
        lines.append(f"  UNEXPECTED failure {case_id}: {why}")
    if len(unexpected) > 20:
        lines.append(f"  ... and {len(unexpected) - 20} more unexpected failures")
    for group in must_fail:
        lines.append(f"  NOT CAUGHT: {group} was built to provoke problem {MUST_FAIL[group]}, and no case failed")
    return not unexpected and not must_fail, lines


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    report = json.loads(Path(argv[0]).read_text())
    ok, lines = check(report, vectors.load())
    print("The lab's formulas against spec/05's prediction:")
    print("\n".join(lines))
    print("AS PREDICTED: every failure is one spec/05's error analysis allows, and every family built to "
          "provoke one of its problems fails." if ok else "NOT AS PREDICTED (see above).")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

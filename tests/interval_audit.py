"""spec/13's bounds computed from the formulas alone, and the committed intervals held to them.

This is an audit of the vectors, written from spec/13 ("Tolerances") and
the files' own headers (K, u), with none of the generator's code on its
path: the inputs are read from `input_hex`, every quantity is an exact
rational (`fractions.Fraction`), and the only inexact step, a square root,
is taken to 2**-200 of itself (`_sqrt`), some 2**-150 below anything
compared here.  For each case, precision and outcome, each interval must

* hold the bound: an end may fall inside the exact bound by no more than
  `ROUNDING` (2**-40) of the half-width plus `EVALUATION` (2) binary64 ulps
  of the end — the bounds are evaluated in binary64, a few dozen
  operations each with relative error 2**-53 (below 2**-46 in all), and
  each interval is centred on the rounded t, not t* (half an ulp), its
  ends rounded (half an ulp more); near tangency `NEAR_EVALUATION` (8)
  ulps, the widened roots taking eight roundings on the way;
* be no wider than the bound by more than that, plus `WIDENING` (2) more
  binary64 ulps per end: the documented widening (tolerance.widen steps
  each end outward by one binary64 number; the half-width already holds
  the ulp of t at the graded precision).  So the factor by which an
  interval may exceed its formula is 1 + 2**-40, plus four binary64 ulps
  at each end (ten near tangency) — well below one ulp of the graded
  precision at binary32, and below the ulp_p(t) already in every bound at
  binary64.

and the intervals of a count-2 outcome are those of the two roots in
increasing order.  Where the sphere is near tangency (spec/13,
"When the outcome itself can change"), every root of every outcome must lie in the rigorous
interval spec/13 states, and this module recomputes that interval; the
classification itself (|r - h| <= delta) is recomputed too and must agree
with the vectors' `near-tangent` flag wherever it is not within 2**-30 of
the threshold.

Covered: every case of every operation at each precision graded — the
sphere's and the plane's roots, point_at's coordinates, normal_at's, and in
a scene each hit's t (as its object's, near tangency decided here) and its
normal.  Not covered: the plane's `parallel-undecided` outcomes, whose
t >= t_min is a bound of its own.  A scene hit's sphere normal is a hull of
the normal at the t interval's ends, which the generator evaluates in
binary64 and widens by the bound on that evaluation (spec/13's "four
binary64 roundings"): there that bound is the slack, either way.

The numbers, measured on the committed vectors (python -m
tests.interval_audit): no interval falls inside its bound beyond the
evaluation allowance (largest deficit 0), and none exceeds it by more than
the allowances (largest excess 0).  tests/test_interval_audit.py runs a
sample in `make test` and every case under the `slow` mark (`make
check-schema`, and so `make check-vectors`).
"""
import json
import math
import sys
from fractions import Fraction
from pathlib import Path

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
ROUNDING = Fraction(1, 2 ** 40)
EVALUATION = 2        # binary64 ulps per end, either way: see the module's docstring
WIDENING = 2          # binary64 ulps per end, outward
NEAR_EVALUATION = 8   # the widened roots near tangency: eight roundings on the way
F = Fraction
MAX = {"binary64": F(float.fromhex("0x1.fffffffffffffp+1023")),
       "binary32": F(float.fromhex("0x1.fffffep+127"))}


def _sqrt(x):
    """sqrt(x) for a Fraction x >= 0, to 2**-200 of itself (below, never above)."""
    if x <= 0:
        return F(0)
    n, d = x.numerator, x.denominator
    k = max(0, 202 - (n * d).bit_length() // 2)
    return F(math.isqrt(n * d << 2 * k), d << k)


def ulp(x, precision):
    """One unit in the last place of the float x at the precision (2**-149 / 2**-1074 at 0)."""
    x = abs(float(x))
    if precision == "binary64":
        return F(math.ulp(x))
    if x == 0:
        return F(1, 2 ** 149)
    e = math.frexp(x)[1]                       # x in [2**(e-1), 2**e)
    return F(2) ** max(e - 24, -149)


def _ulp64(x):
    x = float(x)
    return F(math.ulp(x)) if math.isfinite(x) else F(0)


def _ratio(x, y):
    """x / y for the messages, as a short decimal (inf where y is 0)."""
    if y == 0:
        return "inf"
    q = x / y
    return f"{float(q):.6g}" if abs(q) < 2 ** 1000 else f"2**{q.numerator.bit_length() - q.denominator.bit_length()}"


def hexes(v):
    return [F(float.fromhex(x)) for x in v]


class Audit:
    def __init__(self):
        self.failures = []
        self.deficit = F(0)          # the largest (exact end - interval end) / half-width inside
        self.excess = F(0)           # the largest excess beyond the bound, over the half-width
        self.checked = 0

    def fail(self, case_id, precision, why):
        self.failures.append(f"{case_id} {precision}: {why}")

    def interval(self, case_id, precision, J, lo, hi, half, clip_lo=None, clip_hi=None,
                 evaluation=EVALUATION, slack=F(0)):
        """J holds [lo, hi] (the exact bound, clipped to [clip_lo, clip_hi]) and exceeds
        it by at most ROUNDING of `half` plus one binary64 ulp per end."""
        self.checked += 1
        if clip_lo is not None:
            lo = max(lo, clip_lo)
            hi = max(hi, clip_lo)
        if clip_hi is not None:
            hi = min(hi, clip_hi)
            lo = min(lo, clip_hi)
        jlo, jhi = F(J[0]), F(J[1])
        inward_lo = ROUNDING * half + evaluation * _ulp64(lo) + slack
        inward_hi = ROUNDING * half + evaluation * _ulp64(hi) + slack
        outward_lo = inward_lo + WIDENING * _ulp64(lo)
        outward_hi = inward_hi + WIDENING * _ulp64(hi)
        if half > 0:
            self.deficit = max(self.deficit, (jlo - lo - evaluation * _ulp64(lo) - slack) / half,
                               (hi - jhi - evaluation * _ulp64(hi) - slack) / half)
            self.excess = max(self.excess,
                              (lo - jlo - (evaluation + WIDENING) * _ulp64(lo) - slack) / half,
                              (jhi - hi - (evaluation + WIDENING) * _ulp64(hi) - slack) / half)
        if jlo > lo + inward_lo or jhi < hi - inward_hi:
            self.fail(case_id, precision, f"{[float(x) for x in J]} does not hold the bound "
                      f"[{float(lo)!r}, {float(hi)!r}]")
            return False
        if jlo < lo - outward_lo or jhi > hi + outward_hi:
            self.fail(case_id, precision, f"{[float(x) for x in J]} is wider than the bound "
                      f"[{float(lo)!r}, {float(hi)!r}] ({_ratio(jhi - jlo, hi - lo)} times as wide)")
            return False
        return True

    def fits(self, J, lo, hi, half, clip_lo, clip_hi):
        """Whether J would pass `interval` (no failure recorded)."""
        saved = (list(self.failures), self.deficit, self.excess, self.checked)
        ok = self.interval("", "", J, lo, hi, half, clip_lo, clip_hi)
        self.failures, self.deficit, self.excess, self.checked = saved
        return ok


# ---- the sphere (spec/13, "The roots" and "When the outcome itself can change") ----

def sphere(audit, case, K, us, own_classification=False):
    """The roots' intervals; `own_classification` (a scene's object, whose outcomes do not
    say why) takes near tangency from the exact |r - h| <= delta alone."""
    inp = case["input_hex"]
    P, D = hexes(inp["ray"]["origin"]), hexes(inp["ray"]["direction"])
    C, r = hexes(inp["sphere"]["center"]), F(float.fromhex(inp["sphere"]["radius"]))
    normalize = inp["ray"]["normalize"]
    f = [P[i] - C[i] for i in range(3)]
    a = sum(x * x for x in D)
    b = sum(f[i] * D[i] for i in range(3))
    ff = sum(x * x for x in f)
    c = ff - r * r
    discrim = b * b - a * c
    length = _sqrt(a)
    Dhat = [x / length for x in D]
    roots = []
    if discrim > 0:
        s = _sqrt(discrim)
        q = -(b + s) if b >= 0 else -(b - s)
        roots = sorted([q / a, c / q])
    h2 = ff - b * b / a
    h = _sqrt(h2)
    across = [_sqrt(1 - x * x) for x in Dhat]
    PC = [abs(P[i]) + abs(C[i]) for i in range(3)]
    cond = (r + sum(PC[i] * across[i] for i in range(3))
            + abs(b / length) * sum(abs(Dhat[i]) * across[i] for i in range(3)))
    for precision, outcomes in case["results"].items():
        Ku = K * us[precision]
        delta = Ku * cond
        near = abs(r - h) <= delta
        flagged = any("near-tangent" in o.get("flags", ()) for o in outcomes)
        if "exact" in outcomes[0].get("flags", ()) or own_classification:
            flagged = near          # one right answer: the valid outcome alone, its t in W
        if near != flagged and abs(abs(r - h) - delta) > delta / 2 ** 30:
            audit.fail(case["id"], precision, f"near tangency is {near} (|r - h| = "
                       f"{float(abs(r - h))!r}, delta = {float(delta)!r}), the vectors say "
                       f"{flagged}")
            continue
        top = MAX[precision]
        if flagged:
            # every root of every outcome in t_c -+ (chord + K u kappa_c), then ulps
            l = [f[i] - b / a * D[i] for i in range(3)]
            lhat = [x / h for x in l] if h else [F(0)] * 3
            tc = -b / length
            kc = sum(abs(Dhat[i]) * PC[i] for i in range(3)) + h * sum(
                abs(lhat[i] * Dhat[i]) for i in range(3))
            chord = _sqrt((r + h + delta) * (max(r - h, F(0)) + delta))
            lo, hi = tc - chord - Ku * kc, tc + chord + Ku * kc
            if not normalize:
                lo, hi = lo / length, hi / length
                lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
            lo, hi = lo - ulp(lo, precision), hi + ulp(hi, precision)
            for o in outcomes:
                for J in o["t"]:
                    audit.interval(case["id"], precision, J, lo, hi, (hi - lo) / 2, F(0), top,
                                   NEAR_EVALUATION)
            continue
        bounds = []
        for t_raw in roots:
            n = [(f[i] + t_raw * D[i]) / r for i in range(3)]
            s_ = sum(abs(n[i]) * (PC[i] + abs(t_raw * D[i])) for i in range(3)) + r
            wD = _sqrt(discrim) / (length if normalize else 1)
            t = t_raw * length if normalize else t_raw
            if abs(t) >= 2 ** 1024:       # past binary64's range: no hit (decision 10)
                bounds.append(None)
                continue
            half = Ku * r * s_ / wD + ulp(t, precision)
            bounds.append((t - half, t + half, half))
        for o in outcomes:
            ts = o["t"]
            if len(ts) == 2:
                for J, bound in zip(ts, bounds):
                    audit.interval(case["id"], precision, J, *bound, F(0), top)
            elif len(ts) == 1:
                live = [bd for bd in bounds if bd is not None]
                candidates = live + ([(min(x[0] for x in live), max(x[1] for x in live),
                                       max(x[2] for x in live))] if len(live) == 2 else [])
                if not any(audit.fits(ts[0], *bd, F(0), top) for bd in candidates):
                    audit.interval(case["id"], precision, ts[0], *min(
                        candidates, key=lambda bd: abs(bd[0] - F(ts[0][0]))), F(0), top)


# ---- the plane (spec/13, "The roots": kappa_plane) ----

def plane(audit, case, K, us, own_classification=False):
    """Off `parallel-undecided` (whose t >= t_min is a different bound), the root's interval."""
    inp = case["input_hex"]
    P, D = hexes(inp["ray"]["origin"]), hexes(inp["ray"]["direction"])
    N, d = hexes(inp["plane"]["normal"]), F(float.fromhex(inp["plane"]["distance"]))
    if inp["ray"]["normalize"]:
        length = _sqrt(sum(x * x for x in D))
        D = [x / length for x in D]
    m = sum(D[i] * N[i] for i in range(3))
    n = sum(P[i] * N[i] for i in range(3)) + d
    for precision, outcomes in case["results"].items():
        Ku = K * us[precision]
        near = abs(m) <= 2 * Ku * sum(abs(D[i] * N[i]) for i in range(3)) and m != 0 or (
            m == 0 and any(D[i] * N[i] for i in range(3)))
        flagged = any("parallel-undecided" in o.get("flags", ()) for o in outcomes)
        if "exact" in outcomes[0].get("flags", ()):
            flagged = near = False
        if own_classification:
            flagged = near
        if near != flagged:
            audit.fail(case["id"], precision, f"near parallel is {near}, the vectors say {flagged}")
            continue
        if flagged or m == 0:
            continue
        t = -n / m
        if abs(t) >= 2 ** 1024:
            continue
        X = [P[i] + D[i] * t for i in range(3)]
        kappa = (sum(abs(N[i]) * (abs(P[i]) + abs(t * D[i])) for i in range(3))
                 + sum(abs(X[i] * N[i]) for i in range(3)) + abs(d)) / abs(m)
        half = Ku * kappa + ulp(t, precision)
        for o in outcomes:
            for J in o["t"]:
                audit.interval(case["id"], precision, J, t - half, t + half, half, F(0),
                               MAX[precision])


# ---- point_at (spec/13: kappa_i = |P_i| + 2 |D_i t|) ----

def point_at(audit, case, K, us):
    inp = case["input_hex"]
    P, D = hexes(inp["ray"]["origin"]), hexes(inp["ray"]["direction"])
    t = F(float.fromhex(inp["t"]))
    if inp["ray"]["normalize"]:
        length = _sqrt(sum(x * x for x in D))
        D = [x / length for x in D]
    X = [P[i] + D[i] * t for i in range(3)]
    for precision, outcomes in case["results"].items():
        Ku = K * us[precision]
        for o in outcomes:
            for i, J in enumerate(o.get("point", ())):
                half = Ku * (abs(P[i]) + 2 * abs(D[i] * t)) + ulp(X[i], precision)
                audit.interval(case["id"], precision, J, X[i] - half, X[i] + half, half)


# ---- normal_at (spec/13, "The normal") ----

def normal_at(audit, case, K, us):
    inp = case["input_hex"]
    obj = inp["object"]
    if "sphere" in obj:
        w = [x - c for x, c in zip(hexes(inp["point"]), hexes(obj["sphere"]["center"]))]
    else:
        w = hexes(obj["plane"]["normal"])
    norm = _sqrt(sum(x * x for x in w))
    if norm == 0:
        return
    n = [x / norm for x in w]
    for precision, outcomes in case["results"].items():
        Ku = K * us[precision]
        edge = 1 + Ku
        for o in outcomes:
            if "normal" not in o:
                continue
            for i, J in enumerate(o["normal"]):
                kappa = sum(abs((1 if i == j else 0) - n[i] * n[j]) * abs(w[j])
                            for j in range(3)) / norm + abs(n[i])
                half = Ku * kappa + ulp(n[i], precision)
                audit.interval(case["id"], precision, J, n[i] - half, n[i] + half, half,
                               -edge, edge)


# ---- the scene: each hit's t as its object's, and its normal (spec/13, "The normal") ----

def scene(audit, case, K, us):
    inp = case["input_hex"]
    ray, objects = inp["ray"], inp["scene"]["objects"]
    P, D = hexes(ray["origin"]), hexes(ray["direction"])
    if ray["normalize"]:
        length = _sqrt(sum(x * x for x in D))
        D = [x / length for x in D]
    for precision, outcomes in case["results"].items():
        Ku = K * us[precision]
        edge = 1 + Ku
        for k, o in enumerate(outcomes):
            if o["index"] < 0:
                continue
            obj = objects[o["index"]]
            kind = "sphere" if "sphere" in obj else "plane"
            sub = {"id": case["id"], "input_hex": {"ray": ray, kind: obj[kind]},
                   "results": {precision: [{"result": "valid", "count": 1, "t": [o["t"]]}]}}
            (sphere if kind == "sphere" else plane)(audit, sub, K, us, own_classification=True)
            if kind == "plane":
                normal_at(audit, {"id": case["id"], "input_hex": {"object": obj, "point": []},
                                  "results": {precision: [{"normal": o["normal"]}]}}, K, us)
                continue
            # the hull of w/|w| at both ends of the t interval (and the exact normal, rounded
            # once, for the valid outcome), widened by K u kappa_i with the computed point's
            # |P_j| + |D_j t| + 2 |C_j| for |w_j| and r for |w|, four binary64 roundings of
            # the evaluation, and an ulp
            C, r = hexes(obj["sphere"]["center"]), F(float.fromhex(obj["sphere"]["radius"]))
            ends = [F(x) for x in o["t"] if x is not None and math.isfinite(x)]
            if len(ends) != 2:
                continue
            candidates = [hexes(case["expected_hex"]["normal"])] if k == 0 else []
            spread = [F(0)] * 3
            for t in ends:
                w = [P[i] + D[i] * t - C[i] for i in range(3)]
                norm = _sqrt(sum(x * x for x in w))
                if norm:
                    candidates.append([x / norm for x in w])
                spread = [max(spread[i], abs(P[i]) + abs(D[i] * t) + 2 * abs(C[i]))
                          for i in range(3)]
            if not candidates:
                continue
            n = candidates[0]
            own = 4 * F(1, 2 ** 53) * sum(spread) / r
            for i, J in enumerate(o["normal"]):
                kappa = sum(abs((1 if i == j else 0) - n[i] * n[j]) * spread[j]
                            for j in range(3)) / r + abs(n[i])
                lo, hi = min(c[i] for c in candidates), max(c[i] for c in candidates)
                half = Ku * kappa + own + ulp(max(abs(lo), abs(hi)), precision)
                # the generator evaluates the ends in binary64, `own` being that error's
                # bound: its hull may be inside or outside the exact one by that much
                audit.interval(case["id"], precision, J, lo - half, hi + half, half, -edge, edge,
                               slack=own)


OPERATIONS = {"sphere": sphere, "plane": plane, "point_at": point_at, "normal_at": normal_at,
              "scene": scene}


def audit(vectors=VECTORS, operations=OPERATIONS, select=lambda case_id: True):
    result = Audit()
    for name, check in operations.items():
        doc = json.loads((Path(vectors) / f"{name}.json").read_text())
        model = doc["tolerance_model"]
        K, us = F(model["K"]), {p: F(u) for p, u in model["u"].items()}
        for case in doc["cases"]:
            if select(case["id"]) and "error" not in case.get("expected", {}):
                check(result, case, K, us)
    return result


if __name__ == "__main__":
    found = audit(sys.argv[1] if len(sys.argv) > 1 else VECTORS)
    for line in found.failures:
        print(line)
    print(f"{found.checked} intervals, {len(found.failures)} failures; largest deficit "
          f"{_ratio(found.deficit, 1)}, largest excess {_ratio(found.excess, 1)} of the half-width")

"""What an oracle may report under its own error, and the verdict on what it did.

An oracle's error is described by a *budget* (SphereBudget, PlaneBudget):
how far its rounding and its stand-in geometry can move the ray's line
sideways (``lat``), along itself (``along``), the sphere's surface in and
out (the shell ``[r_lo, r_hi]``), and the reported t (``rel_t``).  From
the budget and the problem's geometry (geometry.py) follow

* the *expected* outcome: the vector's exact result, each t widened to the
  interval the oracle's error allows around it;
* the *alternatives*: every other outcome the oracle can produce because of
  its own error — a miss near tangency, a root near t = 0 on either side of
  it, two close roots seen as one, a near-parallel plane hit anywhere.

The verdict on an observation is ``agreed`` (no alternative exists and the
observation matches the expected outcome), ``ambiguous`` (alternatives exist
and the observation matches one of the outcomes: the case cannot decide
more at this oracle's precision) or ``disagreed`` (it matches nothing).  A
fourth, ``oracle_defect``, is not decided here: the adapter gives it where a
rule on the inputs shows that the library's own code, not its rounding,
produced the answer.
All t here are along the unit direction, in world units (RayGeom converts).
"""
import math
from dataclasses import dataclass, field

from ..precision import BINARY32

FLOAT32_MAX = BINARY32.max
OWN_ROUNDING = 2.0 ** -50     # our own rounding of the geometry to float, with room

AGREED, AMBIGUOUS, DISAGREED = "agreed", "ambiguous", "disagreed"
ORACLE_DEFECT = "oracle_defect"
"""The oracle's answer comes from a defect of its own code, decided from the inputs by a
rule (e.g. mitsuba_oracle.ZERO_OVER_ZERO): it witnesses nothing, for or against the case."""


@dataclass
class SphereBudget:
    lat: float                  # sideways error of the line, for the reported t
    along: float                # error along the line
    r_lo: float                 # the surface the oracle sees lies in [r_lo, r_hi]
    r_hi: float
    rel_t: float                # relative error of the reported t
    lat_verdict: float = None   # sideways error deciding hit/miss (default: lat)
    along_verdict: float = None
    r_hi_verdict: float = None  # outer shell for deciding hit/miss (default: r_hi)
    h2_err: float = 0.0         # absolute error of h^2 / r^2 inside the oracle
    t_min: float = 0.0          # the oracle may count hits with t >= t_min ...
    t_must: float = None        # ... and counts every hit with t >= t_must (default t_min)
    merge: float = 0.0          # hits closer than this may be reported as one
    drop_cos: float = 0.0       # crossings at |cos(incidence)| below this may be dropped
    causes: list = field(default_factory=list)   # why the budget is what it is

    def __post_init__(self):
        if self.lat_verdict is None:
            self.lat_verdict = self.lat
        if self.along_verdict is None:
            self.along_verdict = self.along
        if self.r_hi_verdict is None:
            self.r_hi_verdict = self.r_hi
        if self.t_must is None:
            self.t_must = self.t_min


@dataclass
class PlaneBudget:
    dn: float                   # error of the origin's signed distance to the plane
    dm: float                   # error of -d.N_hat
    rel_t: float
    dn_verdict: float = None
    dm_verdict: float = None
    t_min: float = 0.0
    t_must: float = None
    t_max: float = FLOAT32_MAX  # a t beyond this is reported as a miss
    may_escape: bool = False    # the hit may land outside the stand-in quad
    drop_cos: float = 0.0       # a crossing at |cos(incidence)| below this may be dropped
    causes: list = field(default_factory=list)

    def __post_init__(self):
        if self.dn_verdict is None:
            self.dn_verdict = self.dn
        if self.dm_verdict is None:
            self.dm_verdict = self.dm
        if self.t_must is None:
            self.t_must = self.t_min


def _widen(lo, hi, rel):
    w = (rel + OWN_ROUNDING) * max(abs(lo), abs(hi))
    return (lo - w, hi + w)


# ----------------------------------------------------------------------------
# Spheres


def _h_range(g, lat, budget, r_hi):
    """[h_min^2, h_max^2] / r^2: the half-chord under a sideways error lat and
    the shell [budget.r_lo, r_hi]."""
    r = g.r
    latn = lat / r
    db_up = 2 * g.bn * latn + latn * latn                  # ((b+lat)^2 - b^2) / r^2
    down = min(g.bn, latn)
    db_down = 2 * g.bn * down - down * down                # (b^2 - (b-lat)^2) / r^2
    lo = g.h2n - db_up - (1 - (budget.r_lo / r) ** 2) - budget.h2_err
    hi = g.h2n + db_down + ((r_hi / r) ** 2 - 1) + budget.h2_err
    # an unbounded error (inf - inf) bounds nothing
    return (lo if math.isfinite(lo) else -math.inf), (hi if math.isfinite(hi) else math.inf)


def _root_intervals(g, lat, along, budget, r_hi):
    lo, hi = _h_range(g, lat, budget, r_hi)
    h_min = g.r * math.sqrt(max(lo, 0.0))
    h_max = g.r * math.sqrt(max(hi, 0.0))
    t, rel = g.t_mid, budget.rel_t
    return lo, hi, h_min, {
        "near": _widen(t - along - h_max, t + along - h_min, rel),
        "far": _widen(t - along + h_min, t + along + h_max, rel),
        "merged": _widen(t - along - h_max, t + along + h_max, rel),
    }


MISS = "the oracle may miss (near tangency at its precision)"
ZERO = "a root within the oracle's error of t = 0"
MERGE = "two roots closer than the oracle can separate"
DROP = "a crossing nearly parallel to its facet (trimesh drops |d.n| <= 1e-5)"


def sphere_alternatives(g, budget, first_hit, reasons=None):
    """(exact labels, {labels: intervals}, value and verdict intervals) of every
    outcome the oracle may report; `reasons`, a set, collects why there are
    several."""
    reasons = set() if reasons is None else reasons
    lo_v, hi_v, h_min_v, iv_v = _root_intervals(g, budget.lat_verdict, budget.along_verdict,
                                                budget, budget.r_hi_verdict)
    _, _, _, iv = _root_intervals(g, budget.lat, budget.along, budget, budget.r_hi)
    outs = {}
    if lo_v <= 0:
        outs[()] = ()
        if hi_v >= 0:
            reasons.add(MISS)
    if hi_v >= 0:
        near_can = iv_v["near"][1] >= budget.t_min
        near_must = iv_v["near"][0] >= budget.t_must and lo_v > 0
        far_can = iv_v["far"][1] >= budget.t_min and iv_v["far"][0] <= FLOAT32_MAX
        far_must = iv_v["far"][0] >= budget.t_must
        if (near_can and not near_must and lo_v > 0) or (far_can and not far_must):
            reasons.add(ZERO)
        for nv in {near_must, near_can}:
            for fv in {far_must, far_can}:
                if nv and not fv:
                    continue
                labels = (("near",) if nv else ()) + (("far",) if fv else ())
                outs[labels] = tuple(iv[w] for w in labels)
                # two crossings closer than the oracle separates them
                close = 2 * h_min_v <= budget.merge or lo_v <= 0
                if nv and fv and close:
                    outs[("merged",)] = (iv["merged"],)
                    if not first_hit:
                        reasons.add(MERGE)
                if not nv and not fv and () not in outs:
                    outs[()] = ()
        if lo_v <= 0 and (iv_v["merged"][1] >= budget.t_min):
            outs[("merged",)] = (iv["merged"],)
            if near_can:
                # each triangle (or root) is tested on its own: with the
                # existence in doubt, the entry may be seen and the exit not
                outs[("near",)] = (iv["near"],)
    if hi_v >= 0 and math.sqrt(max(hi_v, 0.0)) <= budget.drop_cos:
        # every crossing is nearly parallel to its facet: any may be dropped
        outs[()] = ()
        reasons.add(DROP)
        for w in ("near", "far"):
            if iv_v[w][1] >= budget.t_min:
                outs[(w,)] = (iv[w],)
    exact = tuple("merged" if w == "tangent" else w for w in g.exact_labels())
    if first_hit:
        outs = {k[:1]: v[:1] for k, v in outs.items()}
        exact = exact[:1]
    return exact, outs, iv, iv_v


def expected_sphere_labels(g, count):
    if count == 0:
        return ()
    if count == 2:
        return ("near", "far")
    if g.h2 == 0 or (g.near_valid and g.far_valid):
        # tangent, or two roots equal after rounding (chapter 8, decision 1)
        return ("merged",)
    return ("far",) if not g.near_valid else ("near",)


def sphere_prediction(g, budget, expected_unit_ts, first_hit):
    """A Prediction for a sphere: the expected outcome and the alternatives."""
    labels = expected_sphere_labels(g, len(expected_unit_ts))
    reasons = set()
    exact, outs, iv, _ = sphere_alternatives(g, budget, first_hit, reasons)
    centres = {"near": g.t_mid - g.h, "far": g.t_mid + g.h, "merged": g.t_mid}
    expected = tuple(recentre(iv[w], centres[w], e) for w, e in zip(labels, expected_unit_ts))
    exp_ts = tuple(expected_unit_ts)
    if first_hit:
        expected, exp_ts, labels = expected[:1], exp_ts[:1], labels[:1]
    alternatives = _alternatives(outs, labels)
    causes = sorted(reasons) + list(budget.causes) if alternatives else []
    return Prediction(expected, exp_ts, alternatives, causes)


def _alternatives(outs, labels):
    """The outcomes other than the expected one, if the oracle's error leaves
    more than one possible; none if it leaves only one (which the
    observation must then match — the oracle witnesses the expected value)."""
    if len(outs) <= 1:
        return {}
    return {k: v for k, v in outs.items() if k != labels}


def recentre(interval, centre, expected):
    lo, hi = interval
    return (expected - (centre - lo), expected + (hi - centre))


# ----------------------------------------------------------------------------
# Planes


def _quotient(n, dn, m, dm):
    """The range of n'/m' over n' in n +- dn, m' in m +- dm; None if m' may be 0."""
    if abs(m) <= dm:
        return None
    corners = [(n + sn * dn) / (m + sm * dm) for sn in (-1, 1) for sm in (-1, 1)]
    return min(corners), max(corners)


def may_escape(ray, g, quad, dn, dm):
    """Whether an error (dn, dm) may carry the hit outside the quad (Q, a, b, W)."""
    Q, a, b, W = quad
    q = _quotient(g.n, dn, g.m, dm) if not g.parallel else None
    if q is None or not math.isfinite(g.t):
        return True
    spread = max(abs(q[0] - g.t), abs(q[1] - g.t))
    X = ray.P + ray.d * g.t
    inside = W - max(abs((X - Q) @ a), abs((X - Q) @ b))
    return spread >= inside


def plane_alternatives(g, budget):
    outs = {}
    q_v = _quotient(g.n, budget.dn_verdict, g.m, budget.dm_verdict) if not g.parallel else None
    q = _quotient(g.n, budget.dn, g.m, budget.dm) if not g.parallel else None
    interval = _widen(*q, budget.rel_t) if q else (-math.inf, math.inf)
    if q_v is None:                        # the sign of D.N is not known to the oracle
        outs[()] = ()
        outs[("hit",)] = ((budget.t_min, math.inf),)
    else:
        lo, hi = _widen(*q_v, budget.rel_t)
        if hi >= budget.t_min and lo <= budget.t_max:
            outs[("hit",)] = (interval,)
        if lo < budget.t_must or hi > budget.t_max or budget.may_escape or \
                abs(g.m) - budget.dm_verdict <= budget.drop_cos:
            outs[()] = ()
    exact = ("hit",) if g.valid else ()
    verdict_interval = _widen(*q_v, budget.rel_t) if q_v else (-math.inf, math.inf)
    return exact, outs, interval, verdict_interval


def plane_prediction(g, budget, expected_unit_ts):
    exact, outs, interval, _ = plane_alternatives(g, budget)
    if expected_unit_ts:
        labels = ("hit",)
        expected = (recentre(interval, g.t if math.isfinite(g.t) else expected_unit_ts[0],
                              expected_unit_ts[0]),)
    else:
        labels, expected = (), ()
    alternatives = _alternatives(outs, labels)
    causes = []
    if alternatives:
        if g.parallel or abs(g.m) <= budget.dm_verdict:
            causes.append("the ray is parallel to the plane within the oracle's error")
        elif () in alternatives or ("hit",) in alternatives:
            causes.append("the crossing is within the oracle's error of t = 0 or out of its range")
        causes += budget.causes
    return Prediction(expected, tuple(expected_unit_ts[:1]), alternatives, causes)


# ----------------------------------------------------------------------------
# Predictions and verdicts


@dataclass
class Prediction:
    expected: tuple            # intervals of the expected outcome (unit t)
    expected_ts: tuple         # the expected values themselves (unit t)
    alternatives: dict         # labels -> intervals, outcomes reachable by oracle error
    causes: list               # why the alternatives exist

    @property
    def ambiguous(self):
        return bool(self.alternatives)


def _groups(observed, intervals, repeats):
    """The observed hits assigned to the intervals in order, or None.

    With `repeats`, one crossing may have been reported more than once (a
    mesh oracle sees it again on the neighbouring facet at a shared edge):
    consecutive hits inside the same interval count as one."""
    if not repeats:
        if len(observed) != len(intervals):
            return None
        return [[t] for t in observed]
    groups, i = [], 0
    for lo, hi in intervals:
        group = []
        while i < len(observed) and lo <= observed[i] <= hi:
            group.append(observed[i])
            i += 1
        if not group:
            return None
        groups.append(group)
    return groups if i == len(observed) else None


def matches(observed, intervals, repeats=False):
    groups = _groups(observed, intervals, repeats)
    return groups is not None and all(
        lo <= t <= hi for g, (lo, hi) in zip(groups, intervals) for t in g)


def error_multiple(observed, expected_ts, intervals, repeats=False):
    """max |t_obs - t_exp| / (the tolerance on that side); None if counts differ."""
    groups = _groups(observed, intervals, repeats) if repeats else \
        ([[t] for t in observed] if len(observed) == len(expected_ts) else None)
    if not groups or len(groups) != len(expected_ts):
        return None
    worst = 0.0
    for g, e, (lo, hi) in zip(groups, expected_ts, intervals):
        for t in g:
            if t == e:
                continue
            side = (hi - e) if t >= e else (e - lo)
            worst = max(worst, abs(t - e) / side if side > 0 else math.inf)
    return worst


def verdict(prediction, observed, repeats=False):
    """(verdict, error multiple against the expected outcome or None)."""
    observed = tuple(observed)
    multiple = error_multiple(observed, prediction.expected_ts, prediction.expected, repeats)
    if matches(observed, prediction.expected, repeats):
        return (AMBIGUOUS if prediction.ambiguous else AGREED), multiple
    if any(matches(observed, iv, repeats) for iv in prediction.alternatives.values()):
        return AMBIGUOUS, multiple
    return DISAGREED, multiple

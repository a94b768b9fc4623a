"""Grading every method's closest hit against the committed conformance vectors.

conformance/vectors/sphere.json holds each case's exact expected roots and,
per precision, the outcomes a grader accepts (spec/09-conformance.md).  The
benchmark grades the closest hit — the one answer every method here gives,
Mitsuba and Embree included: a case passes if the method's hit-or-miss and
closest t match the `valid` outcome (t inside its interval), is acceptable
if they match a later outcome, and fails otherwise.  Errors in ulps are
against the expected closest root, rounded once from the exact value.
"""
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from conformance import suite
from conformance.operations import OPERATIONS

from conformance.bulk import kernels as batch
from . import measure
from conformance.bulk.kernels.vector import PRECISIONS

SPHERE_VECTORS = suite.DEFAULT_DIR / OPERATIONS["sphere"].file
ILL_CONDITIONED = {"near-tangent", "root-near-zero"}
"""Flags that mark a case ill-conditioned.  A case is *regular* if it carries none of them
and its closest root is not exactly 0: the root is simple and away from t = 0, so its error
in ulps says how close the answer is, and the 1-ulp goal is over the regular cases.  (The
benchmark's word: the strict grade's "unflagged", runner/ulps.py, leaves out more flags.)"""
WELL_CONDITIONED = 10
"""Also reported: the error over the cases whose closest root has kappa <= this."""
CONDITION_BINS = [(0, 2), (2, 4), (4, 16), (16, 256), (256, np.inf)]
"""Bins of the closest root's relative condition number kappa / |t| (the
vectors' tolerance model, read back below) for the error-by-conditioning table."""


@dataclass
class Cases:
    """Sphere cases as arrays (one row per case), for one precision."""
    ids: list
    family: np.ndarray
    flags: list
    normalize: np.ndarray
    P: np.ndarray
    D: np.ndarray
    C: np.ndarray
    r: np.ndarray
    t: np.ndarray              # the expected closest root, NaN for no hit
    outcomes: list             # per case, [(hit, lo, hi, result), ...]
    kappa: np.ndarray          # the closest root's condition number, from its tolerance

    def __len__(self):
        return len(self.ids)

    def take(self, index):
        index = np.asarray(index)
        return Cases([self.ids[i] for i in index], self.family[index],
                     [self.flags[i] for i in index], self.normalize[index], self.P[index],
                     self.D[index], self.C[index], self.r[index], self.t[index],
                     [self.outcomes[i] for i in index], self.kappa[index])


def _hex(values):
    return [float.fromhex(v) for v in values]


def load(precision, path=SPHERE_VECTORS):
    """The cases of `path` that apply at `precision` ('binary32' or 'binary64')."""
    doc = json.loads(Path(path).read_text())
    rows = [c for c in doc["cases"] if precision in c["results"]]
    def outcome(o):
        hit = o["count"] > 0
        lo, hi = (o["t"][0] if hit else (None, None))
        return (hit, -np.inf if lo is None else lo, np.inf if hi is None else hi, o["result"])
    expected = [c["expected_hex"] for c in rows]
    t = np.array([float.fromhex(e["t"][0]) if e["count"] else np.nan for e in expected])
    outcomes = [[outcome(o) for o in c["results"][precision]] for c in rows]
    return Cases(
        ids=[c["id"] for c in rows],
        family=np.array([c["family"] for c in rows]),
        flags=[set(c["flags"]) for c in rows],
        normalize=np.array([c["input"]["ray"]["normalize"] for c in rows]),
        P=np.array([_hex(c["input_hex"]["ray"]["origin"]) for c in rows]),
        D=np.array([_hex(c["input_hex"]["ray"]["direction"]) for c in rows]),
        C=np.array([_hex(c["input_hex"]["sphere"]["center"]) for c in rows]),
        r=np.array([float.fromhex(c["input_hex"]["sphere"]["radius"]) for c in rows]),
        t=t, outcomes=outcomes,
        kappa=_kappa(t, outcomes, doc["tolerance_model"], precision))


def _kappa(t, outcomes, model, precision):
    """kappa of each expected closest root, read back from its valid interval:
    the half-width is K u kappa + ulp(t) (the header's tolerance_model), up to the
    outward rounding of the bounds and the clip at t = 0 (so: a lower bound)."""
    K, u = model["K"], model["u"][precision]
    dtype = PRECISIONS[precision]
    kappa = np.full(len(t), np.nan)
    for i, (ti, outs) in enumerate(zip(t, outcomes)):
        hit, lo, hi, _ = outs[0]
        if hit and not np.isnan(ti) and np.isfinite(hi) and ti > 0:
            half = max(hi - ti, ti - lo)
            ulp = float(np.spacing(dtype(ti)))
            den = K * u * ti
            # a subnormal t (the range families) would underflow K u t: divide in turn
            kappa[i] = max(0.0, half - ulp) / (den if den >= 2.0 ** -1022 else ti) \
                / (1.0 if den >= 2.0 ** -1022 else K * u)
    return kappa


def directions(cases, precision):
    """Each case's direction as a ray of that precision holds it: normalized
    (batch.normalize, the reference's steps) where the case says so."""
    dtype = PRECISIONS[precision]
    D = cases.D.astype(dtype)
    if cases.normalize.any():
        D[cases.normalize] = batch.normalize(D[cases.normalize], dtype)
    return D.astype(np.float64)


def _closest_hit_matches(outcome, t, case):
    hit, lo, hi, _ = outcome
    return (not np.isnan(t)) == hit and (not hit or lo <= t <= hi)


def grade(cases, t_hat):
    """PASS, ACCEPTABLE or FAIL (conformance/suite.py) for each case's closest hit t_hat (NaN: miss)."""
    return np.array([suite.grade(t, outcomes, None, match=_closest_hit_matches)[0]
                     for outcomes, t in zip(cases.outcomes, t_hat)])


def statistics(cases, t_hat, precision):
    """Per family and in all: shares passing / acceptable / failing, and ulps over
    the cases not flagged ill-conditioned (a root flagged root-near-zero may be
    exactly 0, whose ulp is the smallest subnormal: an error in its ulps says
    nothing)."""
    verdict = grade(cases, t_hat)
    hit, hit_hat = ~np.isnan(cases.t), ~np.isnan(t_hat)
    both = hit & hit_hat
    e = np.full(len(cases), np.nan)
    e[both] = measure.ulps(t_hat[both], cases.t[both], precision)
    # A root exactly at 0 (an `exact` case carries no root-near-zero flag) has the
    # smallest subnormal for its ulp: its ulps say nothing either.
    regular = np.array([not (f & ILL_CONDITIONED) for f in cases.flags]) & (cases.t != 0)
    calm = np.nan_to_num(cases.kappa, nan=np.inf) <= WELL_CONDITIONED
    out = {}
    for name in ["all"] + sorted(set(cases.family)):
        m = np.ones(len(cases), bool) if name == "all" else cases.family == name
        ew = e[m & both & regular]
        out[name] = {
            "n": int(m.sum()),
            "valid": float((verdict[m] == suite.PASS).mean()),
            "acceptable": float((verdict[m] == suite.ACCEPTABLE).mean()),
            "fail": float((verdict[m] == suite.FAIL).mean()),
            "within_tolerance": float((verdict[m] != suite.FAIL).mean()),
            "wrong_verdict": int((hit[m] != hit_hat[m]).sum()),
            "max_ulps_regular": float(ew.max()) if len(ew) else None,
            "share_regular_within_1_ulp": float((ew <= 1).mean()) if len(ew) else None,
            "max_ulps_kappa_le_%d" % WELL_CONDITIONED:
                float(e[m & both & calm].max()) if (m & both & calm).any() else None,
            "wrong_verdict_regular": int(((hit != hit_hat) & m & regular).sum()),
            "failed_ids": [cases.ids[i] for i in np.nonzero(m & (verdict == suite.FAIL))[0][:5]],
        }
    out["all"]["by_condition"] = by_condition(cases.kappa, e, both & regular)
    return out


def by_condition(kappa, e, both):
    """Max, p99 and share within 1 ulp of the closest root's error per bin of
    kappa / |t| over the cases `both` (the first bin takes a read-back kappa
    below 1 too).  The caller keeps the regular cases alone: where the count
    or the root near 0 is uncertain, another outcome may be the one given."""
    rows = []
    for lo, hi in CONDITION_BINS:
        m = both & (kappa >= lo) & (kappa < hi)
        ee = e[m]
        rows.append({"kappa_from": lo, "kappa_to": None if np.isinf(hi) else hi, "n": int(m.sum()),
                     "max_ulps": float(ee.max()) if len(ee) else None,
                     "p99_ulps": float(np.percentile(ee, 99)) if len(ee) else None,
                     "within_1_ulp": float((ee <= 1).mean()) if len(ee) else None})
    return rows


def bin_label(b):
    """A by_condition row's bin of kappa / |t|, as "2-4" or ">256"."""
    return f"{b['kappa_from']}-{b['kappa_to']}" if b["kappa_to"] else f">{b['kappa_from']}"


def sample(cases, per_family, seed=7):
    """At most per_family cases of each family (deterministic), for slow methods."""
    rng = np.random.default_rng(seed)
    keep = []
    for name in sorted(set(cases.family)):
        index = np.nonzero(cases.family == name)[0]
        keep.extend(sorted(rng.permutation(index)[:per_family]))
    return cases.take(np.array(keep, dtype=int))

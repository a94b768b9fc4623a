"""Throughput and error, the two halves of every measurement in the benchmark."""
import time

import numpy as np

from . import exact

K_TOLERANCE = 4
"""Accept |t_hat - t| <= (K kappa + 1) u |t|: kappa the root's condition number,
u the unit roundoff of the method's precision (bench/exact.py, `condition`)."""

KAPPA_ILL = 100
"""A root with kappa above this is flagged ill-conditioned (the 1-ulp goal skips it)."""

UNIT_ROUNDOFF = {"binary32": 2.0 ** -24, "binary64": 2.0 ** -53}
DTYPES = {"binary32": np.float32, "binary64": np.float64}


def time_rounds(methods, states, rounds, progress=None):
    """Seconds of each run of each method ({name: [s, ...]}), the runs interleaved
    round-robin so that a noisy stretch of the machine slows every method alike
    (ratios are then taken round by round: see `ratio`)."""
    for m in methods:                              # warm-up: JIT compilation, caches
        m.run(states[m.name])
    seconds = {m.name: [] for m in methods}
    for _ in range(rounds):
        for m in methods:
            start = time.perf_counter()
            m.run(states[m.name])
            seconds[m.name].append(time.perf_counter() - start)
        if progress:
            progress.update(1)
    return seconds


def ratio(seconds, counts, a, b):
    """Throughput of a over throughput of b: the median, and the range, of the
    per-round ratios (a round times every method once, close together)."""
    r = [(counts[a] / sa) / (counts[b] / sb) for sa, sb in zip(seconds[a], seconds[b])]
    return {"median": float(np.median(r)), "min": float(min(r)), "max": float(max(r))}


def expected(group):
    """The exact closest root of each ray of the group (NaN: no hit) and its kappa."""
    t = np.full(len(group.P), np.nan)
    kappa = np.full(len(group.P), np.inf)
    C, r = group.center.tolist(), group.radius
    for i, (p, d) in enumerate(zip(group.P.tolist(), group.D.tolist())):
        root = exact.closest(p, d, C, r)
        if root is not None:
            t[i] = root
            kappa[i] = exact.condition(p, d, C, r, root)
    return t, kappa


def ulps(t_hat, t, precision):
    """|t_hat - t| in units of the last place of t at `precision` (t exact, rounded
    once to binary64: at binary32 that adds at most 2**-29 ulp)."""
    spacing = np.spacing(np.abs(t).astype(DTYPES[precision])).astype(np.float64)
    return np.abs(t_hat - t) / spacing


def errors(t_hat, t, kappa, precision):
    """Error statistics of one method on one set of rays."""
    hit, hit_hat = ~np.isnan(t), ~np.isnan(t_hat)
    both = hit & hit_hat
    e = ulps(t_hat[both], t[both], precision)
    u = UNIT_ROUNDOFF[precision]
    bound = (K_TOLERANCE * kappa[both] + 1) * u * np.abs(t[both])
    inside = np.zeros(len(t), bool)
    inside[both] = np.abs(t_hat[both] - t[both]) <= bound
    inside[~hit & ~hit_hat] = True
    well = both & (kappa <= KAPPA_ILL)
    e_well = ulps(t_hat[well], t[well], precision)
    stats = {
        "n": int(len(t)),
        "wrong_verdict": int((hit != hit_hat).sum()),
        "wrong_verdict_well_conditioned": int(((hit != hit_hat) & (kappa <= KAPPA_ILL)).sum()),
        "within_tolerance": float(inside.mean()) if len(t) else float("nan"),
        "max_ulps_well_conditioned": float(e_well.max()) if len(e_well) else None,
        "n_well_conditioned": int(well.sum()),
    }
    if len(e):
        stats.update(max_ulps=float(e.max()), median_ulps=float(np.median(e)),
                     p99_ulps=float(np.percentile(e, 99)))
    else:
        stats.update(max_ulps=None, median_ulps=None, p99_ulps=None)
    return stats

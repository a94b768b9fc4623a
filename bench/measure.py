"""Throughput and error, the two halves of every measurement in the benchmark."""
import time

import numpy as np

from conformance import precision

from . import exact
from conformance.bulk.kernels.vector import PRECISIONS

FORWARD_BOUND_FACTOR = 4
"""A benchmark ray's answer is within tolerance if |t_hat - t| <=
(FORWARD_BOUND_FACTOR kappa + 1) u |t|: kappa the root's condition number
(bench/exact.py, `condition`), u the unit roundoff of the method's precision.
A forward-error bound for the tables' share "within tolerance" only — not
the vectors' tolerance constant K (conformance/generator/tolerance.py),
which sizes their intervals as K u kappa + ulp(t) and grades them."""

KAPPA_ILL = 100
"""A root with kappa above this is flagged ill-conditioned (the 1-ulp goal skips it)."""

UNIT_ROUNDOFF = {p.name: p.u for p in precision.PRECISIONS}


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
    spacing = np.spacing(np.abs(t).astype(PRECISIONS[precision])).astype(np.float64)
    # A root at 0 (or a subnormal one) has the smallest subnormal for its ulp:
    # at binary64 an error above 1e-15 there is more ulps than binary64 holds,
    # and inf is the right count.  (`errors` leaves such roots out of its
    # statistics: the vectors flag them root-near-zero.)
    with np.errstate(over="ignore"):
        return np.abs(t_hat - t) / spacing


def errors(t_hat, t, kappa, precision):
    """Error statistics of one method on one set of rays."""
    hit, hit_hat = ~np.isnan(t), ~np.isnan(t_hat)
    both = hit & hit_hat
    # Ulps are measured on roots of normal magnitude: a root at 0 (or a
    # subnormal one) has no relative error to speak of, and its ulp, the
    # smallest subnormal, would make any honest error look infinite.
    measured = both & (np.abs(t) >= np.finfo(PRECISIONS[precision]).tiny)
    e = ulps(t_hat[measured], t[measured], precision)
    u = UNIT_ROUNDOFF[precision]
    bound = (FORWARD_BOUND_FACTOR * kappa[both] + 1) * u * np.abs(t[both])
    inside = np.zeros(len(t), bool)
    inside[both] = np.abs(t_hat[both] - t[both]) <= bound
    inside[~hit & ~hit_hat] = True
    well = measured & (kappa <= KAPPA_ILL)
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


def number(x):
    """A measured number as every table of the benchmark writes it (console,
    report, summary): three digits, in exponent form beyond 10^4 or below
    10^-2; '–' for None (nothing to measure it on)."""
    if x is None:
        return "–"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-2:
        return f"{x:.1e}"
    return f"{x:.3g}"


def per_second(x):
    """A rate as the tables write it: 17.9 M, 437 k."""
    return f"{x / 1e6:.3g} M" if x >= 1e6 else f"{x / 1e3:.3g} k"

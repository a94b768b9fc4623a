"""The plane's cases on arrays: expected values, intervals and outcomes, settled with proof.

`columns(P, D, N, d, normalize, precision)` gives, for N plane cases, the
arrays that conformance/bulk/columns.py's `from_cases` lays out from the
exact generator's records (conformance/generator/plane.py: plane_case) —
expected (kind, count, value0) and one outcome row per case (case, rank,
error, flags, count, t_lo0, t_hi0) — and a mask `settled` where they are the
generator's bit for bit; the other rows are the exact generator's to build.

As fast_sphere's first stage: the root t is rounded once in double-word
arithmetic where Ziv's test proves it (fast_double_word); every other
operand of the interval — the point X = P + D t, D.N (of the unit direction
where normalized), the unit direction itself (math.hypot's, faithful) — is
only bounded, and the interval is formed by plane._rounded_outcomes'
binary64 operations from the low ends and from the high ends (each is
monotone in them), the exponents eD and eL that scale them required the same
at both.  A row settles where both give the same interval ends and that
interval is in [0, top] (one hit) or out of it (none), the ray certainly not
near parallel (|D.N| above its perturbation), the case certainly not `exact`
(the exact t is no number of the precision, so plane_exact's quotient is
not), and its magnitudes within [2**-300, 2**300] (or 0).
"""
import numpy as np

from . import fast_double_word as dw
from .fast_sphere import FastColumns, checked, in_chunks, in_range, ulp, ulp32, widen_bounds
from ..generator.tolerance import K
from ..operations import ANSWER_KINDS, NO_HIT
from ..precision import BINARY32
from .kernels.vector import pow2

_HITS = ANSWER_KINDS.index("hits")


def of_inputs(inputs, precision):
    """`columns` of the plane's input columns (operations.Layout's names)."""
    vector = lambda name: np.stack([inputs[f"{name}{i}"] for i in range(3)], axis=1)
    return columns(vector("origin"), vector("direction"), vector("normal"), inputs["distance"],
                   inputs["normalize"] == 1, precision)


def columns(P, D, N, d, normalize, precision):
    """FastColumns of the cases Plane(d[i], N[i]).intersection(Ray(P[i], D[i],
    normalize[i])) at `precision`: P, D, N (n, 3) binary64 arrays (binary32 numbers at
    binary32), d (n,), normalize (n,) bools."""
    grade, arrays = checked(precision, {"P": P, "D": D, "N": N}, "d", d, normalize)
    return in_chunks(_columns, arrays, grade, len(arrays[-1]), "plane")


def _exponent(values):
    """plane._exponent per row: frexp's exponent of the largest |x| (0 if all are 0)."""
    big = np.abs(values[0])
    for x in values[1:]:
        big = np.maximum(big, np.abs(x))
    return np.frexp(big)[1]


def _columns(P, D, N, d, normalize, grade, offset):
    n = len(normalize)
    P, D, N = (tuple(np.ascontiguousarray(v[:, i]) for i in range(3)) for v in (P, D, N))
    ok, _ = in_range((*P, *D, *N, d), grade, offset)
    Ku, top, eps = K * grade.u, grade.max, 2.0 ** -52

    # ---- the exact quantities: n = P.N + d, m = D.N, t = -n/m (times |D|), X = P - D n/m
    num = dw.add(dw.add(dw.add(dw.product(P[0], N[0]), dw.product(P[1], N[1])),
                        dw.product(P[2], N[2])), dw.exact(d))
    m = dw.add(dw.add(dw.product(D[0], N[0]), dw.product(D[1], N[1])), dw.product(D[2], N[2]))
    a = dw.add(dw.add(dw.product(D[0], D[0]), dw.product(D[1], D[1])), dw.product(D[2], D[2]))
    length = dw.sqrt(a)
    t_raw = dw.neg(dw.div(num, m))
    t_exact = tuple(np.where(normalize, u, w) for u, w in zip(dw.mul(t_raw, length), t_raw))
    t = dw.rounded(t_exact) + 0.0
    X_lo, X_hi = zip(*(dw.span(dw.add(dw.exact(P[i]), dw.times(t_raw, D[i]))) for i in range(3)))

    # ---- the generator's scalings (plane._rounded_outcomes), each exponent the same at
    # the low and the high ends ----
    eN = _exponent(N)
    # the direction as used: D, or D 2**-e / hypot(D 2**-e) (tolerance.direction_used),
    # hypot within 2**-48 of |D 2**-e| (faithful; exact where one component is nonzero)
    e = _exponent(D)
    w = [x * pow2(-e, np.float64) for x in D]
    hyp = np.sqrt((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2])
    single = ((D[0] != 0).astype(int) + (D[1] != 0) + (D[2] != 0)) == 1
    H_lo = np.where(single, hyp, hyp * (1 - 2.0 ** -48))
    H_hi = np.where(single, hyp, hyp * (1 + 2.0 ** -48))
    Du_lo = [np.where(normalize, np.abs(x) / H_hi, np.abs(y)) for x, y in zip(w, D)]
    Du_hi = [np.where(normalize, np.abs(x) / H_lo, np.abs(y)) for x, y in zip(w, D)]
    eD = _exponent(Du_lo)
    ok &= eD == _exponent(Du_hi)
    dN = d * pow2(np.clip(-eN, -1000, 1000), np.float64)        # ldexp(d, -eN)
    aX_lo = [np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
             for lo, hi in zip(X_lo, X_hi)]
    aX_hi = [np.maximum(np.abs(lo), np.abs(hi)) for lo, hi in zip(X_lo, X_hi)]
    eL = _exponent([*P, *aX_lo, dN])
    ok &= eL == _exponent([*P, *aX_hi, dN])
    down_N, down_D = pow2(np.clip(-eN, -1000, 1000), np.float64), pow2(np.clip(-eD, -1000, 1000), np.float64)
    down_L = pow2(np.clip(-eL, -1000, 1000), np.float64)
    Ns = [x * down_N for x in N]
    Ps = [x * down_L for x in P]
    ds = dN * down_L                                             # ldexp(d, -eN - eL)
    Ds_lo, Ds_hi = [x * down_D for x in Du_lo], [x * down_D for x in Du_hi]
    DN_lo = (np.abs(Ds_lo[0] * Ns[0]) + np.abs(Ds_lo[1] * Ns[1])) + np.abs(Ds_lo[2] * Ns[2])
    DN_hi = (np.abs(Ds_hi[0] * Ns[0]) + np.abs(Ds_hi[1] * Ns[1])) + np.abs(Ds_hi[2] * Ns[2])
    # D.N scaled, rounded once by the generator: of the unit direction where normalized
    m_used = tuple(np.where(normalize, u, v) for u, v in zip(dw.div(m, length), m))
    scale_m = pow2(np.clip(-eN - eD, -1000, 1000), np.float64)
    m_lo, m_hi = dw.span(m_used)
    am_lo = np.where((m_lo <= 0) & (m_hi >= 0), 0.0, np.minimum(np.abs(m_lo), np.abs(m_hi))) * scale_m
    am_hi = np.maximum(np.abs(m_lo), np.abs(m_hi)) * scale_m
    # not near parallel: |m| > dm = K u 2 DN, at every value either may take
    ok &= am_lo > Ku * 2 * DN_hi

    # ---- the interval: widen(t, ldexp(K u kappa, eL - eD) + ulp(t)) ----
    ts = t * pow2(np.clip(eD - eL, -1000, 1000), np.float64)      # ldexp(t, eD - eL)
    up = pow2(np.clip(eL - eD, -1000, 1000), np.float64)
    extra = ulp32(t) if grade is BINARY32 else ulp(t)
    half = []
    for Ds, aX, am in ((Ds_lo, aX_lo, am_hi), (Ds_hi, aX_hi, am_lo)):
        Xs = [x * down_L for x in aX]
        S1 = (np.abs(Ns[0]) * (np.abs(Ps[0]) + np.abs(ts * Ds[0]))
              + np.abs(Ns[1]) * (np.abs(Ps[1]) + np.abs(ts * Ds[1]))) \
            + np.abs(Ns[2]) * (np.abs(Ps[2]) + np.abs(ts * Ds[2]))
        S2 = (np.abs(Xs[0] * Ns[0]) + np.abs(Xs[1] * Ns[1])) + np.abs(Xs[2] * Ns[2])
        kappa = ((S1 + S2) + np.abs(ds)) / am
        half.append(Ku * kappa * up + extra)
    lo, hi, known = widen_bounds(t, half[0], half[1])
    inside, outside = (lo >= 0) & (hi <= top), (hi < 0) | (lo > top)
    # not `exact`: the exact t is no number of the precision (plane_exact divides -n by m,
    # the unit direction's where normalized, and the quotient must be one)
    not_exact = np.abs(t_exact[1]) > t_exact[2]
    if grade is BINARY32:
        not_exact |= t.astype(np.float32).astype(np.float64) != t
    settled = (ok & known & (inside | outside) & not_exact & (t != 0) & np.isfinite(t)
               & (np.abs(t) < 2.0 ** 1000) & (np.abs(eL - eD) < 1000) & (np.abs(eL) < 1000)
               & (np.abs(eN) < 1000) & (np.abs(eN + eD) < 1000))
    for x in (*aX_hi, am_hi, half[1]):
        settled &= np.isfinite(x)

    count = np.where(settled & (t >= 0), 1, 0).astype(np.int64)
    expected = {"kind": np.full(n, _HITS, np.int64), "count": count,
                "value0": np.where(count == 1, t, NO_HIT)}
    kept = np.where(inside, 1, 0).astype(np.int64)
    nan = np.full(n, np.nan)
    outcomes = {"case": np.arange(n, dtype=np.int64), "rank": np.zeros(n, np.int64),
                "error": np.zeros(n, np.int64), "flags": np.zeros(n, np.int64), "count": kept,
                "t_lo0": np.where(kept == 1, lo, nan), "t_hi0": np.where(kept == 1, hi, nan)}
    return FastColumns(expected, outcomes, settled)

"""The binary32 rung of spec/15 ("Binary32 answers, mostly in binary32") over arrays of rays.

reference.rounded.binary32_roots operation for operation: chapter 5's stable
roots in binary32 (conformance.bulk.kernels.sphere's, the same numpy float32
operations), one Newton step in binary64, and the test that the residual
changes sign across the candidate's binary32 rounding cell, each end's sign
certified by the residual's error bound.  A ray it does not settle is left
(NaN roots) to the next rung of conformance.bulk.kernels.rounds_once.
"""
import numpy as np

from .sphere import stable_roots
from .vector import dot, exponent, scaled, split_exponent, unscale

BOUND = 2.0 ** -48
"""The residual's error bound is BOUND times the computed sum of its terms' squares (spec/15)."""
LEAST = 2.0 ** -125
"""The least |v| the rung answers: it and its lower neighbour normal binary32 numbers."""


def binary32_stable_roots(P, D, C, r):
    """(near, far, ok): reference.rounded.binary32_stable_roots on binary32 arrays
    (component triples and r), ok where it gives two roots."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        f = (P[0] - C[0], P[1] - C[1], P[2] - C[2])
        finite = np.isfinite(f[0]) & np.isfinite(f[1]) & np.isfinite(f[2])
        f = tuple(np.where(finite, x, 0) for x in f)
        D, e = split_exponent(D)
        s = exponent(*f, r)
        *f, r = scaled((*f, r), -s)
        near, far, hit, tangent = stable_roots(D, tuple(f), r)
        near, far = unscale(near, e - s), unscale(far, e - s)
    return near, far, finite & hit & ~tangent


def cell(v):
    """(lo, hi): reference.rounded.binary32_cell of the float32 array v, as binary64."""
    big = np.abs(v)
    bits = big.view(np.uint32)
    below = (bits - np.uint32(1)).view(np.float32).astype(np.float64)
    with np.errstate(over="ignore"):
        above = (bits + np.uint32(1)).view(np.float32).astype(np.float64)
    big = big.astype(np.float64)
    lo, hi = (big + below) * 0.5, (big + above) * 0.5
    positive = v > 0
    return np.where(positive, lo, -hi), np.where(positive, hi, -lo)


def certified_residual(f, x, r_square, m):
    """reference.rounded.certified_residual over arrays: (g, bound)."""
    p = [xi * m for xi in x]
    w = [fi + pi for fi, pi in zip(f, p)]
    g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
    A = [np.abs(fi) + np.abs(pi) for fi, pi in zip(f, p)]
    return g, BOUND * (((A[0] * A[0] + A[1] * A[1]) + A[2] * A[2]) + r_square)


def binary32_roots(P, D, C, r, normalize):
    """(settled, (near, far)) as reference.rounded.binary32_roots: binary64 arrays
    of binary32 values (component triples, r, normalize (N,) bools); the roots
    rounded once to binary32 (as binary64) where `settled`, NaN elsewhere."""
    P32, D32, C32 = (tuple(c.astype(np.float32) for c in v) for v in (P, D, C))
    near, far, ok = binary32_stable_roots(P32, D32, C32, r.astype(np.float32))
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        ok &= np.isfinite(near) & np.isfinite(far)
        f = tuple(p - c for p, c in zip(P, C))
        r_square = r * r
        n = np.sqrt(dot(D, D))
        x = tuple(np.where(normalize, d / n, d) for d in D)
        n = np.where(normalize, n, 1.0)
        roots = []
        for sign, tau in ((1, near), (-1, far)):
            tau = tau.astype(np.float64)
            w = [fi + di * tau for fi, di in zip(f, D)]
            g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
            slope = 2 * dot(w, D)
            v = ((tau - g / slope) * n).astype(np.float32)
            ok &= (np.abs(v) >= LEAST) & (np.abs(v) < np.inf)
            lo, hi = cell(v)
            positive = v > 0
            outer, inner = np.where(positive, hi, lo), np.where(positive, lo, hi)
            g_outer, bound = certified_residual(f, x, r_square, outer)
            g_inner, _ = certified_residual(f, x, r_square, inner)
            g_lo, g_hi = np.where(positive, g_inner, g_outer), np.where(positive, g_outer, g_inner)
            ok &= (sign * g_lo > bound) & (sign * g_hi < -bound)
            roots.append(v.astype(np.float64))
    return ok, tuple(np.where(ok, t, np.nan) for t in roots)

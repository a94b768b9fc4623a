"""Ray/sphere intersections over arrays of rays: the lab's quadratic and the stable one.

Both functions mirror reference/sphere.py (spec/05-sphere.md) operation by
operation — the same products and sums in the same order, the same branch
points turned into masks — so that at binary64 they return the very bits of
`Sphere.intersections_naive` and `Sphere.intersections`; at binary32 every
operation is a binary32 operation.  Results follow the lab's conventions:
(count, t1, t2), t1 < t2 when count is 2, NO_HIT (-1) in place of an absent
root, a tangent ray one root, t = 0 a hit, -0.0 returned as +0.0, and a root
beyond the dtype's largest finite value no hit.
"""
import numpy as np

from . import chunks
from .vector import components, dot, exponent, ldexp, require_finite, \
    require_nonzero_rows, resolve_dtype, scalars, scaled, split_exponent, unscale, vectors

NO_HIT = -1.0


def rays(P, D, dtype):
    """(P, D, N): origins and directions as (N, 3) arrays of `dtype` (shapes checked)."""
    P = np.atleast_2d(vectors(P, "P", dtype))
    D = np.atleast_2d(vectors(D, "D", dtype))
    if P.shape != D.shape:
        raise ValueError(f"P and D must have the same shape, got {P.shape} and {D.shape}")
    return P, D, P.shape[0]


def check_rays(P, D, offset=0):
    """Errors naming the argument for a non-finite P or D, or a zero D."""
    require_finite(P, "P", offset)
    require_finite(D, "D", offset)
    require_nonzero_rows(D, "D", offset)


def spheres(C, r, dtype, n):
    """(C, r) as arrays of `dtype` broadcastable to N rays (shapes checked)."""
    return vectors(C, "C", dtype, n), scalars(r, "r", dtype, n)


def check_spheres(C, r, offset=0):
    """Errors naming the argument for a non-finite C or r, or r <= 0."""
    require_finite(C, "C", offset)
    require_finite(r, "r", offset)
    if not (r > 0).all():
        raise ValueError(f"r must be > 0, got {r[r <= 0].flat[0]!r}")


def lab_convention(first, second, has_first, has_second):
    """(count, t1, t2) from up to two roots in increasing order, keeping 0 <= t < inf.

    As reference.sphere.lab_convention: a NaN fails both comparisons and is
    dropped; + 0.0 turns a root of -0.0 into 0.0; two equal roots count once.
    """
    with np.errstate(invalid="ignore"):
        valid1 = has_first & (first >= 0) & (first < np.inf)
        valid2 = has_second & (second >= 0) & (second < np.inf)
    # two roots that round to the same t are one intersection (decision 1)
    valid2 = valid2 & ~(valid1 & (second == first))
    dtype = first.dtype.type
    no_hit = dtype(NO_HIT)
    count = valid1.astype(np.int8) + valid2.astype(np.int8)
    t1 = np.where(valid1, first + 0.0, np.where(valid2, second + 0.0, no_hit))
    t2 = np.where(valid1 & valid2, second + 0.0, no_hit)
    return count, t1, t2


def intersections_naive(P, D, C, r, dtype=np.float64):
    """The lab's a, b, c and (-b -+ sqrt(b^2 - 4ac)) / 2a, exactly as given.

    P, D: (N, 3) origins and directions (D as the ray holds it: normalize it
    first with batch.vector.normalized for a normalize=True ray); C: (3,) or
    (N, 3) centers; r: scalar or (N,) radii.  Returns (count, t1, t2).
    """
    return _evaluate(kernel_naive, P, D, C, r, dtype)


def kernel_naive(P, D, C, r):
    """intersections_naive on one slice, P, D, C as component triples."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        a = dot(D, D)
        b = 2 * (dot(P, D) - dot(D, C))
        c = dot(P, P) + dot(C, C) - 2 * dot(P, C) - r * r
        disc = b * b - 4 * a * c
        # disc may be inf or NaN once b*b overflows; so are the roots then,
        # and lab_convention drops them, as the reference does.
        hit = ~(disc < 0)
        tangent = disc == 0
        root = np.sqrt(np.where(hit, disc, 0))
        near = np.where(tangent, -b / (2 * a), (-b - root) / (2 * a))
        far = (-b + root) / (2 * a)
    return lab_convention(near, far, hit, hit & ~tangent)


def intersections_stable(P, D, C, r, dtype=np.float64):
    """(count, t1, t2) by the stable formulation of spec/05-sphere.md.

    Arguments as for intersections_naive.  At binary64 the result is, bit
    for bit, reference.sphere.intersections_stable's.
    """
    return _evaluate(kernel_stable, P, D, C, r, dtype)


def _evaluate(kernel, P, D, C, r, dtype):
    """The kernel over slices of the rays (batch.chunks), each checked first."""
    dtype = resolve_dtype(dtype)
    P, D, n = rays(P, D, dtype)
    C, r = spheres(C, r, dtype, n)

    def work(P, D, C, r, offset):
        check_rays(P, D, offset)
        check_spheres(C, r, offset)
        return kernel(components(P), components(D), components(C), r)
    return chunks.evaluate(work, n, (P, D, C, r), (), (np.int8, dtype, dtype))


# <<A range where the scalings change nothing>>: scaling by a power of two
# commutes with every sum, and with every product, quotient and square root
# whose exact result is a normal number (sums whose result is subnormal are
# exact).  If every nonzero |D_i|, |f_i| and r lies in [2**-k, 2**k], both
# the scaled problem (inputs in [2**(-2k-1), 1)) and the unscaled one keep
# every such result normal.  The tightest link: b = 2 f.D is 0 or at least
# 2**(-2m-p+2) (a sum of products of size >= 2**-2m), so h = b/2a, D_i h and
# l_i = f_i - D_i h are 0 or at least 2**(-3m-2p), and l_i**2 >= 2**(-6m-4p),
# with m = 2k + 1 in the scaled problem and p the precision: normal for
# k <= 67 at binary64 (the others — 4a(r + |l|)(r - |l|) >= 2**(-6m-3p+3),
# the roots, overflow at 2**(12k+12) — allow more).  So a slice inside
# [2**-60, 2**60] skips the scalings with the same bits.  At binary32 the
# same bound gives k <= 2, a range typical rays leave: no skip there.
SAFE_EXPONENT = {np.float64: 60}


def in_safe_range(k, *arrays):
    """Every nonzero |x| of the arrays in [2**-k, 2**k]."""
    lo, hi = 2.0 ** -k, 2.0 ** k
    for x in arrays:
        a = np.abs(x)
        if not ((a <= hi).all() and ((a >= lo) | (a == 0)).all()):
            return False
    return True


def kernel_stable(P, D, C, r):
    """intersections_stable on one slice, P, D, C as component triples."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        f = (P[0] - C[0], P[1] - C[1], P[2] - C[2])
        k = SAFE_EXPONENT.get(r.dtype.type)
        if k is not None and in_safe_range(k, *D, *f, r):
            return _stable_scaled(D, f, r, None)
        # <<Scale the direction by a power of two>>
        D, e = split_exponent(D)
        # <<Scale the sphere relative to its center by a power of two>>
        f, p = difference(P, C, f)
        s = exponent(*f, ldexp(r, -p))
        f, r = scaled(f, -s), ldexp(r, -p - s)
        return _stable_scaled(D, f, r, e - s - p)


def difference(P, C, f):
    """(f, p) per row as reference.sphere.difference, given f = P - C: where a
    component of f overflowed, P/2 - C/2 and p = 1; elsewhere f and p = 0."""
    with np.errstate(over="ignore"):
        over = ~(np.isfinite(f[0]) & np.isfinite(f[1]) & np.isfinite(f[2]))
        p = over.astype(np.int32)
        if not over.any():
            return f, p
        half = tuple(P[i] * 0.5 - C[i] * 0.5 for i in range(3))
        return tuple(np.where(over, half[i], f[i]) for i in range(3)), p


def _stable_scaled(D, f, r, e):
    """The stable roots of the scaled problem, unscaled by 2**-e (e None: not scaled)."""
    near, far, hit, tangent = stable_roots(D, f, r)
    if e is not None:
        near, far = unscale(near, e), unscale(far, e)
    return lab_convention(near, far, hit, hit & ~tangent)


def stable_roots(D, f, r):
    """(near, far, hit, tangent): the stable roots of the scaled problem, increasing."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        # <<Compute the quadratic's coefficients about the center>>
        a = dot(D, D)
        b = 2 * dot(f, D)
        c = dot(f, f) - r * r
        # <<Compute the discriminant without cancellation>>
        h = b / (2 * a)
        l = (f[0] - D[0] * h, f[1] - D[1] * h, f[2] - D[2] * h)
        l_len = np.sqrt(dot(l, l))
        discrim = 4 * a * (r + l_len) * (r - l_len)
        hit = ~(discrim < 0)
        # <<Compute the roots without cancellation>>
        tangent = discrim == 0
        q = -0.5 * (b + np.copysign(np.sqrt(np.where(hit, discrim, 0)), b))
        t0, t1 = q / a, c / q
        # sorted((t0, t1)) puts t1 first only if t1 < t0 (so never for a NaN).
        swap = t1 < t0
        near = np.where(tangent, -b / (2 * a), np.where(swap, t1, t0))
        far = np.where(swap, t0, t1)
    return near, far, hit, tangent

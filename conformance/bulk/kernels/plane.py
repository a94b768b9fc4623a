"""Ray/plane intersections X.N + d = 0 over arrays of rays.

`intersection` mirrors reference/plane.py (spec/04-plane.md) operation by
operation: the lab's t = -(P.N + d) / (D.N), which chapter 4 shows is
already backward stable, with each product formed from frexp mantissas and
the sums scaled by powers of two so that nothing overflows or underflows
(spec/04, 'Range'), so the plane has one formula, not two.  At binary64 it
returns the bits of `Plane.intersection`; at binary32 every operation is
binary32, and the same scaling keeps D.N and P.N + d in binary32's range.  Returns
t, or NO_HIT (-1) for no hit: D.N = 0, t < 0, or t beyond the dtype's
largest finite value; -0.0 is returned as +0.0.
"""
import numpy as np

from . import chunks
from .sphere import NO_HIT, check_rays, rays
from .vector import components, ldexp, require_finite, require_nonzero_rows, resolve_dtype, \
    scalars, unscale, vectors


def planes(N, d, dtype, n):
    """(N, d) as arrays of `dtype` broadcastable to n rays (shapes checked)."""
    return vectors(N, "N", dtype, n), scalars(d, "d", dtype, n)


def check_planes(N, d, offset=0):
    """Errors naming the argument for a non-finite N or d, or a zero N."""
    require_finite(N, "N", offset)
    require_finite(d, "d", offset)
    require_nonzero_rows(N, "N", offset)


def intersection(P, D, N, d, dtype=np.float64):
    """t = -(P.N + d) / (D.N), a hit when t >= 0; NO_HIT when D.N = 0.

    P, D: (N, 3) origins and directions (normalize D first, with
    batch.normalize, for a normalize=True ray); N: (3,) or (N, 3) normals;
    d: scalar or (N,).
    """
    dtype = resolve_dtype(dtype)
    P, D, n = rays(P, D, dtype)
    N, d = planes(N, d, dtype, n)

    def work(P, D, N, d, offset):
        check_rays(P, D, offset)
        check_planes(N, d, offset)
        return (kernel(components(P), components(D), components(N), d),)
    return chunks.evaluate(work, n, (P, D, N, d), (), (dtype,))[0]


def scaled_dot(u, w, extra=None):
    """(s, E) per row with u.w + extra = s 2**E, as reference.plane.scaled_dot:
    each product from frexp mantissas, the terms summed left to right."""
    terms = []
    for x, y in zip(u, w):
        (mx, ex), (my, ey) = np.frexp(x), np.frexp(y)
        terms.append((mx * my, ex + ey))
    if extra is not None:
        terms.append(np.frexp(extra))
    # a zero term has mantissa 0 and no exponent worth scaling to
    E = np.zeros(np.broadcast_shapes(*(m.shape for m, _ in terms)), np.int32)
    E = E + np.iinfo(np.int32).min
    for m, e in terms:
        E = np.where(m != 0, np.maximum(E, e), E)
    E = np.where(E == np.iinfo(np.int32).min, 0, E)
    total = None
    for m, e in terms:
        term = ldexp(m, e - E)
        total = term if total is None else total + term
    return total, E


def kernel(P, D, N, d):
    """intersection on one slice, P, D, N as component triples (spec/04, 'Range')."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        m, e_m = scaled_dot(D, N)
        n, e_n = scaled_dot(P, N, d)
        (n, h), (m, g) = np.frexp(n), np.frexp(m)
        t = unscale(-n / m, e_m + g - e_n - h)
        valid = (m != 0) & (t >= 0) & (t < np.inf)
    return np.where(valid, t + 0.0, t.dtype.type(NO_HIT))

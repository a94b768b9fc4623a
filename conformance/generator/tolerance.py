"""Tolerances from conditioning: |t_hat - t*| <= K u kappa + ulp(t*), per precision.

For a root t* of g(t; x) = 0, implicit differentiation gives
dt/dx_i = -(dg/dx_i)/(dg/dt), and the componentwise condition number is
kappa = sum_i |dt/dx_i| |x_i|: the largest first-order change of t* when
every input moves by at most one part in 1/u of itself.  A backward-stable
implementation returns the exact root of inputs perturbed by a few u, so it
lands within K u kappa of t*, K a small constant measured in spec/13.  One
ulp of t* at the grading precision is added for the final rounding and the
subnormal range.  The bounds are computed in binary64 and rounded outward;
they are tolerances, not expected values, so they need no exactness — only
no overflow on the way (each is formed as a ratio of like-sized terms).
"""
import math

from .exact import divide

K = 8
"""The tolerance constant K of every case (spec/13-exact-values-and-tolerances.md, "The value of K")."""


def widen(t, half):
    """The interval [t - half, t + half], rounded outward, bounds as floats.

    A t past the largest binary64 (inf: no hit, decision 10) stays [inf, inf]."""
    if not math.isfinite(t):
        return [t, t]
    if t == 0:
        return [-half, half]      # exact: no rounding to widen (one ulp of 0 stays one ulp)
    lo, hi = t - half, t + half
    return [math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)]


def scaled_length(D):
    """|D| without overflow or underflow on the way: D scaled by a power of two first."""
    e = math.frexp(max(map(abs, D)))[1]
    return math.ldexp(math.hypot(*[math.ldexp(x, -e) for x in D]), e)


def direction_used(D, normalize):
    """The direction as the implementation uses it: D, or D/|D| in binary64 (scaled first)."""
    if not normalize:
        return tuple(D)
    e = math.frexp(max(map(abs, D)))[1]
    w = [math.ldexp(x, -e) for x in D]
    n = math.hypot(*w)
    return tuple(x / n for x in w)


def approx_unit(ints):
    """The unit vector along an integer vector, in floats (zero vector: zeros)."""
    big = max(abs(x) for x in ints).bit_length()
    if big == 0:
        return (0.0, 0.0, 0.0)
    v = [divide(x, 1, 60 - big) for x in ints]
    n = math.hypot(*v)
    return tuple(x / n for x in v)


def ldexp_inf(x, e):
    """x 2**e, +-inf past binary64's range."""
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.copysign(math.inf, x)

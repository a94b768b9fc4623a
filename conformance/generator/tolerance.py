"""Tolerances from conditioning: |t_hat - t*| <= K u kappa + ulp(t*), per precision.

For a root t* of g(t; x) = 0, implicit differentiation gives
dt/dx_i = -(dg/dx_i)/(dg/dt), and the componentwise condition number is
kappa = sum_i |dt/dx_i| |x_i|: the largest first-order change of t* when
every input moves by at most one part in 1/u of itself.  A backward-stable
implementation returns the exact root of inputs perturbed by a few u, so it
lands within K u kappa of t*, K a small constant measured in spec/13.  One
ulp of t* at the grading precision is added for the final rounding and the
subnormal range.  The bounds are computed in binary64 and rounded outward,
with no overflow on the way (each is formed as a ratio of like-sized terms).
They are tolerances, not expected values, so they need not be exact; but
they are written into the vectors, so the order of their binary64
operations is part of the format (spec/13, "The bounds' arithmetic"): each
is written once, here and in sphere_tolerance.py, plane.py, point_at.py and
normal_at.py, and the one-pass sphere (sphere_fast.py) repeats those
operations in the same order, held to the same bits by its test.
"""
import math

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


def unit_direction(D0, D1, D2):
    """(|D|, D0/|D|, D1/|D|, D2/|D|), |D| = hypot(D 2**-e) 2**e with e the exponent of the
    largest |D_i|: no overflow or underflow on the way.  The sphere's part-by-part
    conditioning and its one pass (sphere_fast.py) both call this.  Where 2**-e is a
    normal number the scaling is a product by it (what math.ldexp gives, exactly, and
    cheaper); elsewhere math.ldexp itself."""
    e = math.frexp(max(abs(D0), abs(D1), abs(D2)))[1]
    if -1000 < e < 1000:
        down = math.ldexp(1.0, -e)
        length = math.hypot(D0 * down, D1 * down, D2 * down) * math.ldexp(1.0, e)
    else:
        length = math.ldexp(math.hypot(math.ldexp(D0, -e), math.ldexp(D1, -e),
                                       math.ldexp(D2, -e)), e)
    return length, D0 / length, D1 / length, D2 / length


def direction_used(D, normalize):
    """The direction as the implementation uses it: D, or D/|D| in binary64 (scaled first)."""
    if not normalize:
        return tuple(D)
    e = math.frexp(max(map(abs, D)))[1]
    w = [math.ldexp(x, -e) for x in D]
    n = math.hypot(*w)
    return tuple(x / n for x in w)


def approx_unit(ints):
    """The unit vector along an integer vector (x0, x1, x2), in floats (zero vector: zeros):
    each integer rounded once to a float, then divided by their hypot.  Integers past
    2**1022 are scaled to about 2**60 first (int / int rounds once, as exact.divide):
    rounding commutes with a scaling by a power of two short of overflow and
    underflow, and so do hypot and the quotients.  The sphere's part-by-part
    conditioning and its one pass (sphere_fast.py) both call this."""
    x0, x1, x2 = ints
    big = max(abs(x0), abs(x1), abs(x2)).bit_length()
    if big == 0:
        return (0.0, 0.0, 0.0)
    if big <= 1022:
        v0, v1, v2 = float(x0), float(x1), float(x2)
    else:
        den = 1 << big - 60
        v0, v1, v2 = x0 / den, x1 / den, x2 / den
    n = math.hypot(v0, v1, v2)
    return v0 / n, v1 / n, v2 / n


def ldexp_inf(x, e):
    """x 2**e, +-inf past binary64's range."""
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.copysign(math.inf, x)

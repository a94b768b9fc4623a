# Tangled from spec/01-conventions.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Vectors: triples of binary64, and the checks that turn arguments into them."""
import math
from collections.abc import Mapping, Sequence, Set
from numbers import Real


def real(value, name):
    """`value` as a finite float, or an error that names `name`."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, not {type(value).__name__}")
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{name} = {value!r} does not fit in binary64") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return x


class Vec3(tuple):
    """A triple of floats with the arithmetic the intersection equations need."""
    __slots__ = ()

    def __new__(cls, x, y, z):
        return tuple.__new__(cls, (x, y, z))

    x = property(lambda self: self[0])
    y = property(lambda self: self[1])
    z = property(lambda self: self[2])

    def __add__(self, other):
        return Vec3(self[0] + other[0], self[1] + other[1], self[2] + other[2])

    def __sub__(self, other):
        return Vec3(self[0] - other[0], self[1] - other[1], self[2] - other[2])

    def __mul__(self, s):
        return Vec3(self[0] * s, self[1] * s, self[2] * s)

    __rmul__ = __mul__

    def __truediv__(self, s):
        return Vec3(self[0] / s, self[1] / s, self[2] / s)

    def __neg__(self):
        return Vec3(-self[0], -self[1], -self[2])

    def dot(self, other):
        return self[0] * other[0] + self[1] * other[1] + self[2] * other[2]

    def length(self):
        # hypot, not sqrt(dot): no overflow or underflow of the squares,
        # and CPython's hypot is accurate to within one ulp.
        return math.hypot(*self)

    def __repr__(self):
        return f"Vec3({self[0]!r}, {self[1]!r}, {self[2]!r})"


def triple(value, name, part="component"):
    """`value` — an ordered sequence of three finite reals — as a list of floats."""
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a sequence of three numbers, not a string")
    if isinstance(value, (Set, Mapping)):
        # a set's order is an accident of hashing, a mapping iterates its keys
        raise TypeError(f"{name} must be an ordered sequence of three numbers, "
                        f"not an unordered {type(value).__name__}")
    if not (isinstance(value, Sequence) or hasattr(value, "__array__")):
        raise TypeError(f"{name} must be a sequence of three numbers, "
                        f"not {type(value).__name__}")
    items = list(value)
    if len(items) != 3:
        raise ValueError(f"{name} must have three {part}s, got {len(items)}")
    return [real(v, f"{name}[{i}]") for i, v in enumerate(items)]


def vector(value, name):
    """`value` — three finite reals — as a Vec3, or an error naming `name`."""
    return Vec3(*triple(value, name))


def exponent(*xs):
    """The e with max |x| in [2**(e-1), 2**e); the xs are finite, not all zero."""
    return math.frexp(max(abs(x) for x in xs))[1]


def scaled(v, k):
    """v * 2**k, exact unless a component leaves binary64's normal range."""
    return Vec3(math.ldexp(v[0], k), math.ldexp(v[1], k), math.ldexp(v[2], k))


def split_exponent(v):
    """(v', e) with v = v' * 2**e exactly and max |v'_i| in [1/2, 1); v != 0."""
    # Scaling down can flush to zero a component below 2**-1075 times the
    # largest: a normwise perturbation of v far below one ulp.  Harmless for
    # the sphere and for lengths; not for a plane's D.N (chapter 4).
    e = exponent(*v)
    return scaled(v, -e), e


def unscale(t, e):
    """t * 2**-e, exact unless it leaves binary64's range (then inf or 0)."""
    try:
        return math.ldexp(t, -e)
    except OverflowError:
        return math.copysign(math.inf, t)


def normalized(v, name):
    """v / |v|, computed without overflow; an error naming `name` if v = 0."""
    if v == (0.0, 0.0, 0.0):
        raise ValueError(f"{name} must not be the zero vector")
    w, _ = split_exponent(v)
    return w / w.length()

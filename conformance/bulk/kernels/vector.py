"""Arrays of vectors: the checks, the power-of-two scaling and the norm, per dtype.

Each function mirrors one of reference/vector.py operation by operation, so
that at binary64 the results are the same bits; at binary32 every operation
runs in binary32 (constants are 0-d arrays of the dtype or Python scalars,
which numpy 2 treats as "weak" and never lets widen an array).
"""
import sys

import numpy as np

PRECISIONS = {"binary32": np.float32, "binary64": np.float64}


def resolve_dtype(dtype):
    """np.float32 or np.float64, from a dtype or a precision name."""
    dtype = PRECISIONS.get(dtype, dtype)
    try:
        dtype = np.dtype(dtype).type
    except TypeError:
        dtype = None
    if dtype not in (np.float32, np.float64):
        raise TypeError("dtype must be np.float32, np.float64, 'binary32' or "
                        f"'binary64', not {dtype!r}")
    return dtype


def vectors(value, name, dtype, n=None):
    """`value` as an (N, 3) or (3,) array of `dtype`, or an error naming `name`.

    Converting binary64 input to binary32 rounds it: pass binary32 numbers to
    evaluate exactly the inputs you mean.  `require_finite` checks the values.
    """
    with np.errstate(over="ignore"):
        array = np.asarray(value, dtype=dtype)
    if array.ndim not in (1, 2) or array.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (N, 3) or (3,), got {array.shape}")
    if n is not None and array.ndim == 2 and array.shape[0] not in (1, n):
        raise ValueError(f"{name} has {array.shape[0]} rows, the rays {n}")
    return array


def scalars(value, name, dtype, n):
    """`value` as a scalar or (N,) array of `dtype`, or an error naming `name`."""
    with np.errstate(over="ignore"):
        array = np.asarray(value, dtype=dtype)
    if array.ndim > 1 or (array.ndim == 1 and array.shape[0] not in (1, n)):
        raise ValueError(f"{name} must be a scalar or have shape ({n},), got {array.shape}")
    return array


def require_finite(array, name, offset=0):
    """An error naming `name` and the first bad element if `array` is not all finite.

    `offset` is the row of array[0] in the caller's array (arrays are checked
    a slice at a time)."""
    if not np.isfinite(array).all():
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
        where = (bad[0] + offset,) + bad[1:] if array.ndim == 2 else bad
        index = f"[{', '.join(map(str, where))}]" if where else ""
        raise ValueError(f"{name} must be finite (in {array.dtype.name}); "
                         f"{name}{index} is {float(array[bad])!r}")


def require_nonzero_rows(v, name, offset=0):
    """An error naming `name` and the row if a row of (N, 3) `v` is the zero vector."""
    zero = (v[..., 0] == 0) & (v[..., 1] == 0) & (v[..., 2] == 0)
    if zero.any():
        row = int(np.argmax(zero)) + offset if v.ndim == 2 else ""
        raise ValueError(f"{name} must not be the zero vector (row {row})")


def components(v):
    """The three component arrays of an (N, 3) or (3,) array."""
    return v[..., 0], v[..., 1], v[..., 2]


def dot(u, w):
    """u.w summed left to right, as Vec3.dot: (u0 w0 + u1 w1) + u2 w2."""
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def exponent(*xs):
    """e with max |x| in [2**(e-1), 2**e), per row, as reference.vector.exponent
    (frexp's exponent of the largest magnitude; 0 for an infinite one, as C's)."""
    big = np.abs(xs[0])
    for x in xs[1:]:
        big = np.maximum(big, np.abs(x))
    return np.frexp(big)[1]


def pow2(k, dtype):
    """2**k as `dtype` for integers k with 2**k a normal number: the exponent
    field k + bias, shifted into place (no multiplication, no libm)."""
    info = np.finfo(dtype)
    bits = np.uint64 if info.bits == 64 else np.uint32
    return ((np.asarray(k) + (info.maxexp - 1)).astype(bits) << bits(info.nmant)).view(dtype)


def ldexp(x, k):
    """x * 2**k rounded once, as C's ldexp.

    While every 2**k is a normal number that is one multiplication by it: a
    product with a power of two is exact, or rounds once (overflow, or a
    subnormal result) exactly as ldexp does.  np.ldexp, a libm call per
    element, is about ten times dearer; it is left for slices with a 2**k
    beyond the normal range (a subnormal or infinite scale factor).
    """
    k = np.asarray(k)
    info = np.finfo(x.dtype)
    if k.size and k.min() >= info.minexp and k.max() <= info.maxexp - 1:
        return x * pow2(k, x.dtype.type)
    return np.ldexp(x, k)


def scaled(v, k):
    """v * 2**k per row, as reference.vector.scaled (ldexp of each component)."""
    k = np.asarray(k)
    info = np.finfo(v[0].dtype)
    if k.size and k.min() >= info.minexp and k.max() <= info.maxexp - 1:
        p = pow2(k, v[0].dtype.type)    # built once for the three components
        return tuple(c * p for c in v)
    return tuple(np.ldexp(c, k) for c in v)


def split_exponent(v):
    """(v', e) with v = v' 2**e exactly and max |v'_i| in [1/2, 1), per row,
    as reference.vector.split_exponent."""
    e = exponent(*v)
    return scaled(v, -e), e


def unscale(t, e):
    """t 2**-e: exact unless it leaves the dtype's range (then +-inf or 0)."""
    with np.errstate(over="ignore", under="ignore"):
        return ldexp(t, -e)


def _veltkamp(dtype):
    """2**ceil(p/2) + 1: splits a p-bit significand into two halves."""
    p = np.finfo(dtype).nmant + 1
    return dtype(2.0 ** ((p + 1) // 2) + 1)


def hypot3(x, y, z):
    """|(x, y, z)| as CPython 3.11's math.hypot computes it (vector_norm).

    Python's hypot is correctly rounded but for rare cases; numpy's is a
    chain of two-argument hypots, which is not the same function.  This is
    CPython's algorithm, step for step: scale by a power of two, square each
    component exactly (Veltkamp-Dekker split), sum with compensation, take
    the root and correct it once.  At binary32 the same steps with binary32's
    split constant give a norm accurate to about half an ulp.
    """
    dtype = x.dtype.type
    one = dtype(1.0)
    split = _veltkamp(dtype)
    vec = (np.abs(x), np.abs(y), np.abs(z))
    # fmax, not maximum: C's `if (x > max)` skips a NaN.
    big = np.fmax(np.fmax(vec[0], vec[1]), vec[2])
    found_nan = np.isnan(vec[0]) | np.isnan(vec[1]) | np.isnan(vec[2])
    max_e = np.frexp(big)[1]
    # CPython's threshold: ldexp(1.0, -max_e) must not overflow.
    tiny = max_e < -(np.finfo(dtype).maxexp - 1)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        scale = np.ldexp(one, -max_e)
        norm = hypot_steps([value * scale for value in vec], split, np.sqrt) / scale
    if tiny.any():
        norm[tiny] = _hypot3_tiny([c[tiny] for c in vec], big[tiny])
    norm = np.where(big == 0, big, norm)
    norm = np.where(found_nan, dtype(np.nan), norm)
    return np.where(np.isinf(big), big, norm)


def hypot_steps(values, split, sqrt):
    """The body of CPython's vector_norm on components already scaled (largest in [1/2, 1)),
    for any array type whose + - * round as the format does (numpy's, Dr.Jit's): each square
    exact by a Veltkamp-Dekker split (`split`: 2**ceil(p/2) + 1), a compensated sum, the
    root `sqrt`, and one correction of it."""
    csum, frac1, frac2, frac3 = 1.0, 0.0, 0.0, 0.0
    for v in values:
        t = v * split
        hi = t - (t - v)
        lo = v - hi
        v = hi * hi
        oldcsum = csum
        csum = csum + v
        frac1 = frac1 + ((oldcsum - csum) + v)
        v = 2.0 * hi * lo
        oldcsum = csum
        csum = csum + v
        frac2 = frac2 + ((oldcsum - csum) + v)
        frac3 = frac3 + lo * lo
    h = sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    t = h * split
    hi = t - (t - h)
    lo = h - hi
    v = -hi * hi
    oldcsum = csum
    csum = csum + v
    frac1 = frac1 + ((oldcsum - csum) + v)
    v = -2.0 * hi * lo
    oldcsum = csum
    csum = csum + v
    frac2 = frac2 + ((oldcsum - csum) + v)
    v = -lo * lo
    oldcsum = csum
    csum = csum + v
    frac3 = frac3 + ((oldcsum - csum) + v)
    v = csum - 1.0 + (frac1 + frac2 + frac3)
    return h + v / (2.0 * h)


def python_hypot3(x, y, z):
    """|(x, y, z)| per row as the running Python's math.hypot computes it (binary64).

    CPython's vector_norm changed in 3.12: 3.10 and 3.11 square each scaled component
    by a Veltkamp-Dekker split, with three accumulators (hypot3, above); 3.12 and later
    form each square and its exact error with fma (dl_mul) and keep two.  The exact error
    of a product is the same number whichever way it is formed, so the later algorithm is
    repeated here with Dekker's product — exactly, where no square of a scaled component
    underflows (each component 0 or above 2**-480 of the largest: the callers' rows).
    The two algorithms are each faithful and almost always correctly rounded; where
    they differ, Python's own answer differs between versions."""
    if sys.version_info < (3, 12):
        return hypot3(x, y, z)
    vec = (np.abs(x), np.abs(y), np.abs(z))
    big = np.fmax(np.fmax(vec[0], vec[1]), vec[2])
    max_e = np.frexp(big)[1]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        scale = np.ldexp(1.0, -max_e)
        csum, frac1, frac2 = 1.0, 0.0, 0.0
        for value in vec:
            v = value * scale
            square, error = _exact_square(v, v)
            total = csum + square
            frac1 = frac1 + error
            frac2 = frac2 + ((csum - total) + square)
            csum = total
        h = np.sqrt(csum - 1.0 + (frac1 + frac2))
        square, error = _exact_square(-h, h)
        total = csum + square
        frac1 = frac1 + error
        frac2 = frac2 + ((csum - total) + square)
        csum = total
        v = csum - 1.0 + (frac1 + frac2)
        norm = (h + v / (2.0 * h)) / scale
    norm = np.where(big == 0, big, norm)
    return np.where(np.isinf(big), big, norm)


def _exact_square(x, y):
    """(x y, its exact error) by Dekker's product: what fma(x, y, -x y) gives."""
    p = x * y
    t = 134217729.0 * x
    xh = t - (t - x)
    t = 134217729.0 * y
    yh = t - (t - y)
    xl, yl = x - xh, y - yh
    return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl


def _hypot3_tiny(vec, big):
    """CPython's path for a largest component below 2**-1023: divide by it."""
    csum = np.ones_like(big)
    frac = np.zeros_like(big)
    for value in vec:
        v = value / big
        v = v * v
        oldcsum = csum
        csum = csum + v
        frac = frac + ((oldcsum - csum) + v)
    return big * np.sqrt(csum - 1.0 + frac)


def normalized(v):
    """v/|v| per row, as reference.vector.normalized: scale, then divide by hypot."""
    w, _ = split_exponent(v)
    length = hypot3(*w)
    return w[0] / length, w[1] / length, w[2] / length


def normalize(D, dtype=np.float64):
    """Directions D (N, 3) made unit as Ray(P, D, normalize=True) does, in `dtype`.

    The reference's steps — split off a power of two, then divide by the
    correctly rounded hypot — so at binary64 the bits of Ray(...).direction.
    """
    dtype = resolve_dtype(dtype)
    D = np.atleast_2d(vectors(D, "D", dtype))
    require_finite(D, "D")
    require_nonzero_rows(D, "D")
    return np.stack(normalized(components(D)), axis=-1)

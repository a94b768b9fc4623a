"""Double-word numbers with an error bound, on arrays: the bulk fast path's exact operands.

A number is a triple (hi, lo, err) of arrays: its value lies within err of hi + lo.
two_sum and two_product (kernels/rounds_once.py) are exact where nothing overflows or
underflows — the callers keep their rows' magnitudes within about 2**-300 and 2**300
— and every other operation here rounds once, with an error of at most 2**-53 of its
result, counted as 2**-51 of the magnitudes involved (room for the products of the
(1 + u) factors).  `rounded` rounds a number once to binary64 where Ziv's test proves
it (rounds_once.settle); `span` bounds it by two floats.
"""
import numpy as np

from .kernels.rounds_once import settle, two_product, two_sum

ROOM = 1 + 2.0 ** -46
"""Room for a few roundings in an error bound."""


def exact(x):
    return x, np.zeros_like(x), np.zeros_like(x)


def product(x, y):
    p, e = two_product(x, y)
    return p, e, np.zeros_like(p)


def neg(A):
    return -A[0], -A[1], A[2]


def add(A, B):
    s, t = two_sum(A[0], B[0])
    m = A[1] + B[1]
    lo = t + m
    err = A[2] + B[2] + 2.0 ** -51 * (np.abs(m) + np.abs(lo))
    hi, lo = two_sum(s, lo)
    return hi, lo, err


def times(A, y):
    """A times the float y."""
    p, e = two_product(A[0], y)
    m = A[1] * y
    lo = e + m
    err = A[2] * np.abs(y) + 2.0 ** -51 * (np.abs(m) + np.abs(lo))
    hi, lo = two_sum(p, lo)
    return hi, lo, err


def mul(A, B):
    p, e = two_product(A[0], B[0])
    x, y = A[0] * B[1], A[1] * B[0]
    m = x + y
    lo = e + m
    size_a = np.abs(A[0]) + np.abs(A[1])
    size_b = np.abs(B[0]) + np.abs(B[1]) + B[2]
    err = (A[2] * size_b + B[2] * size_a + np.abs(A[1] * B[1]) * ROOM
           + 2.0 ** -51 * (np.abs(x) + np.abs(y) + np.abs(m) + np.abs(lo)))
    hi, lo = two_sum(p, lo)
    return hi, lo, err


def div(A, B):
    """A / B, B bounded away from 0 (|B| > 2 |B's lo and err|, else the error is inf)."""
    q = A[0] / B[0]
    p, e = two_product(q, B[0])
    d = A[0] - p
    x = q * B[1]
    rem = ((d - e) + A[1]) - x
    ql = rem / B[0]
    rem_err = 2.0 ** -50 * (np.abs(d) + np.abs(e) + np.abs(A[1]) + np.abs(x) + np.abs(rem))
    b = np.abs(B[0])
    low = b - np.abs(B[1]) - B[2]               # |B| at least this
    err = ((rem_err + np.abs(rem) * np.abs(B[1]) / b * ROOM + A[2]) / low
           + (np.abs(q) + np.abs(ql)) * B[2] / low * ROOM + 2.0 ** -51 * np.abs(ql))
    err = np.where(low > 0.5 * b, err, np.inf)
    hi, lo = two_sum(q, ql)
    return hi, lo, err


def sqrt(A):
    """sqrt(A), A bounded away from 0 (its err below a tenth of it, else the error is inf)."""
    s = np.sqrt(A[0])
    p, e = two_product(s, s)
    d = A[0] - p
    rem = (d - e) + A[1]
    sl = rem / (2 * s)
    rem_err = 2.0 ** -50 * (np.abs(d) + np.abs(e) + np.abs(A[1]) + np.abs(rem))
    # sqrt(s^2 + R) = s + R / (2 s) - (at most R^2 / (4 s^3)), R = rem exactly
    err = ((rem_err / (2 * s) + rem * rem / (4 * s * s * s)) * ROOM
           + A[2] / (1.9 * s) + 2.0 ** -51 * np.abs(sl))
    err = np.where((A[0] > 0) & (A[2] + np.abs(A[1]) < 0.1 * A[0]), err, np.inf)
    hi, lo = two_sum(s, sl)
    return hi, lo, err


def rounded(A):
    """A rounded once to binary64 where Ziv's test proves it (NaN elsewhere)."""
    return settle(A[0], A[1], A[2], "binary64")


def span(A):
    """(lower, upper) floats with lower <= A <= upper (each one rounding of the sum, then
    one step outward)."""
    size = (np.abs(A[1]) + A[2]) * (1 + 2.0 ** -50)
    return np.nextafter(A[0] - size, -np.inf), np.nextafter(A[0] + size, np.inf)

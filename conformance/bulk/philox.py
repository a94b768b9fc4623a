"""Philox4x32-10 over arrays, and the bits of many bulk cases at once (numpy).

The same function as conformance/generator/counter.py's `block` (which is
the definition, standard library only), computed for arrays of counters:
the 32 x 32 -> 64-bit products in uint64, whose high and low halves are
Philox's mulhi and mullo.  tests/test_bulk_draws.py ties the two, and both
to Random123's known answers.

ArrayBits is counter.Bits for an array of serials: the same words, and the
bulk draws' primitive operations on numpy float64 arrays — one correctly
rounded IEEE operation per ufunc call, never fused or reassociated, so a
family's bulk draw (family.BulkDraw) gives bit for bit the inputs it gives
one case at a time.
"""
import numpy as np

from ..generator import counter
from ..generator.counter import BitsBase

_MASK = np.uint64(counter.MASK)
_SHIFT = np.uint64(32)


CHUNK = 1 << 16
"""Counters per pass: a chunk's four words and two products stay in the cache (twice the
speed of whole-array passes here)."""


def block(key0, key1, c0, c1, c2, c3):
    """counter.block over arrays (or scalars, broadcast): the four words of each counter's
    Philox4x32-10 block, as uint32 arrays."""
    return tuple(w.astype(np.uint32) for w in block64(key0, key1, c0, c1, c2, c3))


def block64(key0, key1, c0, c1, c2, c3):
    """`block`'s words in uint64 arrays (each below 2^32: viewed as int64, the same numbers)."""
    words = np.broadcast_arrays(*(np.asarray(c, dtype=np.uint64).reshape(-1) & _MASK
                                  for c in (c0, c1, c2, c3)))
    if len(words[0]) <= CHUNK:
        return _rounds(key0, key1, *words)
    out = [np.empty(words[0].shape, dtype=np.uint64) for _ in range(4)]
    for at in range(0, len(out[0]), CHUNK):
        part = slice(at, at + CHUNK)
        for o, w in zip(out, _rounds(key0, key1, *(w[part] for w in words))):
            o[part] = w
    return tuple(out)


def _rounds(key0, key1, c0, c1, c2, c3):
    """counter.block's ten rounds, in place on copies of the counter words (uint64)."""
    k0, k1 = np.uint64(key0 & counter.MASK), np.uint64(key1 & counter.MASK)
    m0, m1 = (np.uint64(m) for m in counter.MULTIPLIERS)
    w0, w1 = (np.uint64(w) for w in counter.WEYL)
    c0, c1, c2, c3 = c0.copy(), c1.copy(), c2.copy(), c3.copy()
    p0, p1 = np.empty_like(c0), np.empty_like(c0)
    for r in range(counter.ROUNDS):
        if r:
            k0, k1 = (k0 + w0) & _MASK, (k1 + w1) & _MASK
        np.multiply(c0, m0, out=p0)
        np.multiply(c2, m1, out=p1)
        # (c0, c1, c2, c3) <- (hi(p1) ^ c1 ^ k0, lo(p1), hi(p0) ^ c3 ^ k1, lo(p0))
        np.right_shift(p1, _SHIFT, out=c0)
        c0 ^= c1
        c0 ^= k0
        np.bitwise_and(p1, _MASK, out=c1)
        np.right_shift(p0, _SHIFT, out=c2)
        c2 ^= c3
        c2 ^= k1
        np.bitwise_and(p0, _MASK, out=c3)
    return c0, c1, c2, c3


def serial_array(serials):
    """`serials` as an int64 array, each checked to be a bulk serial (1 ... 2^63 - 1)."""
    serials = np.asarray(serials)
    if serials.dtype.kind not in "iu":
        raise TypeError(f"serials: integers expected, got an array of {serials.dtype}")
    if serials.size and (serials.min() < 1 or int(serials.max()) >= counter.SERIALS):
        raise ValueError("serials: a bulk serial is 1 ... 2^63 - 1")
    return serials.astype(np.int64).reshape(-1)


class ArrayBits(BitsBase):
    """The bits of bulk cases `serials` (1 ... 2^63 - 1) at `seed` (0 ... 2^64 - 1): word i of
    each case's Philox stream as an int64 array, and the draws' primitives over arrays."""

    def __init__(self, seed, serials):
        if not 0 <= seed < counter.SEEDS:
            raise ValueError(f"seed {seed}: a bulk seed is 0 ... 2^64 - 1")
        serials = serial_array(serials).astype(np.uint64)
        self.key = counter.case_key(seed)
        self.low, self.high = serials & _MASK, serials >> _SHIFT
        self.blocks = {}

    def word(self, i):
        number, k = divmod(i, 4)
        if number not in self.blocks:
            self.blocks[number] = [w.view(np.int64) for w in
                                   block64(*self.key, self.low, self.high, number, 0)]
        return self.blocks[number][k]

    def group_word(self, i):
        """Word i of each case's group stream (counter.Bits.group_word): one block per group
        present, spread to its cases."""
        number, k = divmod(i, 4)
        if ("group", number) not in self.blocks:
            groups = (self.high << _SHIFT | self.low) >> np.uint64(counter.GROUP_BITS)
            present, which = np.unique(groups, return_inverse=True)
            words = block64(*self.key, present & _MASK, present >> _SHIFT, number,
                            counter.GROUP_STREAM)
            self.blocks["group", number] = [w.view(np.int64)[which] for w in words]
        return self.blocks["group", number][k]

    @staticmethod
    def number(k):
        return np.asarray(k).astype(np.float64)

    @staticmethod
    def binary32(x):
        return np.asarray(x, dtype=np.float64).astype(np.float32).astype(np.float64)

    @staticmethod
    def sqrt(x):
        return np.sqrt(x)

    @staticmethod
    def scaled(x, e):
        return np.ldexp(x, np.asarray(e).astype(np.int32))

    @staticmethod
    def where(condition, yes, no):
        return np.where(condition, yes, no)

    @staticmethod
    def all_of(*conditions):
        return np.logical_and.reduce(np.broadcast_arrays(*conditions))

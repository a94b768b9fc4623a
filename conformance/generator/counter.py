"""Philox4x32-10, the counter-based generator of the bulk ids, and the bits a bulk draw reads.

A bulk case's id, OPERATION/FAMILY/pSEED-SERIAL (fresh.py), names its random
bits: word i of the case is word i % 4 of the Philox4x32-10 block

    block(seed mod 2^32, seed div 2^32, serial mod 2^32, serial div 2^32, i div 4, 0)

(Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as 1, 2, 3",
SC 2011; the Random123 library).  A counter-based generator needs no state:
any case's bits are one function of its id, so numpy computes a million at
once (conformance/bulk/philox.py, the same function over arrays, tied to this
one by tests/test_bulk_draws.py) and this module computes one alone, on any
machine.  Standard library only.

A family whose cases come in groups sharing some inputs (plane/beam: 2^16
rays at one plane) reads the shared ones from its group's own stream: word i
of group g = serial div 2^GROUP_BITS is word i % 4 of the block

    block(seed mod 2^32, seed div 2^32, g mod 2^32, g div 2^32, i div 4, 1)

(the fourth counter word 1, where every case's own stream has 0: the two
never meet).

`Bits` is what a family's bulk draw (family.BulkDraw) reads its inputs from:
the case's words, and the few IEEE basic operations the draw may use (exact
conversions, binary32 rounding, scaling by powers of two, selection).  A
draw written against it runs unchanged on one case (here, Python floats) and
on arrays of cases (bulk/philox.py's ArrayBits, numpy float64), with the same
binary64 operations in the same order, so both give the same bits.
"""
import math

from ..precision import to_binary32

MASK = 0xFFFFFFFF
MULTIPLIERS = (0xD2511F53, 0xCD9E8D57)
"""Philox4x32's round multipliers (Random123's PHILOX_M4x32_0, _1)."""
WEYL = (0x9E3779B9, 0xBB67AE85)
"""Its key schedule's increments (PHILOX_W32_0, _1: the golden ratio's and sqrt(3) - 1's bits)."""
ROUNDS = 10


def block(key0, key1, c0, c1, c2, c3):
    """The Philox4x32-10 block of counter (c0, c1, c2, c3) under key (key0, key1): four
    32-bit words (uint32 in, uint32 out)."""
    m0, m1 = MULTIPLIERS
    for _ in range(ROUNDS - 1):
        c0, c1, c2, c3 = _round(m0, m1, key0, key1, c0, c1, c2, c3)
        key0, key1 = (key0 + WEYL[0]) & MASK, (key1 + WEYL[1]) & MASK
    return _round(m0, m1, key0, key1, c0, c1, c2, c3)


def _round(m0, m1, key0, key1, c0, c1, c2, c3):
    p0, p1 = m0 * c0, m1 * c2
    return (p1 >> 32) ^ c1 ^ key0, p1 & MASK, (p0 >> 32) ^ c3 ^ key1, p0 & MASK


KNOWN_ANSWERS = (
    # (counter c0..c3, key k0 k1, output): Random123's tests/kat_vectors, its three
    # "philox4x32 10" lines (github.com/DEShawResearch/random123), all zeros, all ones, and
    # the hexadecimal digits of pi.  tests/test_bulk_draws.py checks both implementations
    # against them.
    ((0x00000000, 0x00000000, 0x00000000, 0x00000000), (0x00000000, 0x00000000),
     (0x6627E8D5, 0xE169C58D, 0xBC57AC4C, 0x9B00DBD8)),
    ((0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF), (0xFFFFFFFF, 0xFFFFFFFF),
     (0x408F276D, 0x41C83B0E, 0xA20BC7C6, 0x6D5451FD)),
    ((0x243F6A88, 0x85A308D3, 0x13198A2E, 0x03707344), (0xA4093822, 0x299F31D0),
     (0xD16CFE09, 0x94FDCCEB, 0x5001E420, 0x24126EA1)),
)

UNIT = float.fromhex("0x1p-24")
"""The step of BitsBase.unit's points."""
SEEDS = 1 << 64
"""A bulk id's seed is the 64-bit Philox key: 0 ... 2^64 - 1."""
SERIALS = 1 << 63
"""Its serial, the first two counter words: 1 ... 2^63 - 1 (a signed 64-bit column holds it)."""


GROUP_BITS = 16
"""A group's serials: the 2^16 consecutive serials g 2^16 ... g 2^16 + 2^16 - 1 share the
words of group g's stream (`BitsBase.shared`)."""
GROUP_STREAM = 1
"""The fourth counter word of a group's stream (a case's own stream has 0)."""


def case_key(seed):
    """The Philox key (key0, key1) of a bulk seed."""
    return seed & MASK, seed >> 32


class BitsBase:
    """The derived reads of a bulk draw, written once over the primitives `word`, `number`,
    `binary32`, `sqrt`, `scaled`, `where` and `all_of`, which Bits (one case) and
    bulk/philox.ArrayBits (arrays of cases) supply.  Each is exact or IEEE binary64
    operations in a fixed order."""

    def unit(self, i):
        """A number uniform on the 2^24 points k 2^-24 of [0, 1): word i's top 24 bits (exact)."""
        return self.number(self.word(i) >> 8) * UNIT

    def uniform(self, i, lo, hi):
        """lo + (hi - lo) unit(i), in binary64 (two roundings at most; hi - lo exact here)."""
        return lo + (hi - lo) * self.unit(i)

    def below(self, i, share):
        """True with chance `share` (to 2^-32): word i < floor(share 2^32)."""
        return self.word(i) < int(share * 2 ** 32)

    def bit(self, i, k):
        """Bit k of word i, as a truth value."""
        return (self.word(i) >> k) & 1 == 1

    def field(self, i, shift, width):
        """The `width`-bit field of word i from bit `shift`, as an integer."""
        return (self.word(i) >> shift) & ((1 << width) - 1)

    def power(self, i, shift, lo, count):
        """2^e as a number (exact), e = lo + the field of word i from bit `shift` that is
        uniform in 0 ... count - 1 (count a power of two)."""
        return self.scaled(1.0, self.field(i, shift, count.bit_length() - 1) + lo)

    def mantissa(self, i, e):
        """(1 + m 2^-23) 2^e, m word i's low 23 bits: uniform among the binary32 numbers of
        [2^e, 2^(e+1)) (exact)."""
        return self.scaled(self.number((self.word(i) & 0x7FFFFF) | 0x800000), e - 23)

    def vector(self, values):
        return tuple(values)

    def shared(self):
        """The bits of the case's group (serial div 2^GROUP_BITS): the same reads and
        operations, on the group's stream, whose words every case of the group shares."""
        return _Shared(self)

    def nonzero(self, v, instead):
        """The vector v, or `instead` where v is (0, 0, 0) (the draws' chance of it is below
        2^-60, and a zero direction or normal is a bad input, not a case of the family)."""
        zero = self.all_of(*(x == 0 for x in v))
        return self.vector(self.where(zero, y, x) for x, y in zip(v, instead))


class _Shared(BitsBase):
    """A BitsBase reading the words of its cases' group stream (`group_word`), with the
    operations of the case bits it was made from."""

    def __init__(self, bits):
        self.bits = bits

    def word(self, i):
        return self.bits.group_word(i)

    def __getattr__(self, name):            # number, binary32, sqrt, scaled, where, all_of
        return getattr(self.bits, name)


class Bits(BitsBase):
    """One bulk case's bits: word i of the Philox stream of (seed, serial), and the draw's
    primitive operations on Python ints and floats."""

    def __init__(self, seed, serial):
        if not 0 <= seed < SEEDS:
            raise ValueError(f"seed {seed}: a bulk seed is 0 ... 2^64 - 1")
        if not 1 <= serial < SERIALS:
            raise ValueError(f"serial {serial}: a bulk serial is 1 ... 2^63 - 1")
        self.key = case_key(seed)
        self.serial = serial
        self.blocks = {}

    def word(self, i):
        number, k = divmod(i, 4)
        if number not in self.blocks:
            self.blocks[number] = block(*self.key, self.serial & MASK, self.serial >> 32,
                                        number, 0)
        return self.blocks[number][k]

    def group_word(self, i):
        """Word i of the case's group stream (the module's docstring)."""
        number, k = divmod(i, 4)
        if ("group", number) not in self.blocks:
            group = self.serial >> GROUP_BITS
            self.blocks["group", number] = block(*self.key, group & MASK, group >> 32, number,
                                                 GROUP_STREAM)
        return self.blocks["group", number][k]

    @staticmethod
    def number(k):
        """The integer k (below 2^53) as a binary64 number (exact)."""
        return float(k)

    @staticmethod
    def binary32(x):
        """x rounded to binary32 (to nearest, ties to even), as a binary64 number."""
        return to_binary32(x)

    @staticmethod
    def sqrt(x):
        """The square root, correctly rounded (IEEE 754's squareRoot)."""
        return math.sqrt(x)

    @staticmethod
    def scaled(x, e):
        """x 2^e (IEEE scaleB: exact, no draw leaving binary64's normal range)."""
        return math.ldexp(x, e)

    @staticmethod
    def where(condition, yes, no):
        return yes if condition else no

    @staticmethod
    def all_of(*conditions):
        return all(conditions)

"""The two precisions a case is graded at: each one's unit roundoff, range and ulp.

The one definition of u per precision: the generator's tolerances, the
headers' tolerance model, the runner's diagnosis, the oracles' budgets and
the benchmark all read it here.  Standard library only.
"""
import math
import struct
from dataclasses import dataclass


def ulp32(x):
    """One unit in the last place of x in binary32 (x finite)."""
    if x == 0:
        return 2.0 ** -149       # one ulp of 0: the smallest subnormal (spec/09)
    m, e = math.frexp(abs(x))
    return math.ldexp(1.0, max(e - 24, -149))


@dataclass(frozen=True)
class Precision:
    name: str
    u: float          # unit roundoff
    max: float        # the largest finite number
    tiny: float       # the smallest normal number
    ulp: object       # x -> one ulp of x at this precision


BINARY64 = Precision("binary64", 2.0 ** -53, 1.7976931348623157e308, 2.0 ** -1022, math.ulp)
BINARY32 = Precision("binary32", 2.0 ** -24, float.fromhex("0x1.fffffep+127"), 2.0 ** -126, ulp32)
PRECISIONS = (BINARY32, BINARY64)
BY_NAME = {p.name: p for p in PRECISIONS}
NAMES = tuple(BY_NAME)


def is_binary32(x):
    """True if the float x is exactly a finite binary32 number."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0] == x and math.isfinite(x)
    except OverflowError:
        return False


def to_binary32(x):
    """x rounded to the nearest binary32 (as a float); inputs are built this way."""
    return struct.unpack("<f", struct.pack("<f", x))[0]

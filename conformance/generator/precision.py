"""The two precisions a case is graded at, and what the tolerances need of them."""
import math
import struct
from dataclasses import dataclass


def ulp32(x):
    """One unit in the last place of x in binary32 (x finite)."""
    m, e = math.frexp(abs(x))
    return math.ldexp(1.0, max(e - 24, -149))


@dataclass(frozen=True)
class Precision:
    name: str
    u: float          # unit roundoff
    max: float        # the largest finite number
    ulp: object       # x -> one ulp of x at this precision


BINARY64 = Precision("binary64", 2.0 ** -53, 1.7976931348623157e308, math.ulp)
BINARY32 = Precision("binary32", 2.0 ** -24, float.fromhex("0x1.fffffep+127"), ulp32)
PRECISIONS = (BINARY32, BINARY64)


def is_binary32(x):
    """True if the float x is exactly a finite binary32 number."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0] == x and math.isfinite(x)
    except OverflowError:
        return False


def to_binary32(x):
    """x rounded to the nearest binary32 (as a float); inputs are built this way."""
    return struct.unpack("<f", struct.pack("<f", x))[0]

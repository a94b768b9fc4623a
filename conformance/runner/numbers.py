"""Numbers as the answer protocol writes them: anything C's strtod reads, nothing else.

Python's float() is both more lenient than strtod ("1_000", surrounding
blanks) and stricter (no hex floats), so answers go through this instead.
"""
import math
import re

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_HEX = re.compile(r"[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?\d+)?")
_SPECIAL = re.compile(r"([+-]?)(inf|infinity|nan)", re.IGNORECASE)


def parse_number(token):
    """The binary64 value of `token`, or None if strtod would not read all of it."""
    if _DECIMAL.fullmatch(token):
        return float(token)
    if _HEX.fullmatch(token):
        return float.fromhex(token)
    special = _SPECIAL.fullmatch(token)
    if special:
        sign = -1.0 if special.group(1) == "-" else 1.0
        return sign * (math.inf if special.group(2).lower().startswith("inf") else math.nan)
    return None


def show(x):
    """A short readable form of a binary64 value for the report (%.9g; -1 stays -1)."""
    if x is None:
        return "unbounded"
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    return f"{x:.9g}"

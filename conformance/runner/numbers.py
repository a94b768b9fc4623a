"""Numbers as the answer protocol writes them (anything C's strtod reads, nothing else), and as
the report prints them (with the digits their precision needs).

Python's float() is both more lenient than strtod ("1_000", surrounding
blanks) and stricter (no hex floats), so answers go through this instead.
"""
import math
import re

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_HEX = re.compile(r"[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?\d+)?")
_SPECIAL = re.compile(r"([+-]?)(inf|infinity|nan)", re.IGNORECASE)

DIGITS = {"binary32": 9, "binary64": 17}
"""Significant decimal digits that carry every number of the precision through decimal and back."""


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


def significant_digits(token):
    """How many significant digits a decimal `token` carries (None: a hex float, exact, or no number).

    Leading and trailing zeros of the digit string do not count: %g strips
    trailing zeros, so '2.5' from %.9g says no more than '2.5' from %g.
    """
    if not _DECIMAL.fullmatch(token):
        return None
    mantissa = re.split(r"[eE]", token.lstrip("+-"))[0].replace(".", "")
    return len(mantissa.strip("0")) or 1


def show(x, precision):
    """`x` for the report: at binary32 in %.9g (which tells every binary32 number from the
    next), at binary64 in the shortest form that reads back to the same binary64 (at most 17
    digits, as %.17g); integers without '.0'."""
    if x is None:
        return "unbounded"
    if x != x:
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if precision == "binary32":
        return f"{x:.{DIGITS[precision]}g}"
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def show_apart(values, precision):
    """The `values` as show() prints them, or, if two different ones would print alike,
    every one in binary64's shortest round-trip form, so that they print apart."""
    texts = [show(x, precision) for x in values]
    pairs = {}
    for x, text in zip(values, texts):
        if x is not None and x == x and pairs.setdefault(text, x) != x:
            return [show(x, "binary64") for x in values]
    return texts

"""The two spellings of every binary value: a JSON number and a C99 hex float.

A finite float is written in `input`/`expected` as a JSON number (Python's
repr: the shortest decimal that reads back to the same bits) and, in the
mirror trees `input_hex`/`expected_hex`, as `float.hex()`.  Non-finite
inputs (only in error cases) are the strings "inf", "-inf", "nan" in both.
"""
import math


def decimal_tree(value):
    """`value` with every non-finite float replaced by its name."""
    if isinstance(value, float):
        return value if math.isfinite(value) else _name(value)
    if isinstance(value, dict):
        return {k: decimal_tree(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [decimal_tree(v) for v in value]
    return value


def hex_tree(value):
    """`value` with every float replaced by its hex spelling (ints, bools, strings kept)."""
    if isinstance(value, float):
        return value.hex() if math.isfinite(value) else _name(value)
    if isinstance(value, dict):
        return {k: hex_tree(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [hex_tree(v) for v in value]
    return value


def hex_word(x):
    """One number of the flat form: a hex float, or inf, -inf, nan."""
    return x.hex() if math.isfinite(x) else _name(x)


def _name(x):
    return "nan" if x != x else ("inf" if x > 0 else "-inf")

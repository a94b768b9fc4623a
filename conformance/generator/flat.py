"""The flat form: one whitespace-separated line per case (spec/09, "The flat form").

The words after the ray are the operation's (conformance/operations.py,
`flat_items`); floats are written as hex floats.
"""
from ..operations import OPERATIONS
from ..suite import BINARY64_ONLY, FLAT_HEADER as HEADER
from .trees import hex_word

__all__ = ["BINARY64_ONLY", "HEADER", "line"]


def _word(item):
    return item if isinstance(item, str) else str(item) if isinstance(item, int) \
        else hex_word(float(item))


def line(operation, case):
    """The case's line; `operation` is the first word (an error case's own operation)."""
    inp, cid = case["input"], case["id"]
    op = OPERATIONS[operation]
    items = op.flat_items(inp)
    if op.ray:
        ray = inp["ray"]
        items = [int(ray["normalize"]), *ray["origin"], *ray["direction"], *items]
    return " ".join([operation, cid, *map(_word, items)])

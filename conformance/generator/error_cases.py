"""Error cases: inputs an implementation must refuse, naming the argument."""
import math

from .precision import is_binary32


def error_case(family, comment, inputs, flags=()):
    op = inputs["operation"]
    ray = {"origin": list(inputs["P"]), "direction": list(inputs["D"]),
           "normalize": inputs["normalize"]}
    if op == "sphere":
        inp = {"ray": ray, "sphere": {"center": list(inputs["C"]), "radius": inputs["r"]}}
    elif op == "plane":
        inp = {"ray": ray, "plane": {"normal": list(inputs["N"]), "distance": inputs["d"]}}
    else:
        inp = {"ray": ray, "t": inputs["t"]}
    numbers = [x for x in _numbers(inp) if math.isfinite(x)]
    narrow = all(is_binary32(x) for x in numbers)
    outcome = [{"result": "valid", "error": True}]
    results = {"binary32": outcome, "binary64": outcome} if narrow else {"binary64": outcome}
    return {
        "family": family, "flags": [family, *flags] + ([] if narrow else ["binary64-range"]),
        "comment": comment, "operation": op, "input": inp,
        "expected": {"error": "invalid-argument", "argument": inputs["argument"],
                     "exception": inputs["exception"]},
        "results": results,
    }


def _numbers(tree):
    if isinstance(tree, float):
        yield tree
    elif isinstance(tree, dict):
        for v in tree.values():
            yield from _numbers(v)
    elif isinstance(tree, list):
        for v in tree:
            yield from _numbers(v)

"""The JSON Schema (draft 2020-12) of the vector files, written beside them.

It is built here rather than by hand because every input and expected tree
comes twice — decimal and hex — with the same shape: `Blocks(number)` makes
one shape for either spelling.  Every object is closed
(additionalProperties: false) and lists its required fields.  Each
operation's part — its input, expected and outcome trees — is in its record
(conformance/operations.py).
"""
from ..operations import OPERATIONS
from ..suite import FORMAT, FORMAT_VERSION
from ..precision import NAMES as PRECISION_NAMES

NAMES = ["inf", "-inf", "nan"]
DECIMAL = {"anyOf": [{"type": "number"}, {"enum": NAMES}]}
HEX = {"type": "string", "pattern": r"^(-?0x[01]\.[0-9a-f]+p[+-][0-9]+|inf|-inf|nan)$"}


def obj(properties, required=None):
    return {"type": "object", "properties": properties,
            "required": list(properties) if required is None else required,
            "additionalProperties": False}


def array(items, n=None):
    out = {"type": "array", "items": items}
    if n is not None:
        out["minItems"] = out["maxItems"] = n
    return out


class Blocks:
    """The building blocks of the trees, with numbers spelled as `num`; the
    operations' records (conformance/operations.py) compose their parts of them."""

    obj = staticmethod(obj)
    array = staticmethod(array)

    def __init__(self, num):
        self.num = num
        self.vec = vec = array(num, 3)
        self.ray = obj({"origin": vec, "direction": vec, "normalize": {"type": "boolean"}})
        self.sphere = obj({"center": vec, "radius": num})
        self.plane = obj({"normal": vec, "distance": num})
        self.scene_object = {"oneOf": [obj({"sphere": self.sphere, "color": vec}),
                                       obj({"plane": self.plane, "color": vec})]}
        self.light = obj({"position": vec, "color": vec})
        self.count = {"type": "integer", "minimum": 0, "maximum": 2}
        self.interval = array({"type": ["number", "null"]}, 2)
        self.flags = array({"type": "string"})
        self.result = {"enum": ["valid", "acceptable"]}


def case_schema(operation):
    op = OPERATIONS[operation]
    dec, hexed = Blocks(DECIMAL), Blocks(HEX)
    # `exact` (one right answer) on the first, valid, outcome only: spec/09 gives an exact
    # case no acceptable outcome, so no later one may say exact
    outcome = op.outcome_schema(dec)
    later = {"allOf": [outcome, {"properties": {"flags": {"not": {"contains": {"const": "exact"}}}}}]}
    outcome_list = {"type": "array", "minItems": 1, "prefixItems": [outcome], "items": later}
    results = {"type": "object", "minProperties": 1, "additionalProperties": False,
               "properties": {p: outcome_list for p in PRECISION_NAMES}}
    # a committed id's serial has four digits; a fresh id says its seed (fresh.py, spec/09)
    common = {"id": {"type": "string",
                     "pattern": f"^{operation}/[a-z0-9-]+/([0-9]{{4}}|s(0|[1-9][0-9]*)-[1-9][0-9]*)$"},
              "family": {"type": "string"}, "flags": array({"type": "string"}),
              "comment": {"type": "string"}}
    if op.errors_only:
        # each case carries its own operation, whose input it has, and expects an error
        return {"oneOf": [obj({**common, "operation": {"const": name},
                               "input": OPERATIONS[name].input_schema(dec),
                               "input_hex": OPERATIONS[name].input_schema(hexed),
                               "expected": op.expected_schema(dec),
                               "expected_hex": op.expected_schema(hexed), "results": results})
                          for name in op.refuses_for]}
    return obj({**common, "input": op.input_schema(dec), "input_hex": op.input_schema(hexed),
                "expected": op.expected_schema(dec), "expected_hex": op.expected_schema(hexed),
                "results": results})


def schema():
    files = []
    for operation in OPERATIONS:
        files.append(obj({
            "format": {"const": FORMAT},
            "format_version": {"const": FORMAT_VERSION},
            "suite_version": {"type": "string", "pattern": r"^[0-9]+\.[0-9]+\.[0-9]+$"},
            "generator_version": {"type": "string"},
            "operation": {"const": operation},
            "tolerance_model": {"type": "object"},
            "families": {"type": "object", "additionalProperties": {"type": "string"}},
            "flags": {"type": "object", "additionalProperties": obj(
                {"description": {"type": "string"}, "effect": {"type": "string"},
                 "section": {"type": "string"}})},
            "number_of_cases": {"type": "integer", "minimum": 0},
            "cases": array(case_schema(operation)),
        }))
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "$id": "https://scenery.example/conformance/vectors.schema.json",
            "title": "scenery conformance vectors",
            "description": "One file of conformance/vectors/: a header and its cases "
                           "(spec/09-conformance.md).",
            "oneOf": files}

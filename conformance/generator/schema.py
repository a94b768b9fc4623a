"""The JSON Schema (draft 2020-12) of the vector files, written beside them.

It is built here rather than by hand because every input and expected tree
comes twice — decimal and hex — with the same shape: `tree(number)` makes
one shape for either spelling.  Every object is closed
(additionalProperties: false) and lists its required fields.
"""

NAMES = ["inf", "-inf", "nan"]
DECIMAL = {"anyOf": [{"type": "number"}, {"enum": NAMES}]}
HEX = {"type": "string", "pattern": r"^(-?0x[01]\.[0-9a-f]+p[+-][0-9]+|inf|-inf|nan)$"}
PRECISION_NAMES = ["binary32", "binary64"]


def obj(properties, required=None):
    return {"type": "object", "properties": properties,
            "required": list(properties) if required is None else required,
            "additionalProperties": False}


def array(items, n=None):
    out = {"type": "array", "items": items}
    if n is not None:
        out["minItems"] = out["maxItems"] = n
    return out


def trees(num):
    """The input and expected shapes with numbers spelled as `num`."""
    vec = array(num, 3)
    ray = obj({"origin": vec, "direction": vec, "normalize": {"type": "boolean"}})
    sphere = obj({"center": vec, "radius": num})
    plane = obj({"normal": vec, "distance": num})
    scene_object = {"oneOf": [obj({"sphere": sphere, "color": vec}),
                              obj({"plane": plane, "color": vec})]}
    light = obj({"position": vec, "color": vec})
    inputs = {
        "sphere": obj({"ray": ray, "sphere": sphere}),
        "plane": obj({"ray": ray, "plane": plane}),
        "point_at": obj({"ray": ray, "t": num}),
        "scene": obj({"ray": ray, "scene": obj({"objects": array(scene_object),
                                                "lights": array(light)})}),
    }
    count = {"type": "integer", "minimum": 0, "maximum": 2}
    hits = obj({"count": count, "t": array(num), "points": array(vec), "normals": array(vec)})
    expected = {
        "sphere": hits, "plane": hits,
        "point_at": obj({"point": vec}),
        "scene": {"oneOf": [obj({"index": {"type": "integer", "minimum": 0}, "t": num,
                                 "point": vec, "normal": vec, "color": vec}),
                            obj({"index": {"const": -1}})]},
        "errors": obj({"error": {"const": "invalid-argument"}, "argument": {"type": "string"},
                       "exception": {"enum": ["ValueError", "TypeError"]}}),
    }
    return inputs, expected


def outcome_schemas():
    bound = {"type": ["number", "null"]}
    interval = array(bound, 2)
    flags = array({"type": "string"})
    result = {"enum": ["valid", "acceptable"]}
    return {
        "hits": obj({"result": result, "count": {"type": "integer", "minimum": 0, "maximum": 2},
                     "t": array(interval), "flags": flags}, ["result", "count", "t"]),
        "point_at": obj({"result": result, "point": array(interval, 3), "flags": flags},
                        ["result", "point"]),
        "scene": obj({"result": result, "index": {"type": "integer", "minimum": -1},
                      "t": interval, "flags": flags}, ["result", "index"]),
        "errors": obj({"result": {"const": "valid"}, "error": {"const": True}}),
    }


def case_schema(operation):
    dec_in, dec_ex = trees(DECIMAL)
    hex_in, hex_ex = trees(HEX)
    outcomes = outcome_schemas()
    kind = {"sphere": "hits", "plane": "hits"}.get(operation, operation)
    outcome_list = {"type": "array", "minItems": 1, "items": outcomes[kind]}
    results = {"type": "object", "minProperties": 1, "additionalProperties": False,
               "properties": {p: outcome_list for p in PRECISION_NAMES}}
    common = {"id": {"type": "string", "pattern": f"^{operation}/[a-z0-9-]+/[0-9]{{4}}$"},
              "family": {"type": "string"}, "flags": array({"type": "string"}),
              "comment": {"type": "string"}}
    if operation == "errors":
        variants = []
        for op in ("sphere", "plane", "point_at"):
            variants.append(obj({**common, "operation": {"const": op}, "input": dec_in[op],
                                 "input_hex": hex_in[op], "expected": dec_ex["errors"],
                                 "expected_hex": hex_ex["errors"], "results": results}))
        return {"oneOf": variants}
    return obj({**common, "input": dec_in[operation], "input_hex": hex_in[operation],
                "expected": dec_ex[operation], "expected_hex": hex_ex[operation],
                "results": results})


def schema():
    files = []
    for operation in ("sphere", "plane", "point_at", "scene", "errors"):
        files.append(obj({
            "format": {"const": "scenery-vectors"},
            "format_version": {"const": 1},
            "generator_version": {"type": "string"},
            "operation": {"const": operation},
            "tolerance_model": {"type": "object"},
            "families": {"type": "object", "additionalProperties": {"type": "string"}},
            "flags": {"type": "object", "additionalProperties": {"type": "string"}},
            "number_of_cases": {"type": "integer", "minimum": 0},
            "cases": array(case_schema(operation)),
        }))
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "$id": "https://scenery.example/conformance/vectors.schema.json",
            "title": "scenery conformance vectors",
            "description": "One file of conformance/vectors/: a header and its cases "
                           "(spec/09-conformance.md).",
            "oneOf": files}

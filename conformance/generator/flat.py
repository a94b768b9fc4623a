"""The flat form: one whitespace-separated line per case (spec/09, "The flat form")."""
from .trees import hex_word

HEADER = "# scenery-cases 1"


def _words(values):
    return " ".join(hex_word(float(x)) for x in values)


def _ray(ray):
    return f"{int(ray['normalize'])} {_words(ray['origin'])} {_words(ray['direction'])}"


def _object(obj):
    if "sphere" in obj:
        s = obj["sphere"]
        return f"sphere {_words(s['center'])} {hex_word(float(s['radius']))}"
    p = obj["plane"]
    return f"plane {_words(p['normal'])} {hex_word(float(p['distance']))}"


def line(operation, case):
    """The case's line; `operation` is the first word (an error case's own operation)."""
    inp, cid = case["input"], case["id"]
    if operation == "sphere":
        s = inp["sphere"]
        return f"sphere {cid} {_ray(inp['ray'])} {_words(s['center'])} {hex_word(float(s['radius']))}"
    if operation == "plane":
        p = inp["plane"]
        return f"plane {cid} {_ray(inp['ray'])} {_words(p['normal'])} {hex_word(float(p['distance']))}"
    if operation == "point_at":
        return f"point_at {cid} {_ray(inp['ray'])} {hex_word(float(inp['t']))}"
    if operation == "scene":
        objects = inp["scene"]["objects"]
        return (f"scene {cid} {_ray(inp['ray'])} {len(objects)} "
                + " ".join(_object(o) for o in objects))
    raise ValueError(f"no flat form for operation {operation!r}")

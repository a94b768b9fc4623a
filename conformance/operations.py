"""The table of operations: one record per operation the vectors check, as TestFloat's functionInfos[].

Each record names what the rest of the tooling needs of its operation — its
vector file, the layout of its flat line and of its answer line, how an
answer is parsed, matched against an outcome, measured (its values against
the exact ones, for the error as a multiple of the tolerance, the errors in
ulps and the digit count) and explained, how the report shows an outcome,
its part of the JSON schema, the generator module that builds its cases,
and how the oracles witness it — so that the writer, the flat form, the
schema, the runner and the cross-validation look the operation up here
instead of testing its name.
Adding an operation is adding a record (and its generator module).

Standard library only: the runner and the generator import it.  The
generator and the oracle adapters are named by module path and imported
only when asked for (`Operation.generator_module`, `oracle_adapter`).
"""
import importlib
import math
import re
from dataclasses import dataclass, field, replace

NO_HIT = -1.0
"""What the lab returns for no intersection, and what an absent root is answered as."""


@dataclass
class Answer:
    """One parsed answer line.  kind: hits, scene, point, normal, error or malformed."""
    kind: str
    line_number: int
    text: str
    count: int = 0
    t: tuple = ()            # hits: the count valid roots; scene: (t,) or ()
    absent: tuple = ()       # hits: the values given for the absent roots (must be NO_HIT)
    index: int = -1
    normal: tuple = None     # scene: the hit's normal, if the implementation gave one; normal: the normal
    point: tuple = ()
    problem: str = ""        # malformed: what is wrong

    @property
    def refused(self):
        """The answer 'ID error': the inputs refused."""
        return self.kind == "error"

    @property
    def malformed(self):
        """No answer of the documented shape (`problem` says why)."""
        return self.kind == "malformed"


def hits_answer(count, roots):
    """The Answer (count, t1, t2, ...) of a sphere or plane, as the runner reads it: the
    first `count` roots are the hits, the rest must be NO_HIT."""
    n = max(count, 0)
    return Answer("hits", 0, "", count=count, t=tuple(roots[:n]), absent=tuple(roots[n:]))


def spheres_of(inputs):
    """The spheres in a case's input tree: its sphere, or a scene's (the others have none)."""
    if "sphere" in inputs:
        return [inputs["sphere"]]
    return [o["sphere"] for o in inputs.get("scene", {}).get("objects", []) if "sphere" in o]


def inside(x, interval):
    """x in [lo, hi], a bound of None being unbounded; NaN is inside nothing."""
    lo, hi = interval
    return x == x and (lo is None or lo <= x) and (hi is None or x <= hi)


def scene_interval(outcome):
    """A scene outcome's t interval, written [lo, hi] or [[lo, hi]]."""
    t = outcome.get("t") or [None, None]
    return t[0] if t and isinstance(t[0], list) else t


# ---- the flat line: the words after "OPERATION ID NORMALIZE Px Py Pz Dx Dy Dz" -----
# Each returns the items of the rest of the line: floats (written as hex
# floats), ints and words (written as they are).

def _sphere_items(inp):
    s = inp["sphere"]
    return [*s["center"], s["radius"]]


def _plane_items(inp):
    p = inp["plane"]
    return [*p["normal"], p["distance"]]


def _point_items(inp):
    return [inp["t"]]


def _normal_items(inp):
    obj = inp["object"]
    kind = "sphere" if "sphere" in obj else "plane"
    return [kind, *(_sphere_items if kind == "sphere" else _plane_items)(obj), *inp["point"]]


def _scene_items(inp):
    objects = inp["scene"]["objects"]
    items = [len(objects)]
    for obj in objects:
        kind = "sphere" if "sphere" in obj else "plane"
        items += [kind, *(_sphere_items if kind == "sphere" else _plane_items)(obj)]
    return items


# ---- the answer line: parsing the fields after the id ------------------------------
# Each gets the words and their values (parse_number'd, none None) and
# returns an Answer, or the text of what is wrong.

_INTEGER = re.compile(r"[+-]?\d+")


def _sphere_answer(fields, values, number, text):
    if len(values) != 3:
        return f"{len(values)} fields after the id, expected 3"
    if fields[0] not in ("0", "1", "2"):
        return f"count '{fields[0]}' is not 0, 1 or 2"
    count = int(fields[0])
    return Answer("hits", number, text, count=count,
                  t=tuple(values[1:1 + count]), absent=tuple(values[1 + count:]))


def _plane_answer(fields, values, number, text):
    if len(values) != 1:
        return f"{len(values)} fields after the id, expected 1"
    t = values[0]
    if t == NO_HIT:
        return Answer("hits", number, text, count=0, absent=(t,))
    return Answer("hits", number, text, count=1, t=(t,))


def _scene_answer(fields, values, number, text):
    if len(values) not in (2, 5):
        return f"{len(values)} fields after the id, expected 2 or 5"
    if not _INTEGER.fullmatch(fields[0]):
        return f"index '{fields[0]}' is not an integer"
    index = int(fields[0])
    if index == -1:
        if values[1] != NO_HIT:
            return f"index -1 (no hit) needs t = -1, got '{fields[1]}'"
        return Answer("scene", number, text, index=-1)
    if index < 0:
        return f"index {index} is neither an object nor -1"
    normal = tuple(values[2:]) if len(values) == 5 else None
    return Answer("scene", number, text, index=index, t=(values[1],), normal=normal)


def _point_answer(fields, values, number, text):
    if len(values) != 3:
        return f"{len(values)} fields after the id, expected 3"
    return Answer("point", number, text, point=tuple(values))


def _normal_answer(fields, values, number, text):
    """normal_at's answer 'ID NX NY NZ'."""
    if len(values) != 3:
        return f"{len(values)} fields after the id, expected 3"
    return Answer("normal", number, text, normal=tuple(values))


# ---- matching an answer against one outcome (an error outcome is matched before) -----

def _hits_match(outcome, answer, case):
    if answer.kind != "hits":
        return False
    if answer.count == 2 and answer.t[0] == answer.t[1]:
        return False   # two equal t are one intersection: (2, t, t) never matches (decision 1)
    intervals = outcome.get("t", [])
    return (answer.count == outcome.get("count")
            and all(inside(t, iv) for t, iv in zip(answer.t, intervals))
            and list(answer.t) == sorted(answer.t)
            and all(t == NO_HIT for t in answer.absent))


def _scene_match(outcome, answer, case):
    if answer.kind != "scene":
        return False
    index = outcome.get("index")
    if answer.index != index:
        return False
    if index == -1:
        return True
    if not inside(answer.t[0], scene_interval(outcome)):
        return False
    return _normal_ok(case, outcome, answer)


def normal_inside(normal, intervals):
    """Every coordinate of `normal` inside its interval (clipped to [-1, 1]: the direction)."""
    return len(normal) == len(intervals) and all(inside(n, iv) for n, iv in zip(normal, intervals))


def unit_room(precision, model):
    """How far from 1 a normal's length may be at `precision` (a name): K u, the constants of
    `model`, the graded file's header's tolerance_model (suite.Case.model).

    A computed unit vector w/|w| is within a few u of length 1 whatever the
    conditioning of w (spec/13 "The normal"), so the length is graded on its
    own, apart from the coordinates' intervals."""
    if not model:
        raise ValueError("a case without its suite's tolerance model (suite.Case.model): "
                         "the grade takes K and u from the header")
    return model["K"] * model["u"][precision]


def is_unit(normal, precision, model):
    """| |n| - 1 | <= K u at `precision` (a name), K and u of `model`; NaN and inf are not unit."""
    length = math.hypot(*normal)
    return math.isfinite(length) and abs(length - 1) <= unit_room(precision, model)


def precision_of(case, outcome):
    """The precision (name) whose outcomes `outcome` is one of; binary32 if none (the looser)."""
    for name, outcomes in case.results.items():
        if any(o is outcome for o in outcomes):
            return name
    return "binary32"


def normal_ok(normal, outcome, case):
    """A normal answered for `outcome`: unit at the outcome's precision, every coordinate inside."""
    return (normal_inside(normal, outcome.get("normal", []))
            and is_unit(normal, precision_of(case, outcome), case.model))


def _normal_ok(case, outcome, answer):
    """The scene hit's normal, if one was answered: unit, and each coordinate inside the exact
    unit normal's interval — a normal that is not unit, or flipped, fails."""
    return answer.normal is None or normal_ok(answer.normal, outcome, case)


def _point_match(outcome, answer, case):
    return answer.kind == "point" and all(
        inside(x, iv) for x, iv in zip(answer.point, outcome.get("point", [])))


def _normal_match(outcome, answer, case):
    """normal_at's rule: unit, and every coordinate inside the exact unit normal's interval."""
    return answer.kind == "normal" and normal_ok(answer.normal, outcome, case)


# ---- the expected values an answer's error is measured against ----------------------

def _hits_expected(expected):
    return list(expected.get("t", []))


def _scene_expected(expected):
    return [expected.get("t")]


def _point_expected(expected):
    return list(expected.get("point", []))


def _normal_expected(expected):
    return list(expected.get("normal", []))


# ---- the values an answer is measured by: (label, answered, exact, interval) --------
# Each gets the answer (of the operation's kind), the outcome it is compared
# with and the case's expected tree, and returns the answered numbers that
# stand against an exact value — None when the answer is not comparable
# with the outcome (another count, another object).  With `outcome` None the
# answer is compared with the exact answer itself and no interval is given:
# what the errors in ulps measure (runner/ulps.py).  Every answered number is
# listed, in the answer's order; where the exact answer or the outcome has no
# value for it (two roots answered where they merged), its exact value or
# interval is None.

def _labels(n, name="t"):
    return [name] if n == 1 else [f"{name}{i + 1}" for i in range(n)]


def _padded(values, n):
    """The first n of `values`, None for those missing."""
    values = list(values or [])[:n]
    return values + [None] * (n - len(values))


def _hits_values(answer, outcome, expected):
    if answer.count != (expected if outcome is None else outcome).get("count"):
        return None
    n = len(answer.t)
    intervals = _padded(outcome.get("t") if outcome is not None else None, n)
    return list(zip(_labels(n), answer.t, _padded(expected.get("t"), n), intervals))


def _scene_values(answer, outcome, expected):
    """The hit's t, and against an outcome its normal too, where answered and graded (a
    scene's errors in ulps are its t's alone)."""
    index = (expected if outcome is None else outcome).get("index", -1)
    if answer.index != index or index < 0:
        return None
    values = [("t", answer.t[0], expected.get("t"), None if outcome is None else scene_interval(outcome))]
    if outcome is not None and answer.normal is not None and "normal" in outcome and expected.get("normal"):
        values += zip(["normal x", "normal y", "normal z"], answer.normal, expected["normal"],
                      outcome["normal"])
    return values


def _coordinates(name, labels):
    """The values of an answer that is one vector `name` (a point, a normal), each coordinate
    measured."""
    def values(answer, outcome, expected):
        if name not in (expected if outcome is None else outcome):
            return None
        n = len(getattr(answer, name))
        intervals = _padded(outcome[name] if outcome is not None else None, n)
        return list(zip(labels, getattr(answer, name), _padded(expected.get(name), n), intervals))
    return values


def _hits_with(answer, values):
    return replace(answer, t=tuple(values))


def _scene_with(answer, values):
    return replace(answer, t=tuple(values[:1]), normal=tuple(values[1:]) if len(values) > 1 else answer.normal)


def _with_coordinates(name):
    return lambda answer, values: replace(answer, **{name: tuple(values)})


def measured_values(case, answer, outcome=None):
    """[(label, answered value, exact value, interval)] of `answer` to `case` against `outcome`
    (None: against the exact answer, no intervals), or None when the two are not comparable
    (a refused or malformed answer, another count or object)."""
    op = OPERATIONS[case.operation]
    if answer is None or answer.kind != op.kind or op.measured is None:
        return None
    return op.measured(answer, outcome, case.expected)


def with_values(case, answer, values):
    """`answer` with its measured values (in measured_values' order) replaced by `values`."""
    return OPERATIONS[case.operation].with_values(answer, values)


def same_answer(case, outcome):
    """Whether `outcome` has the exact answer's count and object (its intervals aside): where
    it does not, rounding at the precision changed the answer (two roots merged)."""
    e = case.expected
    key = OPERATIONS[case.operation].discrete
    return key is None or outcome.get(key) == e.get(key)


# ---- the display of an outcome and of the exact answer ------------------------------
# Each gets the outcome, the exact values to show beside its intervals (a dict,
# maybe empty) and within(exact or None, interval) -> text; the exact answer's
# apart(expected, number) -> text gets a number formatter.

def _hits_outcome_text(counted):
    def text(outcome, exact, within):
        ts = outcome.get("t", [])
        values = exact.get("t") or [None] * len(ts)
        parts = [f"{n} {within(e, iv)}" for n, e, iv in zip(_labels(len(ts)), values, ts)]
        if not counted:         # the answer is its t alone: no count
            return ", ".join(parts) or "no hit (-1)"
        return ", ".join([f"count {outcome.get('count')}"] + parts)
    return text


def _scene_outcome_text(outcome, exact, within):
    if outcome.get("index", -1) == -1:
        return "no hit (index -1)"
    text = f"object {outcome['index']} at t {within(exact.get('t'), scene_interval(outcome))}"
    if "normal" in outcome:
        values = exact.get("normal") or [None] * 3
        text += ", normal " + ", ".join(f"{c} {within(e, iv)}"
                                        for c, e, iv in zip("xyz", values, outcome["normal"]))
    return text


def _vector_outcome_text(name):
    def text(outcome, exact, within):
        values = exact.get(name) or [None] * 3
        return f"{name} " + ", ".join(f"{c} {within(e, iv)}"
                                      for c, e, iv in zip("xyz", values, outcome.get(name, [])))
    return text


def _hits_apart(counted):
    def text(e, number):
        if not counted:
            return ", ".join(f"t = {number(t)}" for t in e.get("t", [])) or "no hit"
        return f"count {e.get('count')}" + "".join(f", {number(t)}" for t in e.get("t", []))
    return text


def _scene_apart(e, number):
    return f"object {e.get('index')}" + (f" at t = {number(e['t'])}" if "t" in e else "")


def _scene_exact_shown(e):
    """The exact values shown beside a scene outcome's intervals: its hit's t and normal."""
    return {"t": e.get("t"), "normal": e.get("normal")} if e.get("index", -1) >= 0 else e


def describe_outcome(case, outcome, within, exact=None):
    """One outcome of `case` as the report prints it, `exact` values beside the intervals."""
    if outcome.get("error"):
        return "error"
    return OPERATIONS[case.operation].outcome_text(outcome, exact or {}, within)


def describe_exact(case, number):
    """The exact answer of `case` (its count or object and values) as the report prints it."""
    return OPERATIONS[case.operation].exact_text(case.expected, number)


def exact_shown(case):
    """The exact values the report shows beside the valid outcome's intervals."""
    shown = OPERATIONS[case.operation].exact_shown
    return shown(case.expected) if shown else case.expected


# ---- the schema's parts: `s` holds the building blocks (generator/schema.py) ---------

def _hits_schema(s):
    return s.obj({"count": s.count, "t": s.array(s.num), "points": s.array(s.vec),
                  "normals": s.array(s.vec)})


def _scene_expected_schema(s):
    return {"oneOf": [s.obj({"index": {"type": "integer", "minimum": 0}, "t": s.num,
                             "point": s.vec, "normal": s.vec, "color": s.vec}),
                      s.obj({"index": {"const": -1}})]}


def _error_expected_schema(s):
    return s.obj({"error": {"const": "invalid-argument"}, "argument": {"type": "string"},
                  "exception": {"enum": ["ValueError", "TypeError"]}})


def _normal_input_schema(s):
    return s.obj({"object": {"oneOf": [s.obj({"sphere": s.sphere}), s.obj({"plane": s.plane})]},
                  "point": s.vec})


def _normal_expected_schema(s):
    return {"oneOf": [s.obj({"normal": s.vec}), _error_expected_schema(s)]}


def _error_outcome_schema(s):
    """An outcome that is an error answer (`ID error`)."""
    return s.obj({"result": s.result, "error": {"const": True}, "flags": s.flags},
                 ["result", "error"])


def _normal_outcome_schema(s):
    return {"oneOf": [s.obj({"result": s.result, "normal": s.array(s.interval, 3),
                             "flags": s.flags}, ["result", "normal"]), _error_outcome_schema(s)]}


def _hits_outcome_schema(s):
    return s.obj({"result": s.result, "count": s.count, "t": s.array(s.interval),
                  "flags": s.flags}, ["result", "count", "t"])


# ---- the table ---------------------------------------------------------------------

@dataclass(frozen=True)
class Operation:
    name: str                 # the JSON file's "operation", the ids' first part, the flat line's first word
    file: str                 # its vector file in conformance/vectors/
    generator: str            # the module with its FAMILIES and build(family, spec)
    kind: str                 # what an answer is (Answer.kind): hits, point, scene, normal or error
    flat_items: object = None     # input tree -> the flat line's items after "NAME ID NORMALIZE P D"
    ray: bool = True          # its flat line has the ray "NORMALIZE P D" after the id (normal_at: no)
    answer: str = ""          # the answer line's layout after the id, spec/09's words
    answer_note: str = ""     # what the layout leaves unsaid
    parse: object = None      # (fields, values, line number, text) -> Answer, or what is wrong
    match: object = None      # (outcome, answer, case) -> bool, for an outcome that is no error
    expected_values: object = None    # expected tree -> the values an answer's error is measured on
    measured: object = None   # (answer, outcome or None, expected) -> [(label, answered, exact, interval)] or None
    with_values: object = None        # (answer, values) -> the answer with its measured values replaced
    discrete: str = None      # the outcome's field that is no number measured (count, index), if any
    outcome_text: object = None       # (outcome, exact values, within) -> the outcome as the report prints it
    exact_text: object = None         # (expected, number) -> the exact answer as the report prints it
    exact_shown: object = None        # expected -> the exact values shown beside an outcome's intervals
    explainer: str = ""       # "module:function" of the runner saying why an answer matched no outcome
    input_schema: object = None       # schema blocks -> the input tree's schema
    expected_schema: object = None    # schema blocks -> the expected tree's schema
    outcome_schema: object = None     # schema blocks -> one outcome's schema
    refuses_for: tuple = ()   # a file of bad inputs of other operations (errors): those operations
    oracles: dict = field(default_factory=dict)       # library -> its adapter, "module:Class"
    unwitnessed: dict = field(default_factory=dict)   # library ("*": every one) -> why it cannot witness

    @property
    def errors_only(self):
        """Its cases are bad inputs of other operations, each carrying its own `operation`."""
        return bool(self.refuses_for)

    def generator_module(self):
        """The generator module, imported now (it is not needed to read or grade).  It is
        named as in the repository; installed, the package is `scenery`, so the name is
        taken relative to this package, whatever it is called."""
        return importlib.import_module("." + self.generator.split(".", 1)[1], __package__)


    def explainer_function(self):
        """The runner's function named by `explainer`, imported now (None: none), relative to
        this package as generator_module is."""
        if not self.explainer:
            return None
        module, _, name = self.explainer.partition(":")
        return getattr(importlib.import_module("." + module.split(".", 1)[1], __package__), name)


def oracle_adapter(path):
    """The oracle adapter class named "module:Class", imported now (numpy, trimesh, Mitsuba)."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


TRIMESH = "conformance.oracles.trimesh_oracle:TrimeshOracle"
MITSUBA = "conformance.oracles.mitsuba_oracle:MitsubaOracle"

HITS = dict(match=_hits_match, expected_values=_hits_expected, expected_schema=_hits_schema,
            outcome_schema=_hits_outcome_schema, oracles={"trimesh": TRIMESH, "mitsuba": MITSUBA},
            measured=_hits_values, with_values=_hits_with, discrete="count",
            explainer="conformance.runner.grading:explain_hits")
"""What the two operations answered by hits (count and t's) share."""

OPERATIONS = {op.name: op for op in [
    # Sphere(C, r).intersections(Ray(P, D, normalize))
    Operation("sphere", "sphere.json", "conformance.generator.sphere", "hits",
              flat_items=_sphere_items,
              answer="COUNT T1 T2", answer_note="(absent roots as -1)", parse=_sphere_answer,
              outcome_text=_hits_outcome_text(counted=True), exact_text=_hits_apart(counted=True),
              input_schema=lambda s: s.obj({"ray": s.ray, "sphere": s.sphere}), **HITS),
    # Plane(d, N).intersection(Ray(P, D, normalize))
    Operation("plane", "plane.json", "conformance.generator.plane", "hits",
              flat_items=_plane_items,
              answer="T", answer_note="(-1: no hit)", parse=_plane_answer,
              outcome_text=_hits_outcome_text(counted=False), exact_text=_hits_apart(counted=False),
              input_schema=lambda s: s.obj({"ray": s.ray, "plane": s.plane}), **HITS),
    # Ray(P, D, normalize).point_at(t)
    Operation("point_at", "point_at.json", "conformance.generator.point_at", "point",
              flat_items=_point_items,
              answer="X Y Z", parse=_point_answer, match=_point_match,
              expected_values=_point_expected,
              measured=_coordinates("point", ["x", "y", "z"]), with_values=_with_coordinates("point"),
              outcome_text=_vector_outcome_text("point"), explainer="conformance.runner.grading:explain_point",
              input_schema=lambda s: s.obj({"ray": s.ray, "t": s.num}),
              expected_schema=lambda s: s.obj({"point": s.vec}),
              outcome_schema=lambda s: {"oneOf": [
                  s.obj({"result": s.result, "point": s.array(s.interval, 3), "flags": s.flags},
                        ["result", "point"]), _error_outcome_schema(s)]},
              oracles={"mitsuba": MITSUBA},
              unwitnessed={"trimesh": "trimesh has no ray evaluation P + D t to witness"}),
    # Scene.closest_hit(Ray(P, D, normalize))
    Operation("scene", "scene.json", "conformance.generator.scene", "scene",
              flat_items=_scene_items,
              answer="INDEX T [NX NY NZ]",
              answer_note="(-1 -1: no hit; the normal at the hit optional)", parse=_scene_answer, match=_scene_match,
              expected_values=_scene_expected,
              measured=_scene_values, with_values=_scene_with, discrete="index",
              outcome_text=_scene_outcome_text, exact_text=_scene_apart, exact_shown=_scene_exact_shown,
              explainer="conformance.runner.grading:explain_scene",
              input_schema=lambda s: s.obj({"ray": s.ray, "scene": s.obj({
                  "objects": s.array(s.scene_object), "lights": s.array(s.light)})}),
              expected_schema=_scene_expected_schema,
              outcome_schema=lambda s: s.obj({"result": s.result,
                                              "index": {"type": "integer", "minimum": -1},
                                              "t": s.interval, "normal": s.array(s.interval, 3),
                                              "flags": s.flags},
                                             ["result", "index"]),
              oracles={"trimesh": TRIMESH, "mitsuba": MITSUBA}),
    # SceneObject.normal_at(X): a sphere's (X - C)/|X - C|, a plane's N/|N|
    Operation("normal_at", "normal_at.json", "conformance.generator.normal_at", "normal",
              flat_items=_normal_items, ray=False,
              answer="NX NY NZ", answer_note="(error: the point is a sphere's center)",
              parse=_normal_answer, match=_normal_match, expected_values=_normal_expected,
              measured=_coordinates("normal", ["normal x", "normal y", "normal z"]),
              with_values=_with_coordinates("normal"), outcome_text=_vector_outcome_text("normal"),
              explainer="conformance.runner.grading:explain_normal",
              input_schema=_normal_input_schema, expected_schema=_normal_expected_schema,
              outcome_schema=_normal_outcome_schema,
              unwitnessed={"*": "normal_at takes a point, not a ray: neither library evaluates "
                                "a surface normal at a given point (their normals are those "
                                "of ray hits, which the scene cases compare)"}),
    # any of the above with inputs it must refuse
    Operation("errors", "errors.json", "conformance.generator.errors", "error",
              expected_schema=_error_expected_schema,
              outcome_schema=lambda s: s.obj({"result": {"const": "valid"}, "error": {"const": True}}),
              refuses_for=("sphere", "plane", "point_at", "scene", "normal_at"),
              unwitnessed={"*": "bad inputs (NaN, inf, zero direction, radius <= 0, zero normal, "
                                "t < 0) are refused by the implementation before any geometry "
                                "exists; neither library validates them, so there is nothing to witness"}),
]}
"""Every operation, in the order the suite is generated and written."""

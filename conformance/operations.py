"""The table of operations: one record per operation the vectors check, as TestFloat's functionInfos[].

Each record names what the rest of the tooling needs of its operation — its
vector file, the layout of its flat line (written and read back) and of its
answer line, how an answer is parsed, matched against an outcome, measured
(its values against the exact ones, for the error as a multiple of the
tolerance, the errors in ulps and the digit count) and explained, how the
report shows an outcome, its part of the JSON schema, the generator module
that builds its cases, how the oracles witness it, and its fixed-width
columns for a bulk grader (with a batch match) — so that the writer, the flat
form, the schema, the runner, the clients and the cross-validation look the
operation up here instead of testing its name.
Adding an operation is adding a record (and its generator module).

Standard library only: the runner and the generator import it.  The
generator and the oracle adapters are named by module path and imported
only when asked for (`Operation.generator_module`, `oracle_adapter`).
"""
import importlib
import math
from array import array
import re
from dataclasses import dataclass, field, replace
from typing import NamedTuple

NO_HIT = -1.0
"""What the lab returns for no intersection, and what an absent root is answered as."""

REFUSED = "error"
"""The answer line's one word after the id for inputs the implementation refused: 'ID error'."""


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


# ---- reading a flat line: the inverse of the items above -----------------------------
# Each takes the words after the ray (a FlatWords, read from the front) and
# returns the input tree the line carries: the JSON form's `input`, less what
# the flat form leaves out (a scene's colors and lights).  `read_flat` reads
# a whole line.

class FlatLineError(ValueError):
    """A flat line that is not in the flat form (spec/09, "The flat form")."""


class FlatWords:
    """The words of a flat line, taken from the front; each take names what it reads,
    so that a bad line is refused with the word and its meaning."""

    def __init__(self, words):
        self.words, self.at = list(words), 0

    def word(self, what, choices=None):
        if self.at >= len(self.words):
            raise FlatLineError(f"the line ends before its {what}")
        w = self.words[self.at]
        if choices is not None and w not in choices:
            raise FlatLineError(f"{what} {w!r} is not one of {', '.join(choices)}")
        self.at += 1
        return w

    def number(self, what):
        """A hex float (or inf, -inf, nan), read exactly."""
        w = self.word(what)
        try:
            return float.fromhex(w)
        except ValueError:
            raise FlatLineError(f"{what} {w!r} is not a hex float") from None

    def numbers(self, count, what):
        return [self.number(f"{what} {i}") for i in range(count)]

    def count(self, what):
        w = self.word(what)
        if not w.isdigit():
            raise FlatLineError(f"{what} {w!r} is not a count")
        return int(w)

    def end(self):
        if self.at != len(self.words):
            raise FlatLineError(f"{len(self.words) - self.at} words after the last field")


def _sphere_tree(words):
    return {"center": words.numbers(3, "center"), "radius": words.number("radius")}


def _plane_tree(words):
    return {"normal": words.numbers(3, "normal"), "distance": words.number("distance")}


_OBJECT_TREES = {"sphere": _sphere_tree, "plane": _plane_tree}
"""An object's kind word on the flat line -> its reader (the kinds of object, not operations)."""


def _object_tree(words):
    kind = words.word("object kind", tuple(_OBJECT_TREES))
    return {kind: _OBJECT_TREES[kind](words)}


def _ray_tree(words):
    normalize = words.word("NORMALIZE", ("0", "1")) == "1"
    return {"origin": words.numbers(3, "origin"), "direction": words.numbers(3, "direction"),
            "normalize": normalize}


def _sphere_read(words):
    return {"sphere": _sphere_tree(words)}


def _plane_read(words):
    return {"plane": _plane_tree(words)}


def _point_read(words):
    return {"t": words.number("t")}


def _normal_read(words):
    return {"object": _object_tree(words), "point": words.numbers(3, "point")}


def _scene_read(words):
    return {"scene": {"objects": [_object_tree(words) for _ in range(words.count("object count"))]}}


# ---- columns: a fixed-width layout of cases and outcomes, and a batch match ---------
# For a bulk grader (array kernels): a batch of one operation's cases at one
# precision laid out as columns, one row per case (the inputs) and one row per
# outcome (what may be answered), and the answers as columns too; `batch_grade`
# grades them all at once and gives what `suite.grade` gives case by case
# (tests/test_operations.py ties the two on every committed case at both
# precisions).  Columns are `array.array`s (standard library only): "d" is a
# binary64 number — a binary32 case's numbers are binary32 numbers, exact in
# binary64 too — and "q" a 64-bit integer.  An unbounded interval end is -inf or
# inf, a slot with nothing in it NaN.  Below: the columns and each answer form's
# rows and rule; after the table: lay_out, answer_columns and batch_grade.

class Column(NamedTuple):
    name: str
    meaning: str
    typecode: str             # array.array's: "d" a binary64 number, "q" an integer


def _numbers(prefix, meaning, count):
    return tuple(Column(f"{prefix}{i}", f"{meaning} {i}", "d") for i in range(count))


RAY_COLUMNS = (Column("normalize", "1: the direction is normalized (NORMALIZE)", "q"),
               *_numbers("origin", "the ray's origin, coordinate", 3),
               *_numbers("direction", "the ray's direction, coordinate", 3))
OBJECT_KINDS = tuple(_OBJECT_TREES)
"""An object's kind, as an input column codes it: its index here (-1: no object in the slot)."""
OBJECT_COLUMNS = (Column("kind", "the object's kind: 0 a sphere, 1 a plane (OBJECT_KINDS)", "q"),
                  *_numbers("shape", "a sphere's center x, y, z and radius; a plane's normal "
                                     "x, y, z and distance: number", 4))
"""One object's columns, in the flat line's order."""
ANSWER_KINDS = ("hits", "scene", "point", "normal", "error", "malformed")
"""An answer's kind (Answer.kind), as the answer column `kind` codes it: its index here."""
ANSWER_KIND_COLUMN = Column("kind", "the answer's kind: its index in ANSWER_KINDS", "q")
"""The first answer column of every form, before its form's (answer_columns)."""
OUTCOME_COLUMNS = (Column("case", "the row of the outcome's case in the batch", "q"),
                   Column("rank", "0: the valid outcome; 1, 2, ...: the acceptable ones", "q"),
                   Column("error", "1: the outcome is an error answer", "q"),
                   Column("flags", "the outcome's flags, bit i for the i-th of flags.FLAGS", "q"))
"""The columns every outcome has, before its answer form's."""
CASE_COLUMNS = (Column("flags", "the case's own flags, bit i for the i-th of flags.FLAGS (its "
                                "outcomes' flags are not all of them)", "q"),)
"""The columns of a case beside its inputs: what the strict grade's `unflagged` reads."""


def _bounds(prefix, meaning, count):
    return tuple(Column(f"{prefix}_{end}{i}", f"{meaning} {i}: the interval's {end} end", "d")
                 for i in range(count) for end in ("lo", "hi"))


def _ends(interval):
    lo, hi = interval
    return [-math.inf if lo is None else lo, math.inf if hi is None else hi]


def _inside(x, lo, hi):
    """Column by column: x in [lo, hi] (NaN is inside nothing)."""
    return [v == v and a <= v <= b for v, a, b in zip(x, lo, hi)]


def _all(*columns):
    return [all(row) for row in zip(*columns)]


def _unit(normals, room):
    """Column by column: | |n| - 1 | <= room, as is_unit."""
    lengths = [math.hypot(*n) for n in zip(*normals)]
    return [math.isfinite(n) and abs(n - 1) <= r for n, r in zip(lengths, room)]


class HitsForm:
    """Answered by hits: a count and `slots` values (the count's t's, then NO_HIT)."""
    kind = "hits"

    def __init__(self, slots):
        self.slots = slots
        self.outcome = (Column("count", "how many hits", "q"), *_bounds("t", "hit", slots))
        self.answer = (Column("count", "how many hits", "q"),
                       *_numbers("value", "the answer's value (a t, or NO_HIT past the count)", slots))

    @staticmethod
    def t_intervals(outcome):
        """The outcome's t intervals, one per hit."""
        return outcome.get("t", [])

    def outcome_row(self, outcome, precision, model):
        ends = [e for iv in self.t_intervals(outcome) for e in _ends(iv)]
        if len(ends) != 2 * outcome.get("count", 0) or len(ends) > 2 * self.slots:
            raise ValueError(f"an outcome of {outcome.get('count')} hits with "
                             f"{len(ends) // 2} t intervals")
        return [outcome.get("count", -1), *ends, *[math.nan] * (2 * self.slots - len(ends))]

    def expected_answer(self, expected):
        """The exact answer (the expected tree) as an Answer of this form: what an
        implementation that rounds once answers."""
        t = list(expected.get("t", []))
        return hits_answer(expected["count"], t + [NO_HIT] * (self.slots - len(t)))

    def answer_row(self, answer):
        values = [*answer.t, *answer.absent]
        if len(values) != self.slots:
            raise ValueError(f"a hits answer of {len(values)} values, not {self.slots}")
        return [answer.count, *values]

    def match(self, o, a):
        count = a["count"]
        ok = [k == c for k, c in zip(count, o["count"])]
        for i in range(self.slots):
            v = a[f"value{i}"]
            hit = _inside(v, o[f"t_lo{i}"], o[f"t_hi{i}"])
            ok = _all(ok, [h if i < c else x == NO_HIT for h, x, c in zip(hit, v, count)])
        if self.slots == 2:     # two hits increasing; two equal t are one hit (decision 1)
            ok = _all(ok, [c != 2 or t0 < t1 for c, t0, t1 in zip(count, a["value0"], a["value1"])])
        return ok


class SceneForm:
    """Answered by the closest hit: an index (-1: none), its t and, optionally, its normal."""
    kind = "scene"
    outcome = (Column("index", "the object hit (-1: no hit)", "q"), *_bounds("t", "the hit's t", 1),
               Column("normals", "1: the outcome bounds the normal (else an answered one fails)", "q"),
               *_bounds("normal", "the unit normal, coordinate", 3),
               Column("unit_room", "how far from 1 the normal's length may be (unit_room)", "d"))
    answer = (Column("index", "the object hit (-1: no hit)", "q"), Column("t", "the hit's t", "d"),
              Column("normals", "1: the answer gives the normal", "q"),
              *_numbers("normal", "the normal, coordinate", 3))

    @staticmethod
    def t_intervals(outcome):
        """The outcome's t interval, if it is a hit."""
        return [scene_interval(outcome)] if outcome.get("index", -1) >= 0 else []

    @staticmethod
    def outcome_row(outcome, precision, model):
        index = outcome.get("index", -1)
        t = _ends(scene_interval(outcome)) if index >= 0 else [math.nan] * 2
        normal = outcome.get("normal")
        ends = [e for iv in normal for e in _ends(iv)] if normal else [math.nan] * 6
        return [index, *t, int(bool(normal)), *ends, unit_room(precision, model)]

    @staticmethod
    def expected_answer(expected):
        """The exact answer (the expected tree) as an Answer of this form."""
        hit = expected.get("index", -1) >= 0
        return Answer("scene", 0, "", index=expected.get("index", -1),
                      t=(expected["t"],) if hit else (),
                      normal=tuple(expected["normal"]) if hit else None)

    @staticmethod
    def answer_row(answer):
        t = answer.t[0] if answer.t else math.nan
        return [answer.index, t, int(answer.normal is not None), *(answer.normal or [math.nan] * 3)]

    @staticmethod
    def match(o, a):
        index = [x == y for x, y in zip(a["index"], o["index"])]
        t = _inside(a["t"], o["t_lo0"], o["t_hi0"])
        normal = _all(*(_inside(a[f"normal{j}"], o[f"normal_lo{j}"], o[f"normal_hi{j}"])
                        for j in range(3)),
                      _unit([a[f"normal{j}"] for j in range(3)], o["unit_room"]), o["normals"])
        return [same and (i == -1 or (inside and (not given or n)))
                for same, i, inside, given, n in zip(index, a["index"], t, a["normals"], normal)]


class PointForm:
    """Answered by a point X Y Z."""
    kind = "point"
    outcome = _bounds("point", "the point, coordinate", 3)
    t_intervals = staticmethod(lambda outcome: [])
    answer = _numbers("point", "the point, coordinate", 3)

    @staticmethod
    def expected_answer(expected):
        """The exact answer (the expected tree) as an Answer of this form."""
        return Answer("point", 0, "", point=tuple(expected["point"]))

    @staticmethod
    def outcome_row(outcome, precision, model):
        return [e for iv in outcome["point"] for e in _ends(iv)]

    @staticmethod
    def answer_row(answer):
        return list(answer.point)

    @staticmethod
    def match(o, a):
        return _all(*(_inside(a[f"point{j}"], o[f"point_lo{j}"], o[f"point_hi{j}"]) for j in range(3)))


class NormalForm:
    """Answered by a unit normal NX NY NZ."""
    kind = "normal"
    t_intervals = staticmethod(lambda outcome: [])
    outcome = (*_bounds("normal", "the unit normal, coordinate", 3),
               Column("unit_room", "how far from 1 the normal's length may be (unit_room)", "d"))
    answer = _numbers("normal", "the normal, coordinate", 3)

    @staticmethod
    def expected_answer(expected):
        """The exact answer (the expected tree) as an Answer of this form."""
        return Answer("normal", 0, "", normal=tuple(expected["normal"]))

    @staticmethod
    def outcome_row(outcome, precision, model):
        return [e for iv in outcome["normal"] for e in _ends(iv)] + [unit_room(precision, model)]

    @staticmethod
    def answer_row(answer):
        return list(answer.normal)

    @staticmethod
    def match(o, a):
        normal = [a[f"normal{j}"] for j in range(3)]
        return _all(*(_inside(normal[j], o[f"normal_lo{j}"], o[f"normal_hi{j}"]) for j in range(3)),
                    _unit(normal, o["unit_room"]))


class Layout(NamedTuple):
    """An operation's columns: its inputs' and its answer form's (HitsForm, SceneForm, ...).
    `objects`: the inputs are followed by object slots (OBJECT_COLUMNS each), as many as the
    batch's largest scene has; a smaller scene's last slots have kind -1."""
    inputs: tuple
    form: object
    objects: bool = False

    def input_columns(self, width=0):
        """The input columns, with `width` object slots (object0_kind, object0_shape0, ...)."""
        return self.inputs + tuple(Column(f"object{k}_{c.name}", f"object {k}: {c.meaning}",
                                          c.typecode)
                                   for k in range(width) for c in OBJECT_COLUMNS)


SPHERE_COLUMNS = (*_numbers("center", "the sphere's center, coordinate", 3),
                  Column("radius", "the sphere's radius", "d"))
PLANE_COLUMNS = (*_numbers("normal", "the plane's normal, coordinate", 3),
                 Column("distance", "the plane's distance d (N.X + d = 0)", "d"))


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
    flat_read: object = None      # FlatWords after the ray -> the input tree (flat_items' inverse)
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
    witness: str = ""         # how crossval's oracles and reference witness its cases, "module:name"
    layout: object = None     # its columns (Layout): a bulk grader's fixed-width form

    def matches(self, outcome, answer, case):
        """Whether `answer` (Answer) matches one `outcome` of `case`: an error outcome by an
        error answer alone, whatever the operation; any other by the record's `match`."""
        if outcome.get("error"):
            return answer.kind == "error"
        return answer.kind != "error" and self.match(outcome, answer, case)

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
CROSSVAL = "conformance.crossval.run:"
"""The module of the witnesses (`Operation.witness`), imported by oracle_adapter like the adapters."""

HITS = dict(match=_hits_match, expected_values=_hits_expected, expected_schema=_hits_schema,
            outcome_schema=_hits_outcome_schema, oracles={"trimesh": TRIMESH, "mitsuba": MITSUBA},
            measured=_hits_values, with_values=_hits_with, discrete="count",
            explainer="conformance.runner.grading:explain_hits")
"""What the two operations answered by hits (count and t's) share."""

OPERATIONS = {op.name: op for op in [
    # Sphere(C, r).intersections(Ray(P, D, normalize))
    Operation("sphere", "sphere.json", "conformance.generator.sphere", "hits",
              flat_items=_sphere_items,
              flat_read=_sphere_read,
              answer="COUNT T1 T2", answer_note="(absent roots as -1)", parse=_sphere_answer,
              outcome_text=_hits_outcome_text(counted=True), exact_text=_hits_apart(counted=True),
              input_schema=lambda s: s.obj({"ray": s.ray, "sphere": s.sphere}), **HITS,
              witness=CROSSVAL + "SPHERE", layout=Layout(RAY_COLUMNS + SPHERE_COLUMNS, HitsForm(2))),
    # Plane(d, N).intersection(Ray(P, D, normalize))
    Operation("plane", "plane.json", "conformance.generator.plane", "hits",
              flat_items=_plane_items,
              flat_read=_plane_read,
              answer="T", answer_note="(-1: no hit)", parse=_plane_answer,
              outcome_text=_hits_outcome_text(counted=False), exact_text=_hits_apart(counted=False),
              input_schema=lambda s: s.obj({"ray": s.ray, "plane": s.plane}), **HITS,
              witness=CROSSVAL + "PLANE", layout=Layout(RAY_COLUMNS + PLANE_COLUMNS, HitsForm(1))),
    # Ray(P, D, normalize).point_at(t)
    Operation("point_at", "point_at.json", "conformance.generator.point_at", "point",
              flat_items=_point_items,
              flat_read=_point_read,
              answer="X Y Z", parse=_point_answer, match=_point_match,
              expected_values=_point_expected,
              measured=_coordinates("point", ["x", "y", "z"]), with_values=_with_coordinates("point"),
              outcome_text=_vector_outcome_text("point"), explainer="conformance.runner.grading:explain_point",
              input_schema=lambda s: s.obj({"ray": s.ray, "t": s.num}),
              expected_schema=lambda s: s.obj({"point": s.vec}),
              outcome_schema=lambda s: {"oneOf": [
                  s.obj({"result": s.result, "point": s.array(s.interval, 3), "flags": s.flags},
                        ["result", "point"]), _error_outcome_schema(s)]},
              oracles={"mitsuba": MITSUBA}, witness=CROSSVAL + "POINT",
              layout=Layout(RAY_COLUMNS + (Column("t", "the ray's parameter", "d"),), PointForm),
              unwitnessed={"trimesh": "trimesh has no ray evaluation P + D t to witness"}),
    # Scene.closest_hit(Ray(P, D, normalize))
    Operation("scene", "scene.json", "conformance.generator.scene", "scene",
              flat_items=_scene_items,
              flat_read=_scene_read,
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
              oracles={"trimesh": TRIMESH, "mitsuba": MITSUBA}, witness=CROSSVAL + "SCENE",
              layout=Layout(RAY_COLUMNS + (Column("objects", "how many objects", "q"),), SceneForm,
                            objects=True)),
    # SceneObject.normal_at(X): a sphere's (X - C)/|X - C|, a plane's N/|N|
    Operation("normal_at", "normal_at.json", "conformance.generator.normal_at", "normal",
              flat_items=_normal_items, ray=False,
              flat_read=_normal_read,
              answer="NX NY NZ", answer_note="(error: the point is a sphere's center)",
              parse=_normal_answer, match=_normal_match, expected_values=_normal_expected,
              measured=_coordinates("normal", ["normal x", "normal y", "normal z"]),
              with_values=_with_coordinates("normal"), outcome_text=_vector_outcome_text("normal"),
              explainer="conformance.runner.grading:explain_normal",
              input_schema=_normal_input_schema, expected_schema=_normal_expected_schema,
              outcome_schema=_normal_outcome_schema,
              layout=Layout(OBJECT_COLUMNS + _numbers("point", "the point, coordinate", 3), NormalForm),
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



# ---- reading a whole flat line -------------------------------------------------------

class FlatCase(NamedTuple):
    """One flat line read: its operation's record, its id and its input tree (floats exact,
    NORMALIZE a bool; the JSON form's `input` less a scene's colors and lights)."""
    operation: Operation
    id: str
    input: dict


def read_flat(line):
    """The FlatCase of one case line of cases.txt (spec/09, "The flat form"): the inverse of
    generator/flat.py's `line`.  A line not in the flat form raises FlatLineError."""
    words = FlatWords(line.split())
    name = words.word("operation")
    operation = OPERATIONS.get(name)
    if operation is None or operation.flat_read is None:
        raise FlatLineError(f"{name!r} is not an operation with a flat line")
    case_id = words.word("id")
    tree = {"ray": _ray_tree(words)} if operation.ray else {}
    tree.update(operation.flat_read(words))
    words.end()
    return FlatCase(operation, case_id, tree)



class Batch(NamedTuple):
    """One operation's cases at one precision as columns: `inputs` one row per case, `outcomes`
    one row per outcome (column name -> array.array)."""
    operation: Operation
    precision: str
    cases: list
    inputs: dict
    outcomes: dict


def _columns(columns, rows):
    """{name: array} of `columns` holding `rows` (lists, one value per column)."""
    return {c.name: array(c.typecode, values) for c, values in zip(columns, zip(*rows))} if rows \
        else {c.name: array(c.typecode) for c in columns}


def _filler(columns):
    """A row of nothing: -1 in an integer column, NaN in a number column (a bulk grader's
    kernels then run on every row, and the answer's or outcome's kind masks these out)."""
    return [-1 if c.typecode == "q" else math.nan for c in columns]


def _input_row(op, tree, width):
    items = op.flat_items(tree)
    if op.ray:
        ray = tree["ray"]
        items = [int(ray["normalize"]), *ray["origin"], *ray["direction"], *items]
    items = [OBJECT_KINDS.index(x) if isinstance(x, str) else x for x in items]
    present = (len(items) - len(op.layout.inputs)) // len(OBJECT_COLUMNS)
    return items + _filler(OBJECT_COLUMNS) * (width - present)


def lay_out(operation, cases, precision):
    """The Batch of `cases` (suite.Case, each with `operation` its flat line's first word) at
    `precision`: every case must have outcomes at that precision."""
    from .flags import FLAGS        # here: flags is not needed to read or write a line
    op = OPERATIONS[operation]
    if op.layout is None:
        raise ValueError(f"operation {operation!r} has no columns: its cases are the others'")
    trees = [read_flat(case.line).input for case in cases]
    width = max((len(t["scene"]["objects"]) for t in trees), default=0) if op.layout.objects else 0
    inputs = _columns(op.layout.input_columns(width), [_input_row(op, t, width) for t in trees])
    form, flags = op.layout.form, list(FLAGS)
    rows = []
    for row, case in enumerate(cases):
        for rank, outcome in enumerate(case.results[precision]):
            head = [row, rank, int(bool(outcome.get("error"))),
                    sum(1 << flags.index(f) for f in outcome.get("flags", []))]
            rows.append(head + (_filler(form.outcome) if outcome.get("error")
                                else form.outcome_row(outcome, precision, case.model)))
    return Batch(op, precision, list(cases), inputs, _columns(OUTCOME_COLUMNS + form.outcome, rows))


def answer_columns(operation, answers):
    """{name: array} of `answers` (Answer, one per case of a Batch of `operation`, in its
    order): the answer's kind (ANSWER_KINDS) and its form's values."""
    form = OPERATIONS[operation].layout.form
    columns = (ANSWER_KIND_COLUMN, *form.answer)
    return _columns(columns, [[ANSWER_KINDS.index(a.kind),
                               *(form.answer_row(a) if a.kind == form.kind else _filler(form.answer))]
                              for a in answers])


def batch_grade(batch, answers):
    """The status (suite.PASS, ACCEPTABLE or FAIL) of each case of `batch` given `answers`,
    its answer columns: what suite.grade gives each.  An outcome row is matched by an error
    answer if it is an error, else by an answer of its form's kind that its form's rule
    matches; a case passes if its valid outcome is matched, is acceptable if another is."""
    from .suite import ACCEPTABLE, FAIL, PASS      # here: suite imports this module
    o, form = batch.outcomes, batch.operation.layout.form
    a = {name: [column[r] for r in o["case"]] for name, column in answers.items()}
    own, error = ANSWER_KINDS.index(form.kind), ANSWER_KINDS.index("error")
    matched = [kind == error if is_error else kind == own and rule
               for kind, is_error, rule in zip(a["kind"], o["error"], form.match(o, a))]
    status = [FAIL] * len(batch.cases)
    for row, rank, m in zip(o["case"], o["rank"], matched):
        if m and rank == 0:
            status[row] = PASS
        elif m and status[row] == FAIL:
            status[row] = ACCEPTABLE
    return status

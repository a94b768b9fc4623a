"""The runner's verdict on one answer: graded (conformance/suite.py), measured and explained.

Pass, acceptable and fail are suite.grade's.  An answer is also measured
against the valid outcome — the error as a multiple of the tolerance on
the side the answer errs — and a failure is tagged with the pattern it
shows (a negative t, a tangent counted twice, ...), which the report turns
into a pointer to the spec.
"""
import math
from dataclasses import dataclass, field
from fractions import Fraction

from ..operations import NO_HIT, OPERATIONS, inside, scene_interval
from ..suite import ACCEPTABLE, FAIL, PASS
from ..suite import grade as grade_answer
from . import diagnose


@dataclass
class Verdict:
    case: object
    status: str
    answer: object = None
    reason: str = ""              # why it failed, or which flags made it acceptable
    multiple: float = None        # |error| / tolerance against the valid outcome, when comparable
    tags: set = field(default_factory=set)   # a failure's patterns; an acceptable answer's flags


def grade(case, answer, precision):
    """The Verdict for `answer` (None: not answered) to `case` at `precision`."""
    outcomes = case.results[precision]
    valid = outcomes[0]
    if answer is None:
        return Verdict(case, FAIL, None, "no answer", tags={"unanswered"})
    if answer.kind == "malformed":
        return Verdict(case, FAIL, answer, f"malformed answer: {answer.problem}", tags={"malformed"})
    multiple = _multiple(case, valid, answer)
    status, outcome = grade_answer(answer, outcomes, case)
    if status == PASS:
        return Verdict(case, PASS, answer, multiple=multiple)
    if status == ACCEPTABLE:
        flags = ", ".join(outcome.get("flags", [])) or "no flags given"
        return Verdict(case, ACCEPTABLE, answer, f"acceptable ({flags})", multiple,
                       set(outcome.get("flags", [])))
    reason, tags = _explain(case, valid, answer, multiple)
    tags |= diagnose.problems(case, precision)
    return Verdict(case, FAIL, answer, reason, multiple, tags)


# -- measuring ----------------------------------------------------------------

def excess(x, exact, interval):
    """|x - exact| as a multiple of the tolerance on that side (inf if none is allowed).

    The generator clips a root's interval at t = 0 (spec/09): a lower bound
    of 0 below a positive root is the clip, not the tolerance, so the upper
    side's width measures the error there (an answer of 0 for a root of
    1e-8 with tolerance 2e-6 is 0.005 × tolerance, not 1).
    """
    if x != x or exact is None:
        return math.inf
    lo, hi = interval
    bound = hi if x > exact else lo
    if x == exact or bound is None:
        return 0.0
    if bound == lo == 0 and exact > 0 and hi is not None:
        bound = exact + max(exact, hi - exact)
    room = abs(bound - exact)
    return abs(x - exact) / room if room else math.inf


# -- measuring and explaining a failure ----------------------------------------

def _expected_values(case):
    return OPERATIONS[case.operation].expected_values(case.expected)


def _multiple(case, valid, answer):
    """The worst error/tolerance over the answered values, if comparable with `valid`."""
    exact = _expected_values(case)
    if answer.kind == "hits" and answer.count == valid.get("count"):
        pairs = zip(answer.t, exact, valid.get("t", []))
    elif answer.kind == "scene" and answer.index == valid.get("index") and answer.index >= 0:
        pairs = [(answer.t[0], exact[0], scene_interval(valid))]
    elif answer.kind == "point" and "point" in valid:
        pairs = zip(answer.point, exact, valid["point"])
    else:
        return None
    return max((excess(x, e, iv) for x, e, iv in pairs), default=0.0)


def _show(x):
    return f"{x:.9g}" if x == x else "NaN"


def _explain(case, valid, answer, multiple):
    """(reason, tags) for an answer that matched no outcome."""
    tags = set()
    if valid.get("error"):
        argument = case.expected.get("argument", "?")
        return (f"accepted bad input: expected an error naming '{argument}', got '{_rest(answer)}'",
                {"accepted-bad-input"})
    if answer.kind == "error":
        return "refused valid input (answered 'error')", {"refused-valid-input"}
    if answer.kind == "hits":
        if any(t < 0 for t in answer.t):
            tags.add("negative-t")
        if any(t != t for t in answer.t):
            tags.add("nan")
        if answer.count == 1 and _parallel(case):
            tags.add("parallel-hit")
        if answer.count == 2 and answer.t[0] == answer.t[1]:
            tags.add("tangent-twice")
            return (f"count 2 with t1 = t2 = {_show(answer.t[0])}: two equal t are one intersection, "
                    f"(1, t, -1) (decision 1)"), tags
        if answer.count != valid.get("count"):
            tags |= _scaling_tags(case, answer.t)
            return f"count {answer.count} ({_list(answer.t)}), expected {valid.get('count')}", tags
        if list(answer.t) != sorted(answer.t):
            tags.add("t-order")
            return "t1 > t2: the lab stores the smaller root in t1", tags
        bad_absent = [t for t in answer.absent if t != NO_HIT]
        if bad_absent:
            tags.add("absent-not-no-hit")
            return f"count {answer.count} but an absent root is {_show(bad_absent[0])}, not NO_HIT (-1)", tags
        tags |= _scaling_tags(case, answer.t)
        return _outside("t", answer.t, valid.get("t", []), multiple), tags
    if answer.kind == "scene":
        if answer.index != valid.get("index"):
            if answer.index >= 0 and answer.t[0] == NO_HIT:
                tags.add("no-hit-as-t")
            elif answer.index >= 0 and valid.get("index", -1) >= 0 and inside(answer.t[0], scene_interval(valid)):
                tags.add("tie")
            else:
                tags |= _scaling_tags(case, answer.t)
            t_text = f" at t = {_show(answer.t[0])}" if answer.t else ""
            return f"object {answer.index}{t_text}, expected object {valid.get('index')}", tags
        if not inside(answer.t[0], scene_interval(valid)):
            if answer.t[0] < 0:
                tags.add("negative-t")
            tags |= _scaling_tags(case, answer.t)
            return _outside("t", answer.t, [scene_interval(valid)], multiple), tags
        tags.add("normal")
        return (f"normal ({', '.join(_show(n) for n in answer.normal)}) points away from the exact "
                f"({', '.join(_show(n) for n in case.expected.get('normal', []))})"), tags
    if answer.kind == "point":
        if any(x != x for x in answer.point):
            tags.add("nan")
        tags |= _point_scaling_tags(case, answer.point)
        return _outside("coordinate", answer.point, valid.get("point", []), multiple, names="xyz"), tags
    return f"unexpected answer '{_rest(answer)}'", tags


def _outside(what, values, intervals, multiple, names=None):
    for i, (x, iv) in enumerate(zip(values, intervals)):
        if not inside(x, iv):
            label = f"{what} {names[i]}" if names else f"{what}{i + 1 if len(values) > 1 else ''}"
            lo, hi = (_show(b) if b is not None else "unbounded" for b in iv)
            times = f", {multiple:.3g} × tolerance" if multiple is not None and math.isfinite(multiple) else ""
            return f"{label} = {_show(x)} outside [{lo}, {hi}]{times}"
    return "matched no outcome"


def _list(ts):
    return ", ".join(_show(t) for t in ts) if ts else "no t"


def _rest(answer):
    return answer.text.split(None, 1)[1] if " " in answer.text else ""


def _ray(case):
    return case.input.get("ray", {})


def _parallel(case):
    """D·N = 0 exactly, in the inputs as given (exact rationals)."""
    D = _ray(case).get("direction")
    N = case.input.get("plane", {}).get("normal")
    if not D or not N:
        return False
    return sum(Fraction(d) * Fraction(n) for d, n in zip(D, N)) == 0


def _scaling_tags(case, answered):
    """'unnormalized' when t is off by the factor |D| that normalization introduces.

    The answer must be much closer to t*·(1/|D|) (or t*·|D| when normalize
    was 0) than to t* itself; a direction of length 1 + 1e-8 is caught too.
    """
    ray = _ray(case)
    D = ray.get("direction")
    exact = [e for e in _expected_values(case) if isinstance(e, (int, float))]
    if not D or not exact or not answered:
        return set()
    try:
        length = math.hypot(*D)
    except TypeError:
        return set()
    if not 0 < length < math.inf or length == 1:
        return set()
    factor = 1 / length if ray.get("normalize", True) else length
    for x, e in zip(answered, exact):
        if e and x == x and abs(x - e * factor) <= 0.01 * abs(x - e):
            return {"unnormalized" if ray.get("normalize", True) else "normalized-anyway"}
    return set()


def _point_scaling_tags(case, answered):
    """'unnormalized' when the point is P + D t with the raw D although normalize was 1."""
    ray, t = _ray(case), case.input.get("t")
    P, D, exact = ray.get("origin"), ray.get("direction"), case.expected.get("point")
    if not (ray.get("normalize") and P and D and exact and isinstance(t, (int, float))):
        return set()
    raw = [p + d * t for p, d in zip(P, D)]
    if raw != exact and math.dist(answered, raw) <= 0.01 * math.dist(answered, exact):
        return {"unnormalized"}
    return set()

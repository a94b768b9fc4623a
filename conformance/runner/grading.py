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

from ..operations import NO_HIT, OPERATIONS, inside, is_unit, measured_values, normal_inside, scene_interval
from ..precision import BY_NAME
from ..suite import ACCEPTABLE, FAIL, PASS
from ..suite import grade as grade_answer
from . import diagnose, ulps
from .numbers import show, show_apart

TIE_FLAGS = {"near-tie", "exact-tie"}
"""The flags of a case whose objects tie: only there is the right t from another object a tie."""


@dataclass
class Verdict:
    case: object
    status: str
    answer: object = None
    reason: str = ""              # why it failed, or which flags made it acceptable
    multiple: float = None        # |error| / tolerance against the valid outcome, when comparable
    tags: set = field(default_factory=set)   # a failure's patterns; an acceptable answer's flags
    ulps: float = None            # the largest error in ulps of the exact value, when measured (ulps.py)
    unflagged: bool = False       # no flag makes the outcome uncertain: --max-ulps applies
    explained_digits: int = None  # a failure: the most printed digits whose rounding explains it
    outcome: int = None           # the index, in the case's outcomes, of the one matched, or
    #                               (a failure) the one it came closest to; None: none comparable
    diagnosable: set = field(default_factory=set)
    """A failure: the diagnoses of the answers as a whole (diagnose.DIAGNOSES) that would
    explain it, if the run shows them (decided at its end: the report's `diagnose`)."""


def grade(case, answer, precision, max_ulps=None):
    """The Verdict for `answer` (None: not answered) to `case` at `precision`.

    With `max_ulps`, an answer that the outcomes pass or accept fails if its
    case is unflagged (flags.unflagged) and its error exceeds `max_ulps` ulps.
    """
    verdict = _graded(case, answer, precision)
    values = ulps.measured(case, answer, precision)
    verdict.ulps = max((err for *_, err in values), default=None)
    verdict.unflagged = not ulps.uncertain(case, precision)
    if (max_ulps is not None and verdict.status != FAIL and verdict.unflagged
            and verdict.ulps is not None and verdict.ulps > max_ulps):
        label, x, exact, err = max(values, key=lambda v: v[3])
        verdict.status, verdict.tags = FAIL, {"ulps"}
        verdict.reason = (f"{label} = {show_apart([x, exact], precision)[0]} is {err:.3g} ulp{'' if err == 1 else 's'} from the "
                          f"exact {show(exact, 'binary64')}, more than --max-ulps {max_ulps:g} "
                          f"(within the tolerance, {verdict.multiple or 0:.3g} × tolerance)")
    return verdict


def _graded(case, answer, precision):
    """The Verdict of the outcomes alone (the tolerance)."""
    outcomes = case.results[precision]
    valid = outcomes[0]
    if answer is None:
        return Verdict(case, FAIL, None, "no answer", tags={"unanswered"})
    if answer.malformed:
        return Verdict(case, FAIL, answer, f"malformed answer: {answer.problem}", tags={"malformed"})
    multiple = _multiple(case, valid, answer)
    status, outcome = grade_answer(answer, outcomes, case)
    if status == PASS:
        return Verdict(case, PASS, answer, multiple=multiple, outcome=0)
    if status == ACCEPTABLE:
        flags = ", ".join(outcome.get("flags", [])) or "no flags given"
        return Verdict(case, ACCEPTABLE, answer, f"acceptable ({flags})", multiple,
                       set(outcome.get("flags", [])),
                       outcome=next(i for i, o in enumerate(outcomes) if o is outcome))
    reason, tags = _explain(case, valid, answer, multiple, precision)
    tags |= _provoked(case, valid, answer, tags, precision)
    return Verdict(case, FAIL, answer, reason, multiple, tags, outcome=closest(case, answer, outcomes))


def _middle(interval):
    """The middle of an interval, for an outcome value the exact answer has none for (two
    roots merged at the precision); None if it is unbounded."""
    lo, hi = interval
    return None if lo is None or hi is None else (lo + hi) / 2


def closest(case, answer, outcomes):
    """The index of the outcome an answer that matched none came closest to: among those it
    is comparable with (an error answer with an error outcome; else the same count or
    object), the one with the smallest error as a multiple of its tolerance, the first among
    equals; None if it is comparable with none."""
    best, index = None, None
    for i, outcome in enumerate(outcomes):
        if outcome.get("error") or answer.refused:
            if outcome.get("error") and answer.refused:
                return i
            continue
        values = measured_values(case, answer, outcome)
        if values is None:
            continue
        worst = max((excess(x, _middle(iv) if e is None else e, iv)
                     for _, x, e, iv in values if iv is not None), default=0.0)
        if best is None or worst < best:
            best, index = worst, i
    return index


ANSWER_SHOWS = {"zero-root-dropped", "tangent-missed", "tangent-split", "negative-by-ulps"}
"""What an answer shows that names its cause better than the inputs' problems do: a
formulation that already has the cure is not told to use it (hints.for_counts)."""


def _provoked(case, valid, answer, tags, precision):
    """The problems of the inputs (diagnose.input_problems) that may explain this failure, as far as
    the answer shows: none where the answer shows its own cause (ANSWER_SHOWS); the ray's
    range whatever it shows; the small root's cancellation (−b + √disc) only where the count
    (or the object) is right and the small root (the first value measured) is what is off."""
    found = diagnose.input_problems(case, precision)
    if diagnose.RAY_RANGE in found:
        return found
    if tags & ANSWER_SHOWS:
        return set()
    if diagnose.NEAR_SURFACE in found:
        values = measured_values(case, answer, valid)     # None: another count or object
        if not values or values[0][3] is None or inside(values[0][1], values[0][3]):
            found = found - {diagnose.NEAR_SURFACE}
    return found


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
    values = measured_values(case, answer, valid)
    if values is None:
        return None
    return max((excess(x, e, iv) for _, x, e, iv in values if e is not None and iv is not None),
               default=0.0)


def _explain(case, valid, answer, multiple, precision):
    """(reason, tags) for an answer that matched no outcome: an error owed or given wrongly,
    else what its operation's explainer (operations.Operation.explainer) says."""
    if valid.get("error") and "error" not in case.expected:     # an error at this precision alone
        exact = ", ".join(show(e, "binary64") for e in _expected_values(case))
        return (f"expected 'error': the exact value ({exact}) is past the largest {precision} number, "
                f"got '{_rest(answer)}'"), {"past-range-not-error"}
    if valid.get("error"):
        argument = case.expected.get("argument", "?")
        return (f"accepted bad input: expected an error naming '{argument}', got '{_rest(answer)}'",
                {"accepted-bad-input"})
    if answer.refused:
        return "refused valid input (answered 'error')", {"refused-valid-input"}
    explain = OPERATIONS[case.operation].explainer_function()
    if explain is None:
        return f"unexpected answer '{_rest(answer)}'", set()
    return explain(case, valid, answer, multiple, precision)


def explain_hits(case, valid, answer, multiple, precision):
    """(reason, tags) for a sphere's or a plane's answer (count and t's) that matched no outcome
    (operations.Operation.explainer names this function)."""
    tags, shown = set(), lambda x: show(x, precision)
    if any(t < 0 for t in answer.t):
        tags.add("negative-t")
    if any(t != t for t in answer.t):
        tags.add("nan")
    if answer.count == 1 and _parallel(case):
        tags.add("parallel-hit")
    if answer.count == 2 and answer.t[0] == answer.t[1]:
        tags.add("tangent-twice")
        return (f"count 2 with t1 = t2 = {shown(answer.t[0])}: two equal t are one intersection, "
                f"(1, t, -1) (decision 1)"), tags
    overflow = _overflow(case, answer.t, precision)
    if "negative-t" in tags and _negative_by_ulps(case, answer, precision):
        tags = (tags - {"negative-t"}) | {"negative-by-ulps"}
    if answer.count != valid.get("count"):
        tags |= overflow or _scaling_tags(case, answer.t) or _missing(case, valid, answer, precision)
        note = _overflow_note(overflow, case, precision) or _MISSING_NOTE.get(
            next(iter(tags & set(_MISSING_NOTE)), None), "")
        return (f"count {answer.count} ({_list(answer.t, precision)}), expected "
                f"{valid.get('count')}{note}"), tags
    if list(answer.t) != sorted(answer.t):
        tags.add("t-order")
        return "t1 > t2: the lab stores the smaller root in t1", tags
    bad_absent = [t for t in answer.absent if t != NO_HIT]
    if bad_absent:
        tags.add("absent-not-no-hit")
        return f"count {answer.count} but an absent root is {shown(bad_absent[0])}, not NO_HIT (-1)", tags
    tags |= overflow or _scaling_tags(case, answer.t)
    return (_outside("t", answer.t, valid.get("t", []), multiple, precision)
            + _overflow_note(overflow, case, precision)), tags


_MISSING_NOTE = {"zero-root-dropped": ": the missing root is exactly 0",
                 "tangent-missed": ": a miss where the ray is exactly tangent",
                 "tangent-split": ": two roots where the ray is exactly tangent"}


def _missing(case, valid, answer, precision):
    """What a count that is not the valid one shows: {'zero-root-dropped'} if one root is
    missing, it is exactly 0 and the others answered are inside their intervals;
    {'tangent-missed'} for a count 0, {'tangent-split'} for a count 2, where the sphere's
    tangent is exact (diagnose.exact_tangent); else nothing."""
    exact = [e for e in case.expected.get("t", []) if isinstance(e, (int, float))]
    intervals = valid.get("t") or []
    if answer.count == valid.get("count", 0) - 1 and 0.0 in exact[:valid.get("count", 0)]:
        zero = exact.index(0.0)
        others = [iv for i, iv in enumerate(intervals) if i != zero]
        if len(others) == len(answer.t) and all(inside(t, iv) for t, iv in zip(answer.t, others)):
            return {"zero-root-dropped"}
    if answer.count in (0, 2) and valid.get("count") == 1 and diagnose.exact_tangent(case):
        return {"tangent-missed" if answer.count == 0 else "tangent-split"}
    return set()


def _negative_by_ulps(case, answer, precision):
    """Every negative t answered is within 4 ulps (at `precision`) of 0 at the scale of the
    case's roots: an exact 0 (or a tiny root) rounded below 0, not a root behind the origin."""
    scale = max([abs(t) for t in answer.t if t == t and math.isfinite(t)]
                + [abs(e) for e in case.expected.get("t", []) if isinstance(e, (int, float))]
                + [_radius_in_t(case)])
    room = 4 * BY_NAME[precision].ulp(max(scale, BY_NAME[precision].tiny))
    return all(-room <= t for t in answer.t if t < 0)


def _radius_in_t(case):
    """A sphere's radius in units of t (r/|D|; 0 for no sphere): the scale of its roots."""
    try:
        r, ray = case.input["sphere"]["radius"], case.input["ray"]
        length = 1.0 if ray["normalize"] else math.hypot(*ray["direction"])
        return abs(r) / length if length and math.isfinite(r / length) else 0.0
    except (KeyError, TypeError, ZeroDivisionError, OverflowError):
        return 0.0


def explain_scene(case, valid, answer, multiple, precision):
    """(reason, tags) for a scene's answer (object, t and its optional normal) that matched no outcome
    (operations.Operation.explainer names this function)."""
    tags, shown = set(), lambda x: show(x, precision)
    other = next((o for o in case.results[precision][1:] if not o.get("error")
                  and o.get("index") == answer.index >= 0 and inside(answer.t[0], scene_interval(o))
                  and answer.normal is not None and "normal" in o), None)
    if other:      # an acceptable object and t: only its normal is wrong
        middles = [(lo + hi) / 2 for lo, hi in other["normal"]]
        reason, tags = _normal_reason(answer.normal, other["normal"], middles, None, precision,
                                      case.model, _hit_surface(case, answer.index),
                                      "its normal (the middle of its intervals)")
        flags = ", ".join(other.get("flags", [])) or "acceptable"
        return f"object {answer.index} ({flags}): {reason}", tags
    if answer.index != valid.get("index"):
        overflow = _overflow(case, answer.t, precision) if answer.index >= 0 else set()
        if answer.index >= 0 and answer.t[0] == NO_HIT:
            tags.add("no-hit-as-t")
        elif (answer.index >= 0 and valid.get("index", -1) >= 0 and TIE_FLAGS & set(case.flags)
              and inside(answer.t[0], scene_interval(valid))):
            tags.add("tie")
        else:
            tags |= overflow or _scaling_tags(case, answer.t)
        t_text = f" at t = {shown(answer.t[0])}" if answer.t else ""
        return (f"object {answer.index}{t_text}, expected object {valid.get('index')}"
                + _overflow_note(overflow, case, precision)), tags
    if not inside(answer.t[0], scene_interval(valid)):
        if answer.t[0] < 0:
            tags.add("negative-t")
        overflow = _overflow(case, answer.t, precision)
        tags |= overflow or _scaling_tags(case, answer.t)
        return (_outside("t", answer.t, [scene_interval(valid)], multiple, precision)
                + _overflow_note(overflow, case, precision)), tags
    return _normal_reason(answer.normal, valid.get("normal"), case.expected.get("normal", []),
                          multiple, precision, case.model, _hit_surface(case, answer.index))


def explain_normal(case, valid, answer, multiple, precision):
    """(reason, tags) for normal_at's answer that matched no outcome
    (operations.Operation.explainer names this function)."""
    plane = "plane" in case.input.get("object", {})
    return _normal_reason(answer.normal, valid.get("normal", []), case.expected.get("normal", []),
                          multiple, precision, case.model, PLANE if plane else AT_POINT)


def explain_point(case, valid, answer, multiple, precision):
    """(reason, tags) for point_at's answer that matched no outcome
    (operations.Operation.explainer names this function)."""
    tags = set()
    if any(x != x for x in answer.point):
        tags.add("nan")
    overflow = _overflow(case, answer.point, precision)
    tags |= overflow or _point_scaling_tags(case, answer.point)
    return (_outside("coordinate", answer.point, valid.get("point", []), multiple, precision, names="xyz")
            + _overflow_note(overflow, case, precision)), tags


def _outside(what, values, intervals, multiple, precision, names=None):
    for i, (x, iv) in enumerate(zip(values, intervals)):
        if not inside(x, iv):
            label = f"{what} {names[i]}" if names else f"{what}{i + 1 if len(values) > 1 else ''}"
            x_text, lo, hi = show_apart([x, *iv], precision)
            times = f", {multiple:.3g} × tolerance" if multiple is not None and math.isfinite(multiple) else ""
            return f"{label} = {x_text} outside [{lo}, {hi}]{times}"
    return "matched no outcome"


def _overflow(case, answered, precision):
    """{'overflow'} if an answered value is infinite, or huge (within 16× of the largest finite
    number and 16× past the exact one), where the exact value is finite at `precision`;
    {'beyond-range'} if it is past the largest finite number as the exact value is (no hit,
    decision 10)."""
    largest = BY_NAME[precision].max
    for x, e in zip(answered, _expected_values(case)):
        if not isinstance(e, (int, float)) or x != x:
            continue
        if abs(e) > largest and abs(x) > largest:
            return {"beyond-range"}
        if abs(e) <= largest and (math.isinf(x) or abs(x) > largest
                                  or (abs(x) >= largest / 16 and abs(x) > 16 * abs(e))):
            return {"overflow"}
    return set()


def _overflow_note(overflow, case, precision):
    if "beyond-range" in overflow:
        return f": a t past the largest {precision} number is no hit (decision 10)"
    if not overflow:
        return ""
    exact = [e for e in _expected_values(case) if isinstance(e, (int, float))]
    return (f": overflow (the exact value{'s are' if len(exact) > 1 else ' is'} "
            f"{', '.join(show(e, precision) for e in exact)}, finite)")


AT_HIT, AT_POINT, PLANE = "", "point-", "plane-"
"""Whose normal is graded, as the prefix of its tags (the hints say each in its own words): a
sphere's at a scene's hit (t and the hit point move it), a sphere's at a point given
(normal_at: no ray, no t), a plane's (N/|N|, wherever it is asked)."""


def _hit_surface(case, index):
    """AT_HIT for a sphere hit, PLANE for a plane hit (object `index` of the case's scene)."""
    objects = case.input.get("scene", {}).get("objects", [])
    return PLANE if 0 <= index < len(objects) and "plane" in objects[index] else AT_HIT


def _normal_reason(normal, intervals, exact, multiple, precision, model, surface=AT_HIT,
                   exact_name="the exact normal"):
    """(reason, tags) for a normal outside its intervals: flipped, not unit (K and u of `model`,
    the case's header's), or off in direction; each tag prefixed by `surface` (AT_HIT,
    AT_POINT or PLANE)."""
    reason, tags = _normal_problems(normal, intervals, exact, multiple, precision, model, exact_name)
    return reason, {surface + tag for tag in tags}


def _normal_problems(normal, intervals, exact, multiple, precision, model, exact_name):
    shown = lambda v: "(" + ", ".join(show(x, precision) for x in v) + ")"
    text, exact_text = f"normal {shown(normal)}", shown(exact)
    intervals = intervals or []
    length = math.hypot(*normal)
    if not math.isfinite(length) or not length:
        return f"{text} is no direction ({exact_name} is {exact_text})", {"normal-off"}
    unit = [x / length for x in normal]
    tags, notes = set(), []
    if not is_unit(normal, precision, model):    # | |n| - 1 | > K u: graded apart from the direction
        tags.add("normal-not-unit")
        notes.append(f"not unit: |n| = {show(length, 'binary64')}")
    if sum(x * y for x, y in zip(unit, exact)) < 0:
        tags.add("normal-flipped")
        notes.insert(0, f"flipped: {exact_name} is {exact_text}")
    elif not normal_inside(unit, intervals):
        tags.add("normal-off")
        cross = math.hypot(*(unit[i] * exact[j] - unit[j] * exact[i] for i, j in ((1, 2), (2, 0), (0, 1))))
        times = f", {multiple:.3g} × tolerance" if multiple is not None and math.isfinite(multiple) else ""
        notes.insert(0, f"off by {math.asin(min(cross, 1.0)):.3g} rad from {exact_name} {exact_text} "
                        f"({_outside('n', unit, intervals, None, precision, names='xyz')} "
                        f"for n/|n|{times})")
    if not notes:          # the direction and |n| are each within the tolerance, the coordinates not
        return f"{text}: " + _outside("coordinate", normal, intervals, multiple, precision, names="xyz"), {
            "normal-off"}
    return f"{text} is " + "; and ".join(notes), tags


def _list(ts, precision):
    return ", ".join(show(t, precision) for t in ts) if ts else "no t"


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
        if e and math.isfinite(x) and abs(x - e * factor) <= 0.01 * abs(x - e):
            return {"unnormalized" if ray.get("normalize", True) else "normalized-anyway"}
    return set()


def _point_scaling_tags(case, answered):
    """'unnormalized' when the point is P + D t with the raw D although normalize was 1."""
    ray, t = _ray(case), case.input.get("t")
    P, D, exact = ray.get("origin"), ray.get("direction"), case.expected.get("point")
    if not (ray.get("normalize") and P and D and exact and isinstance(t, (int, float))):
        return set()
    raw = [p + d * t for p, d in zip(P, D)]
    if not all(math.isfinite(x) for x in [*raw, *answered]):
        return set()
    if raw != exact and math.dist(answered, raw) <= 0.01 * math.dist(answered, exact):
        return {"unnormalized"}
    return set()

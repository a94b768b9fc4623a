"""The digit count: whether the answers were printed with enough digits for the precision.

An implementation that prints with %g (6 significant digits), or with
%.9g although it computes in binary64, moves every answer by up to half a
unit in its last printed digit — far more than the tolerance of a
well-conditioned case — and then fails thousands of cases for the printing
alone.  The report says so once, first, and a failure that the printing
explains (an outcome would match had each printed number been anywhere
within its rounding) is tagged `digits`, so that its other hints do not
blame the formulas for it.
"""
import math
from dataclasses import dataclass, replace

from ..operations import inside, scene_interval
from ..suite import FAIL, matches
from .numbers import DIGITS, significant_digits


@dataclass
class Printing:
    carried: int       # the most significant digits any decimal number in the answers carries
    needed: int        # what the precision needs to read back (numbers.DIGITS)
    explained: int     # failures within the rounding of `carried` digits of an outcome
    failures: int      # all the failures
    precision: str

    @property
    def message(self):
        return (f"your answers carry {self.carried} significant digits; {self.precision} needs "
                f"{self.needed}: print with %.{self.needed}g or %a")

    def as_dict(self):
        return {"carried": self.carried, "needed": self.needed, "explained": self.explained,
                "message": self.message}


def carried(text):
    """The most significant digits a decimal number in the answer lines `text` carries, or None
    when they carry no decimal number, or a hex float (exact, whatever its digits)."""
    most = None
    for line in text.splitlines():
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        for token in words[1:]:
            digits = significant_digits(token)
            if digits is None and token.lower().lstrip("+-").startswith("0x"):
                return None
            if digits is not None:
                most = digits if most is None else max(most, digits)
    return most


def check(text, verdicts, precision):
    """The Printing of answer `text` if it carries too few digits and that explains some failure
    (each such verdict tagged `digits`, its reason saying so), else None."""
    digits, needed = carried(text), DIGITS[precision]
    if digits is None or digits >= needed:
        return None
    failed = [v for v in verdicts if v.status == FAIL]
    # a failure by --max-ulps alone already matches an outcome: the nudge would say nothing
    explained = [v for v in failed if v.answer is not None and "ulps" not in v.tags
                 and explained_by_digits(v.case, v.answer, precision, digits)]
    for v in explained:
        v.tags.add("digits")
        v.reason += f" (within the rounding of {digits} printed digits)"
    return Printing(digits, needed, len(explained), len(failed), precision) if explained else None


def _rounding(x, digits):
    """Half a unit in the last of `digits` significant digits of x: how far its printing moved it."""
    if not math.isfinite(x) or x == 0:
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - digits + 1)


def _nudged(x, interval, digits):
    """x moved as far toward the middle of `interval` as its printing could have moved it (so
    that two roots printed alike come apart), if that lands inside; else x."""
    lo, hi = interval if interval else (None, None)
    if x != x or (lo is None and hi is None):
        return x
    middle = (lo + hi) / 2 if lo is not None and hi is not None else lo if lo is not None else hi
    h = _rounding(x, digits)
    moved = min(max(middle, x - h), x + h)
    return moved if inside(moved, interval) else x


def _nudge_all(values, intervals, digits):
    return tuple(_nudged(x, iv, digits) for x, iv in zip(values, intervals)) + tuple(values[len(intervals):])


def _apart(ts, intervals, digits):
    """Two roots printed alike, moved apart within their rounding (t1 down, t2 up), each kept
    inside its interval."""
    (t1, t2), ((lo1, hi1), (lo2, hi2)) = ts, intervals
    h1, h2 = _rounding(t1, digits), _rounding(t2, digits)
    down = max(t1 - h1, lo1 if lo1 is not None else t1 - h1)
    up = min(t2 + h2, hi2 if hi2 is not None else t2 + h2)
    return (min(down, hi1) if hi1 is not None else down, max(up, lo2) if lo2 is not None else up)


def explained_by_digits(case, answer, precision, digits):
    """Whether some outcome of `case` matches `answer` with each answered number moved within the
    rounding of `digits` significant digits."""
    for outcome in case.results[precision]:
        if outcome.get("error"):
            continue
        if answer.kind == "hits" and answer.count == outcome.get("count"):
            candidate = replace(answer, t=_nudge_all(answer.t, outcome.get("t", []), digits))
            if len(set(candidate.t)) < len(candidate.t) or list(candidate.t) != sorted(candidate.t):
                # two roots printed alike: moved toward their intervals' middles they may cross
                candidate = replace(answer, t=_apart(answer.t, outcome.get("t", []), digits))
        elif answer.kind == "scene" and answer.index == outcome.get("index") and answer.index >= 0:
            normal = answer.normal
            if normal is not None and "normal" in outcome:
                normal = _nudge_all(normal, outcome["normal"], digits)
            candidate = replace(answer, t=_nudge_all(answer.t, [scene_interval(outcome)], digits), normal=normal)
        elif answer.kind == "point":
            candidate = replace(answer, point=_nudge_all(answer.point, outcome.get("point", []), digits))
        elif answer.kind == "normal":
            candidate = replace(answer, normal=_nudge_all(answer.normal, outcome.get("normal", []), digits))
        else:
            continue
        if candidate != answer and matches(outcome, candidate, case):
            return True
    return False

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
from dataclasses import dataclass

from ..operations import inside, measured_values, with_values
from ..suite import matches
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


class Carried:
    """The most significant digits a decimal number in the answers graded carries, folded line
    by line; None when they carry no decimal number, or a hex float (exact, whatever its
    digits)."""

    def __init__(self):
        self.most, self.hex = None, False

    def see(self, words):
        """Fold in one answer line's words (its id first); the digits that line carries at most
        (None: no decimal number)."""
        here = None
        for token in words[1:]:
            digits = significant_digits(token)
            if digits is None and token.lower().lstrip("+-").startswith("0x"):
                self.hex = True
            if digits is not None:
                here = digits if here is None else max(here, digits)
        if here is not None:
            self.most = here if self.most is None else max(self.most, here)
        return here

    @property
    def digits(self):
        return None if self.hex else self.most


def carried(text):
    """The Carried digits of answer `text` (every line not a comment)."""
    folded = Carried()
    for line in text.splitlines():
        words = line.split()
        if words and not words[0].startswith("#"):
            folded.see(words)
    return folded.digits


def explained_up_to(verdict, precision, lowest):
    """The most printed digits, from `lowest` (the digits its own line carries; no line carries
    fewer than the answers do at most) to one short of what `precision` needs, whose rounding
    explains the failed `verdict`: an outcome would match had each number been anywhere
    within it.  None if `lowest` already does not; a failure by --max-ulps alone already
    matches an outcome, and an unanswered case has nothing printed.  Fewer digits round
    more widely, so a failure explained at some digits is explained at fewer: the report
    needs only this number to decide at the end, when the answers' digits are known."""
    if verdict.answer is None or "ulps" in verdict.tags:
        return None
    found = None
    for digits in range(max(lowest or 1, 1), DIGITS[precision]):
        if not explained_by_digits(verdict.case, verdict.answer, precision, digits):
            break
        found = digits
    return found


def printing(carried_digits, report, precision):
    """The Printing of answers that carry `carried_digits` if that is too few and explains
    some of `report`'s failures (folded with explained_up_to), else None."""
    needed = DIGITS[precision]
    if carried_digits is None or carried_digits >= needed:
        return None
    explained = sum(n for row in report.families.values() for level, (n, *_) in row.levels.items()
                    if level >= carried_digits)
    return Printing(carried_digits, needed, explained, report.failures, precision) if explained else None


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
    rounding of `digits` significant digits (the numbers operations.measured_values gives)."""
    for outcome in case.results[precision]:
        if outcome.get("error"):
            continue
        values = measured_values(case, answer, outcome)
        if not values:
            continue
        numbers = [x for _, x, _, _ in values]
        intervals = [iv for *_, iv in values]
        moved = [_nudged(x, iv, digits) for x, iv in zip(numbers, intervals)]
        if len(moved) == 2 and not moved[0] < moved[1]:
            # two roots printed alike: moved toward their intervals' middles they may cross
            moved = list(_apart(numbers, intervals, digits))
        candidate = with_values(case, answer, moved)
        if candidate != answer and matches(outcome, candidate, case):
            return True
    return False

"""The digit count: whether the answers were printed with enough digits for the precision.

An implementation that prints with %g (6 significant digits), or with
%.9g although it computes in binary64, moves every answer by up to half a
unit in its last printed digit — far more than the tolerance of a
well-conditioned case — and then fails thousands of cases for the printing
alone.  The report says so once, first, and a failure that the printing
explains (an outcome would match had each printed number been anywhere
within its rounding) is tagged `digits`, so that its other hints do not
blame the formulas for it.

A fixed number of decimals (C's %.6f, JavaScript's toFixed(6)) is the other
printing that moves answers: by half a unit in the last decimal, absolutely,
so that a large value carries 17 digits and more (the digit count never
says so) while a t below 10⁻⁶ prints as 0.000000.  `Carried` sees that every
number with a point has the same digits after it, and `fixed_decimals` makes
it the Diagnosis of the failures that rounding explains.
"""
import math
import re
from dataclasses import dataclass

from ..operations import inside, measured_values, with_values
from ..suite import matches
from .diagnose import FIXED_DECIMALS, Diagnosis
from .numbers import DIGITS, significant_digits

_FIXED = re.compile(r"[+-]?\d*\.(\d*)")
"""A decimal number in fixed notation with a point: its digits after the point."""
FIXED_UP_TO = 1e21
"""Where JavaScript's toFixed gives up fixed notation: an exponent past it says nothing
about the decimals printed."""
FIXED_LEAST = 10
"""Numbers with a point, all with the same digits after it, before the answers are said to
be printed with a fixed number of decimals."""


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
        self.decimals = None         # the digits after the point of every fixed number so far
        self.pointed = 0             # numbers in fixed notation with a point
        self.varied = False          # two of them with different digits after the point, or
        #                              a number with an exponent: no fixed number of decimals
        self.line_decimals = None    # the last line's digits after the point, if all alike

    def see(self, words):
        """Fold in one answer line's words (its id first); the digits that line carries at most
        (None: no decimal number).  `line_decimals` is then the digits after the point its
        numbers with a point share (None: none, or not alike)."""
        here, decimals, alike = None, None, True
        for token in words[1:]:
            digits = significant_digits(token)
            if digits is None and token.lower().lstrip("+-").startswith("0x"):
                self.hex = True
            if digits is not None:
                here = digits if here is None else max(here, digits)
                fixed = _FIXED.fullmatch(token)
                if fixed is None and "e" in token.lower() and abs(float(token)) < FIXED_UP_TO:
                    self.varied, alike = True, False
                elif fixed is not None:
                    k = len(fixed.group(1))
                    self.pointed += 1
                    if decimals is not None and k != decimals:
                        alike = False
                    decimals = k
                    if self.decimals is not None and k != self.decimals:
                        self.varied = True
                    self.decimals = k
        if here is not None:
            self.most = here if self.most is None else max(self.most, here)
        self.line_decimals = decimals if alike else None
        return here

    @property
    def fixed(self):
        """The digits after the point every answered number with a point has, if the answers
        are printed so (at least FIXED_LEAST such numbers, none with an exponent); else None."""
        if self.hex or self.varied or self.pointed < FIXED_LEAST:
            return None
        return self.decimals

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
    explained = sum(n for row in report.families.values()
                    for (level, _), (n, *_) in row.levels.items() if level >= carried_digits)
    return Printing(carried_digits, needed, explained, report.failures, precision) if explained else None


def fixed_decimals(decimals, precision):
    """The Diagnosis of answers printed with `decimals` digits after the point (Carried.fixed;
    None: not so printed); the report counts what it explains."""
    if decimals is None:
        return None
    needed = DIGITS[precision]
    return Diagnosis(FIXED_DECIMALS,
                     f"your answers are printed with a fixed {decimals} digits after the point "
                     f"(as %.{decimals}f or JavaScript's toFixed({decimals}) print): a number below "
                     f"10^-{decimals} prints as 0 and every number moves by up to half a unit in its "
                     f"last decimal; print with %.{needed}g or %a (in JavaScript String(x))")


def explained_by_decimals(case, answer, precision, decimals):
    """Whether some outcome of `case` matches `answer` with each answered number moved within
    the rounding of `decimals` digits after the point (half of 10^-decimals)."""
    half = 0.5 * 10.0 ** -decimals
    return _explained(case, answer, precision, lambda x: half if math.isfinite(x) else 0.0)


def _rounding(x, digits):
    """Half a unit in the last of `digits` significant digits of x: how far its printing moved it."""
    if not math.isfinite(x) or x == 0:
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - digits + 1)


def _nudged(x, interval, h):
    """x moved as far toward the middle of `interval` as its printing could have moved it (by
    up to `h`; so that two roots printed alike come apart), if that lands inside; else x."""
    lo, hi = interval if interval else (None, None)
    if x != x or (lo is None and hi is None):
        return x
    middle = (lo + hi) / 2 if lo is not None and hi is not None else lo if lo is not None else hi
    moved = min(max(middle, x - h), x + h)
    return moved if inside(moved, interval) else x


def _apart(ts, intervals, rounding):
    """Two roots printed alike, moved apart within their rounding (t1 down, t2 up), each kept
    inside its interval."""
    (t1, t2), ((lo1, hi1), (lo2, hi2)) = ts, intervals
    h1, h2 = rounding(t1), rounding(t2)
    down = max(t1 - h1, lo1 if lo1 is not None else t1 - h1)
    up = min(t2 + h2, hi2 if hi2 is not None else t2 + h2)
    return (min(down, hi1) if hi1 is not None else down, max(up, lo2) if lo2 is not None else up)


def explained_by_digits(case, answer, precision, digits):
    """Whether some outcome of `case` matches `answer` with each answered number moved within the
    rounding of `digits` significant digits (the numbers operations.measured_values gives)."""
    return _explained(case, answer, precision, lambda x: _rounding(x, digits))


def _explained(case, answer, precision, rounding):
    """Whether some outcome of `case` matches `answer` with each answered number x moved by up
    to rounding(x), how far its printing may have moved it."""
    for outcome in case.results[precision]:
        if outcome.get("error"):
            continue
        values = measured_values(case, answer, outcome)
        if not values:
            continue
        numbers = [x for _, x, _, _ in values]
        intervals = [iv for *_, iv in values]
        moved = [_nudged(x, iv, rounding(x)) for x, iv in zip(numbers, intervals)]
        if len(moved) == 2 and not moved[0] < moved[1]:
            # two roots printed alike: moved toward their intervals' middles they may cross
            moved = list(_apart(numbers, intervals, rounding))
        candidate = with_values(case, answer, moved)
        if candidate != answer and matches(outcome, candidate, case):
            return True
    return False


def explain_failure(verdict, case, answer, precision, here, decimals):
    """What the digits of a failed answer's line explain (`here`: the most digits it carries,
    Carried.see's; `decimals`: the digits after the point its numbers share, or None):
    recorded on the verdict, for the report's hints."""
    verdict.explained_digits = explained_up_to(verdict, precision, here)
    if (decimals is not None and "ulps" not in verdict.tags
            and explained_by_decimals(case, answer, precision, decimals)):
        verdict.diagnosable.add(FIXED_DECIMALS)


def diagnose_answers(report, carried, precision, found=()):
    """The report's diagnoses of the answers as a whole: `found` (others', e.g. the binary32
    one) and the digits' (a fixed number of decimals), then what the digits printed explain."""
    found = [*found, fixed_decimals(carried.fixed, precision)]
    report.diagnose([d for d in found if d])
    shown = printing(carried.digits, report, precision)
    if shown:
        report.explain_by_digits(shown)

"""Errors in ulps: how far each answer is from the exact value, and the strict grade (--max-ulps).

The tolerance says whether an answer is right; this says how close it is.
An answer's error is the largest over its measured values of
|answer − exact| in units in the last place of the exact value rounded to
the graded precision (the smallest subnormal for an exact value of 0),
computed exactly in rationals.  At binary32 the answer is the binary32
number its decimal names, the nearest one, as strtof reads it: `%.9g` names
a float uniquely, and the few hundredths of an ulp between that decimal and
the float are printing, not error.  The exact value is the case's `expected`,
the exact result rounded once to binary64 (spec/09).  Measured are:

* a sphere's or plane's t's, when the answer's count is the exact count;
* a scene's t, when the answer's index is the exact index (its optional
  normal is not measured);
* every coordinate of a point_at or normal_at answer;

and no value whose exact value is past the precision's largest number (its
answer is an error or no hit, graded by the outcomes alone).

`--max-ulps X` fails an answer that the outcomes pass (or accept) if its
error exceeds X and its case is unflagged at the precision: no flag whose
record says `uncertain` (conformance/flags.py) among the case's flags or its
outcomes' there (spec/11, "A strict grade").  Standard library only.
"""
import math
from fractions import Fraction

from ..flags import unflagged
from ..operations import measured_values
from ..precision import BY_NAME, to_binary32

def uncertain(case, precision):
    """True if `case` is not unflagged (conformance/flags.py): it carries a flag that makes
    the outcome uncertain, on itself or on an outcome at `precision`."""
    flags = set(case.flags)
    for outcome in case.results.get(precision, []):
        flags.update(outcome.get("flags", []))
    return not unflagged(flags)


def ulp_of(exact, precision):
    """One ulp of `exact` rounded to `precision` (the smallest subnormal for 0), or None when
    it rounds past the precision's largest number."""
    p = BY_NAME[precision]
    if abs(exact) > p.max:
        return None
    rounded = exact
    if precision == "binary32":
        try:
            rounded = to_binary32(exact)
        except OverflowError:
            return None
    if math.isinf(rounded):
        return None
    return p.ulp(rounded)


def error(x, exact, precision):
    """|x − exact| in ulps of `exact` at `precision` (inf for an infinite or NaN x; None when
    `exact` is past the precision's range); at binary32, x is first read as the nearest
    binary32 number."""
    ulp = ulp_of(exact, precision)
    if ulp is None:
        return None
    if precision == "binary32" and math.isfinite(x):
        try:
            x = to_binary32(x)
        except OverflowError:   # a decimal past the largest binary32 number: strtof's inf
            return math.inf
    if not math.isfinite(x):
        return math.inf
    if x == exact:
        return 0.0
    difference = x - exact
    # TwoSum: the rounding error of x - exact; where it is 0 the difference is exact, and so is
    # its quotient by a power of two that neither overflows nor underflows
    back = difference - x
    if (x - (difference - back)) + (-exact - back) == 0 and math.isfinite(difference):
        quotient = abs(difference) / ulp
        if math.isfinite(quotient) and quotient >= 2.0 ** -1022:
            return quotient
    try:
        return float(abs(Fraction(x) - Fraction(exact)) / Fraction(ulp))
    except OverflowError:       # more ulps than binary64 counts (an answer far from an exact 0)
        return math.inf


def measured(case, answer, precision):
    """[(label, answer value, exact value, error in ulps)] of the values of `answer` that are
    measured (the module's docstring; operations.measured_values against the exact answer);
    [] when none is."""
    if "error" in case.expected or case.results[precision][0].get("error"):
        return []       # an error is owed (at this precision alone: past its range)
    out = []
    for label, x, e, _ in measured_values(case, answer) or []:
        if isinstance(e, (int, float)) and not isinstance(e, bool):
            err = error(x, e, precision)
            if err is not None:
                out.append((label, x, e, err))
    return out


def nearest_rank(sorted_errors, share):
    """The error that a `share` of the answers are within: the nearest-rank percentile, one
    answer's own error (never an average of two)."""
    rank = max(1, math.ceil(share * len(sorted_errors)))
    return sorted_errors[rank - 1]


EXACT_UP_TO = 1 << 16
"""The answers a Spread keeps one by one: up to this many, its p99 and median are exact."""
BINS_PER_OCTAVE = 64
"""Past EXACT_UP_TO answers, a Spread counts the errors in bins 2^(1/64) wide (1.1 %)."""
ZERO_BIN, INFINITE_BIN = -(1 << 30), 1 << 30     # the bins of an error of 0 and of inf


def bin_of(x):
    """The log-spaced bin of an error x >= 0: k with 2^(k/B) <= x < 2^((k+1)/B), B bins an octave."""
    if x == 0:
        return ZERO_BIN
    if math.isinf(x):
        return INFINITE_BIN
    mantissa, exponent = math.frexp(x)            # x = mantissa 2^exponent, mantissa in [1/2, 1)
    k = (exponent - 1) * BINS_PER_OCTAVE + min(BINS_PER_OCTAVE - 1,
                                               int((math.log2(mantissa) + 1) * BINS_PER_OCTAVE))
    while x >= bin_top(k):         # log2's rounding at a bin's edge: the top must bound x
        k += 1
    return k


def bin_top(k):
    """The upper edge of bin k: what a binned p99 or median reports (at most 1.1 % above)."""
    if k == ZERO_BIN:
        return 0.0
    if k == INFINITE_BIN:
        return math.inf
    return 2.0 ** ((k + 1) / BINS_PER_OCTAVE)


def _binned(values):
    """{bin: count} of `values` (errors in ulps)."""
    bins = {}
    for v in values:
        k = bin_of(v)
        bins[k] = bins.get(k, 0) + 1
    return bins


class Spread:
    """The errors in ulps of a set of answers in bounded memory: their number and largest,
    exact always; their p99 and median by nearest rank, exact while there are at most
    EXACT_UP_TO, and past that the upper edge of the log-spaced bin (BINS_PER_OCTAVE an
    octave) that holds that rank, never below the true value and at most 1.1 % above it
    (spec/11, 'A strict grade')."""

    def __init__(self):
        self.answers, self.max = 0, None
        self.values, self.bins = [], None      # the errors one by one; past EXACT_UP_TO, bin counts

    @classmethod
    def of(cls, errors):
        spread = cls()
        for x in errors:
            spread.add(x)
        return spread

    @property
    def exact(self):
        return self.bins is None

    def add(self, x):
        self.answers += 1
        self.max = x if self.max is None else max(self.max, x)
        if self.bins is None:
            self.values.append(x)
            if len(self.values) > EXACT_UP_TO:
                self.bins = {}
                for v in self.values:
                    self.bins[bin_of(v)] = self.bins.get(bin_of(v), 0) + 1
                self.values = []
        else:
            k = bin_of(x)
            self.bins[k] = self.bins.get(k, 0) + 1

    def merge(self, other):
        """Fold in the errors of `other`: the Spread that adding them one by one would give,
        in any order (its summary depends on the errors alone, not on their order)."""
        if not other.answers:
            return
        self.max = other.max if self.max is None else max(self.max, other.max)
        self.answers += other.answers
        if self.bins is None and other.bins is None and self.answers <= EXACT_UP_TO:
            self.values += other.values
            return
        bins = self.bins if self.bins is not None else _binned(self.values)
        for k, n in (other.bins if other.bins is not None else _binned(other.values)).items():
            bins[k] = bins.get(k, 0) + n
        self.bins, self.values = bins, []

    def rank(self, share):
        """The error at the nearest rank of `share` (a binned one as the class says)."""
        if self.bins is None:
            return nearest_rank(sorted(self.values), share)
        rank, seen = max(1, math.ceil(share * self.answers)), 0
        for k in sorted(self.bins):
            seen += self.bins[k]
            if seen >= rank:
                return min(bin_top(k), self.max)
        return self.max

    def summary(self):
        """{'answers', 'max', 'p99', 'median'} (None where there are no answers)."""
        if not self.answers:
            return {"answers": 0, "max": None, "p99": None, "median": None}
        return {"answers": self.answers, "max": self.max, "p99": self.rank(0.99),
                "median": self.rank(0.5)}


def summary(errors):
    """{'answers', 'max', 'p99', 'median'} of a list of errors in ulps (None when empty)."""
    return Spread.of(errors).summary()


def compact(x):
    """An error in ulps in at most 6 characters: '0', '6.9e-3', '0.495', '4.3', '125', '1.0e3', 'inf'."""
    if x is None:
        return "-"
    if math.isinf(x):
        return "inf"
    if x == 0:
        return "0"
    if 0.01 <= x < 1000:
        return f"{x:.3g}"
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def as_json(summary_):
    """A summary with its infinities as the string 'inf' (JSON has no infinity)."""
    return {k: ("inf" if isinstance(v, float) and math.isinf(v) else v) for k, v in summary_.items()}

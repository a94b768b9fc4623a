"""The flags a case carries, one record each (as Wycheproof writes them): what it means,
what it does to grading, and the spec section that explains it.

The vector headers' `flags` carry each record whole (the generator's
catalog.py), and the runner's hint for a failing flagged case is built from
`effect` and `section` (runner/hints.py).  Each family is a
flag of its cases too; its text is the family's description.  Standard
library only.
"""
from typing import NamedTuple

from .sections import Section

TOLERANCES = Section("spec/13-exact-values-and-tolerances.md", "Tolerances")
FAMILIES = Section("spec/13-exact-values-and-tolerances.md", "The families")
ONE_ANSWER = Section("spec/13-exact-values-and-tolerances.md", "Cases with one right answer")


class Flag(NamedTuple):
    name: str
    description: str      # what the case is
    effect: str           # what the flag does to grading
    section: Section      # where the spec explains it
    uncertain: bool       # the outcome itself is uncertain under it (the count, whether a root
                          # counts, which object is closest, whether a hit is found), so that no
                          # error in ulps is owed: the strict grade (--max-ulps) leaves it alone


FLAGS = {flag.name: flag for flag in [
    Flag("binary64-range",
         "an input is not a binary32 number (on purpose: the family needs binary64 range or "
         "resolution); the case has no binary32 results",
         "graded at binary64 only: a binary32 implementation is not given the case", FAMILIES, uncertain=False),
    Flag("exact",
         "every intermediate of every formulation of the catalogue (the lab's formulas, the "
         "stable formulation and the must-pass table's: origin shift, object space, half-b) is "
         "exactly a number of this precision: the outcome has no rounding in it, so it is the "
         "only right one (set on the valid outcome of each precision where it holds)",
         "no acceptable outcome at this precision: the exact count, index and t are the one "
         "right answer — a failure is a wrong rule (t >= 0, tangency, ties, parallel rays), "
         "not rounding", ONE_ANSWER, uncertain=False),
    Flag("near-tangent",
         "the ray is within the tolerance of tangency: inputs perturbed by K u may give 0, 1 or "
         "2 intersections; every count is acceptable, with t in an interval widened by the "
         "perturbed discriminant",
         "near tangency the count itself is not determined by the inputs; the case lists every "
         "acceptable count — a failure here means a count or a t that no nearby input gives",
         TOLERANCES, uncertain=True),
    Flag("close-roots",
         "the two roots are within each other's tolerance: an implementation may compute them "
         "equal, which is one intersection (decision 1), or distinct",
         "one intersection and two are both acceptable, each t inside its interval", TOLERANCES, uncertain=True),
    Flag("root-near-zero",
         "a root is within its tolerance of t = 0: whether it counts (t >= 0) may flip under a "
         "perturbation of the inputs by K u",
         "the root may be counted or dropped: both counts are acceptable", TOLERANCES, uncertain=True),
    Flag("binary32-overflow",
         "a t is within its tolerance of the largest binary32 number: a binary32 implementation "
         "may find it, or (decision 10) report no hit",
         "at binary32 the far hit and no hit are both acceptable", TOLERANCES, uncertain=True),
    Flag("t-overflow",
         "a t is within its tolerance of the largest finite number of the precision",
         "the far hit and no hit (decision 10) are both acceptable", TOLERANCES, uncertain=True),
    Flag("parallel-undecided",
         "D.N is within its rounding error of 0: the ray may be reported parallel (no hit) or "
         "hitting at any t beyond the bound given",
         "no hit, or a hit at any t beyond the bound, is acceptable", TOLERANCES, uncertain=True),
    Flag("near-tie",
         "two objects' t intervals overlap: either may be reported as the closest hit",
         "either object is an acceptable closest hit, at a t inside its own interval", TOLERANCES, uncertain=True),
    Flag("exact-tie",
         "two objects have exactly the same t: the first added wins (decision 6)",
         "only the object added first passes: the tie rule decides, not rounding", TOLERANCES, uncertain=False),
]}

UNCERTAIN = frozenset(name for name, flag in FLAGS.items() if flag.uncertain)
"""The flags under which the outcome is uncertain (each record's `uncertain`)."""
CERTAIN = frozenset(FLAGS) - UNCERTAIN
"""The others: which precisions a case applies at, an outcome without rounding, a tie that the
tie rule decides."""


def unflagged(flags):
    """Whether a case carrying `flags` (its own and its outcomes' at a precision) is
    *unflagged*: it carries no flag that makes its outcome uncertain.  The one meaning of the
    word in the runner and spec/11: the cases the strict grade (--max-ulps) grades."""
    return not set(flags) & UNCERTAIN

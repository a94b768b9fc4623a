"""Which cases of the suite a run grades: --operation, --family, --flag and --unit-directions,
and what the report says of the cases they leave out.

A renderer is graded on its contract: the operations it has (`--operation
sphere`), the families it asks for (`--family sphere/random`: a family is
named by its operation, a bare name only where one operation has it), and,
for one whose rays are unit directions, only the cases whose ray is
normalized or already of length 1 (`--unit-directions`; spec/02's ray:
with normalize=1 the direction used is D/|D|, so any D is a unit
direction then).  A run so narrowed never passes the suite: the report
counts the cases left out, by the option that left them out, and its
verdict says "PASS on the selected cases".
"""
from dataclasses import dataclass, field
from fractions import Fraction

from ..operations import OPERATIONS

ANSWERED = tuple(name for name, op in OPERATIONS.items() if op.answer)
"""The operations an implementation answers (a case of errors.json is one of theirs, refused)."""


class SelectionError(ValueError):
    """An option names no operation or family, or a family of several operations."""


def qualified(names, groups, unknown_ok=False):
    """`names` (--family's values) as the 'operation/family' names of `groups` (every
    'file/family' of the suite, or of the fresh families): a qualified name as it is, a bare
    one as the one group of that name.  SelectionError for a bare name that several
    operations have (listing their qualified names) or, unless `unknown_ok` (then it is
    kept as given, for the caller to say more of it), a name that is no family."""
    out, unknown = [], []
    for name in names:
        if name in groups:
            out.append(name)
            continue
        matching = sorted(g for g in groups if g.split("/", 1)[1] == name)
        if len(matching) > 1:
            raise SelectionError(f"--family {name} is a family of {len(matching)} operations: "
                                 f"name one as {' or '.join(matching)}")
        if not matching:
            unknown.append(name)
        out += matching or [name]
    if unknown and not unknown_ok:
        raise SelectionError(", ".join(f"no such family '{n}'" for n in unknown))
    return out


def unit_direction(case):
    """Whether the case's ray (if it has one) is a unit direction as the implementation gets
    it: normalize=1 (spec/02: the ray uses D/|D|), or |D| = 1 exactly (D·D = 1 in exact
    rationals).  A case with no ray (normal_at) is one of any contract."""
    ray = case.input.get("ray") if isinstance(case.input, dict) else None
    if not isinstance(ray, dict):
        return True
    if ray.get("normalize"):
        return True
    try:
        return sum(Fraction(x) ** 2 for x in ray["direction"]) == 1
    except (KeyError, TypeError, ValueError, OverflowError):
        return False


@dataclass
class Selection:
    """The options that narrow a run: operations, families (qualified), flags, unit directions."""
    operations: list = field(default_factory=list)
    families: list = field(default_factory=list)
    flags: list = field(default_factory=list)
    unit_directions: bool = False

    @property
    def narrowed(self):
        return bool(self.operations or self.families or self.flags or self.unit_directions)

    def why_left_out(self, case):
        """None if `case` is selected, else the reason (a key of `REASONS`) of the first option
        that leaves it out."""
        if self.operations and case.operation not in self.operations:
            return "operation"
        if self.families and case.group not in self.families:
            return "family"
        if self.flags and not set(case.flags) & set(self.flags):
            return "flag"
        if self.unit_directions and not unit_direction(case):
            return "unit-directions"
        return None

    def options(self, reason):
        """The options, as typed, behind a reason."""
        given = {"operation": [f"--operation {o}" for o in self.operations],
                 "family": [f"--family {f}" for f in self.families],
                 "flag": [f"--flag {f}" for f in self.flags],
                 "unit-directions": ["--unit-directions"] if self.unit_directions else []}
        return " ".join(given[reason])

    def choose(self, suite, precision):
        """(the cases of `suite` that apply at `precision` and are selected, the LeftOut)."""
        chosen, left = [], LeftOut(self)
        for case in suite.cases.values():
            if precision not in case.results:
                continue
            reason = self.why_left_out(case)
            if reason is None:
                chosen.append(case)
            else:
                left.count[reason] = left.count.get(reason, 0) + 1
        return chosen, left


REASONS = {"operation": "of other operations", "family": "of other families",
           "flag": "without the flags asked", "unit-directions": "whose ray is not a unit direction"}
"""What each option leaves out, as the report says it."""


@dataclass
class LeftOut:
    """The cases a Selection leaves out, by reason: of the suite at the precision, or (a soak,
    `of` 'fresh cases drawn') of the cases drawn, with the families it does not draw."""
    selection: Selection
    count: dict = field(default_factory=dict)
    of: str = "cases of the suite"
    families: int = 0            # a soak: drawable families the options leave out

    @property
    def cases(self):
        return sum(self.count.values())

    def parts(self):
        """Each reason's count, with the options behind it."""
        return [f"{self.count[reason]} {REASONS[reason]} ({self.selection.options(reason)})"
                for reason in REASONS if self.count.get(reason)]

    def summary(self):
        """'N cases of the suite not graded (why)' (and a soak's families not drawn), for the
        verdict."""
        said = [f"{self.cases} {self.of} not graded ({'; '.join(self.parts())})"] if self.cases else []
        if self.families:
            said.append(f"{self.families} families not drawn ({self.selection.options('operation')})")
        return "; ".join(said)

    def as_dict(self):
        return {"cases": self.cases, "of": self.of, "families_not_drawn": self.families,
                "by_option": {reason: {"cases": n, "options": self.selection.options(reason)}
                              for reason, n in self.count.items() if n}}

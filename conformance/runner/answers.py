"""Reading an implementation's answers (spec/09, "The answer protocol").

Nothing the implementation prints can raise here: every line becomes an
answer, a malformed answer for a known case, or a protocol problem that the
report lists.
"""
import re
from dataclasses import dataclass, field

from .numbers import parse_number

NO_HIT = -1.0
_INTEGER = re.compile(r"[+-]?\d+")
SHAPES = {
    "sphere": "ID COUNT T1 T2",
    "plane": "ID T",
    "scene": "ID INDEX T [NX NY NZ]",
    "point_at": "ID X Y Z",
}


@dataclass
class Answer:
    """One parsed answer line.  kind: hits, scene, point, error or malformed."""
    kind: str
    line_number: int
    text: str
    count: int = 0
    t: tuple = ()            # hits: the count valid roots; scene: (t,) or ()
    absent: tuple = ()       # hits: the values given for the absent roots (must be NO_HIT)
    index: int = -1
    normal: tuple = None     # scene: the hit's normal, if the implementation gave one
    point: tuple = ()
    problem: str = ""        # malformed: what is wrong


@dataclass
class Answers:
    by_id: dict = field(default_factory=dict)
    duplicates: dict = field(default_factory=dict)   # id -> how many extra answers
    unknown: list = field(default_factory=list)      # (line number, text): no such case fed
    garbage: list = field(default_factory=list)      # (line number, text): no id at all
    lines: int = 0


def read(text, operations):
    """Answers from `text`, for cases id -> operation in `operations`."""
    answers = Answers()
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        answers.lines += 1
        words = stripped.split()
        case_id = words[0]
        if case_id not in operations:
            (answers.unknown if "/" in case_id else answers.garbage).append((number, stripped))
            continue
        if case_id in answers.by_id:
            answers.duplicates[case_id] = answers.duplicates.get(case_id, 0) + 1
            continue
        answers.by_id[case_id] = parse(operations[case_id], words[1:], number, stripped)
    return answers


def parse(operation, fields, number, text):
    """The answer `fields` (the words after the id) for a case of `operation`."""
    def malformed(problem):
        return Answer("malformed", number, text,
                      problem=f"{problem} (a {operation} answer is '{SHAPES[operation]}' or 'ID error')")

    if fields == ["error"]:
        return Answer("error", number, text)
    values = [parse_number(w) for w in fields]
    if None in values:
        bad = fields[values.index(None)]
        return malformed(f"'{bad}' is not a number")
    if operation == "sphere":
        if len(values) != 3:
            return malformed(f"{len(values)} fields after the id, expected 3")
        if fields[0] not in ("0", "1", "2"):
            return malformed(f"count '{fields[0]}' is not 0, 1 or 2")
        count = int(fields[0])
        return Answer("hits", number, text, count=count,
                      t=tuple(values[1:1 + count]), absent=tuple(values[1 + count:]))
    if operation == "plane":
        if len(values) != 1:
            return malformed(f"{len(values)} fields after the id, expected 1")
        t = values[0]
        if t == NO_HIT:
            return Answer("hits", number, text, count=0, absent=(t,))
        return Answer("hits", number, text, count=1, t=(t,))
    if operation == "scene":
        if len(values) not in (2, 5):
            return malformed(f"{len(values)} fields after the id, expected 2 or 5")
        if not _INTEGER.fullmatch(fields[0]):
            return malformed(f"index '{fields[0]}' is not an integer")
        index = int(fields[0])
        if index == -1:
            if values[1] != NO_HIT:
                return malformed(f"index -1 (no hit) needs t = -1, got '{fields[1]}'")
            return Answer("scene", number, text, index=-1)
        if index < 0:
            return malformed(f"index {index} is neither an object nor -1")
        normal = tuple(values[2:]) if len(values) == 5 else None
        return Answer("scene", number, text, index=index, t=(values[1],), normal=normal)
    if operation == "point_at":
        if len(values) != 3:
            return malformed(f"{len(values)} fields after the id, expected 3")
        return Answer("point", number, text, point=tuple(values))
    return malformed(f"unknown operation {operation}")

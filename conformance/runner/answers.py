"""Reading an implementation's answers (spec/09, "The answer protocol").

Nothing the implementation prints can raise here: every line becomes an
answer, a malformed answer for a known case, or a protocol problem that the
report lists.
"""
from dataclasses import dataclass, field

from ..operations import OPERATIONS, REFUSED, Answer
from .numbers import parse_number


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
    op = OPERATIONS[operation]

    def malformed(problem):
        return Answer("malformed", number, text,
                      problem=f"{problem} (a {operation} answer is 'ID {op.answer}' or 'ID error')")

    if fields[:1] == [REFUSED]:
        if fields[1:]:                  # 'ID error argument t': the refusal says nothing more
            return malformed(f"nothing may follow '{REFUSED}' (here: '{' '.join(fields[1:])}')")
        return Answer("error", number, text)
    values = [parse_number(w) for w in fields]
    if None in values:
        bad = fields[values.index(None)]
        return malformed(f"'{bad}' is not a number")
    answer = op.parse(fields, values, number, text)
    return malformed(answer) if isinstance(answer, str) else answer

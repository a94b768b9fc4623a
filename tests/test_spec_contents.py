"""The table of contents (spec/00-introduction.md) lists every chapter once, the normative
ones first, and a chapter says at its top whether it is normative.

Chapters 11 (the user's guide), 12 (the benchmark's report) and 14 (findings and history)
keep their numbers among the normative ones; the contents list them apart, under "Not
normative", and each opens with a block quote saying so.
"""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "spec"
INTRODUCTION = SPEC / "00-introduction.md"
NOT_NORMATIVE_HEADING = "### Not normative"
MARK = "> **Not normative:**"
ENTRY = re.compile(r"^\* \[(?P<title>(?P<number>\d+)\. [^\]]+)\]\((?P<file>\d\d-[a-z0-9-]+\.md)\)", re.M)


def contents():
    """(normative entries, non-normative entries) of the introduction: [(number, title, file)]."""
    text = INTRODUCTION.read_text()
    assert NOT_NORMATIVE_HEADING in text, f"spec/00: no heading {NOT_NORMATIVE_HEADING!r}"
    normative, rest = text.split(NOT_NORMATIVE_HEADING, 1)
    rest = rest.split("\n## ", 1)[0]
    return tuple([(int(m["number"]), m["title"], m["file"]) for m in ENTRY.finditer(part)]
                 for part in (normative, rest))


def chapter_files():
    return sorted(p.name for p in SPEC.glob("[0-9][0-9]-*.md") if p != INTRODUCTION)


def opening(name):
    """A chapter's first heading and the first line after it that is not blank."""
    lines = (SPEC / name).read_text().splitlines()
    return lines[0], next(line for line in lines[1:] if line.strip())


def test_every_chapter_is_listed_once_the_normative_ones_first():
    normative, others = contents()
    listed = [file for _, _, file in normative + others]
    assert sorted(listed) == chapter_files() and len(listed) == len(set(listed))
    assert [n for n, _, _ in normative] == sorted(n for n, _, _ in normative)
    assert {n for n, _, _ in others} == {11, 12, 14}


def test_each_entry_is_its_chapters_heading_and_number():
    normative, others = contents()
    for number, title, file in normative + others:
        heading, _ = opening(file)
        assert int(file[:2]) == number, (number, file)
        assert heading.startswith(f"# {title}"), (title, heading)


def test_a_chapter_says_at_its_top_whether_it_is_normative():
    normative, others = contents()
    for _, _, file in others:
        assert opening(file)[1].startswith(MARK), f"spec/{file} does not open with {MARK!r}"
    for _, _, file in normative:
        assert MARK not in (SPEC / file).read_text(), f"spec/{file} is listed as normative"

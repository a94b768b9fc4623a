"""Citations of the spec: a chapter file, one of its headings, and what in it.

The flag records (flags.py) and the runner's hints (runner/hints.py) cite the
spec with these, so that a test (tests/test_spec_citations.py) can check that
every heading cited is a heading that exists.
"""
from typing import NamedTuple


class Section(NamedTuple):
    file: str             # the chapter, "spec/05-sphere.md"
    heading: str = ""     # one of its headings as written, backticks left out ("" : the chapter)
    detail: str = ""      # a numbered item or a part within it: "decision 6", "problem 1"
    lead: str = ""        # what it is to the reader: "the cure"

    def __str__(self):
        text = self.file
        if self.heading:
            text += f", '{self.heading}'"
            if self.detail:
                text += f" ({self.detail})"
        elif self.detail:
            text += f", {self.detail}"
        return f"{self.lead}: {text}" if self.lead else text


def cite(*sections):
    """Sections as one line: '...; the cure: ...' before a lead, ', and ' otherwise."""
    text = str(sections[0])
    for section in sections[1:]:
        text += f"; {section}" if section.lead else f", and {section}"
    return text

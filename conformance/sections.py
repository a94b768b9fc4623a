"""Citations of the spec: a chapter file, one of its headings, and what in it; and the text there.

The flag records (flags.py) and the runner's hints (runner/hints.py) cite the
spec with these, so that a test (tests/test_spec_citations.py) can check that
every heading cited is a heading that exists.  The chapters travel with the
checker (the wheel and the zipapp carry them as scenery/spec/), so that
`scenery spec CHAPTER HEADING` prints a cited section where the repository is
not at hand.
"""
import re
from importlib.resources import files
from pathlib import Path
from typing import NamedTuple

HEADING = re.compile(r"^(#{1,6}) +(.+?) *#*$")
FENCE = re.compile(r"^(```|~~~)")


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


def spec_dir():
    """The chapters: the package's copy where installed, the repository's spec/ in a clone."""
    carried = files(__package__) / "spec"
    return carried if carried.is_dir() else Path(__file__).resolve().parent.parent / "spec"


def chapters():
    """{file name: file} of the spec's numbered chapters, in order."""
    found = [f for f in spec_dir().iterdir() if re.fullmatch(r"\d\d-.+\.md", f.name)]
    return {f.name: f for f in sorted(found, key=lambda f: f.name)}


def chapter(ref):
    """The chapter file a citation names ('spec/05-sphere.md', '05-sphere', 'spec/05', '5',
    'sphere', or a prefix of one chapter's name alone: 'sph'), or None (a name that is not
    the numbered chapter's, '05-plane', names none; so does a prefix of several)."""
    found = chapter_candidates(ref)
    return found[0] if len(found) == 1 else None


def chapter_candidates(ref):
    """The chapter files `ref` may name: one, by its number (with its own name, if any) or
    its name; else every chapter whose name `ref` begins (case aside; none, one or several)."""
    named = re.fullmatch(r"(?:spec/)?(\d+)(-[a-z0-9-]+)?(?:\.md)?", ref)
    if named:
        for name, path in chapters().items():
            if int(name[:2]) == int(named.group(1)):
                return [path] if named.group(2) in (None, name[2:-3]) else []
        return []
    word = ref.casefold().removesuffix(".md")
    by_name = {name[3:-3]: path for name, path in chapters().items()}
    if word in by_name:
        return [by_name[word]]
    return [path for name, path in by_name.items() if word and name.startswith(word)]


DECISIONS = "08-decisions.md"
DECISION = re.compile(r"decisions? +(\d+)", re.IGNORECASE)
"""How a citation names one of chapter 8's numbered decisions: 'decision 10'."""


def decision_number(text):
    """N of 'decision N' (any case), or None."""
    named = DECISION.fullmatch(" ".join(text.split()))
    return int(named.group(1)) if named else None


def decision_text(text, number):
    """Decision `number` of chapter 8's `text` — the list item that carries the anchor
    `<a id="decision-N"></a>`, down to the next item or heading — as a terminal shows it
    (readable); None if there is no such decision."""
    lines = text.splitlines()
    anchor = f'<a id="decision-{number}"></a>'
    start = next((i for i, line in enumerate(lines) if anchor in line), None)
    if start is None:
        return None
    end = next((i for i in range(start + 1, len(lines))
                if re.match(r"\d+\. |#", lines[i])), len(lines))
    return readable("\n".join(lines[start:end]).rstrip() + "\n")


def plain(text):
    """A heading or a citation as a reader sees it: no backticks, no $, one space."""
    return " ".join(text.replace("`", "").replace("$", "").split())


def headings(text):
    """[(line number, level, heading)] of a Markdown text, outside code blocks."""
    out, fenced = [], False
    for i, line in enumerate(text.splitlines()):
        if FENCE.match(line):
            fenced = not fenced
        elif not fenced and (m := HEADING.match(line)):
            out.append((i, len(m.group(1)), m.group(2)))
    return out


LINK = re.compile(r"\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\((?:\d\d-[a-z0-9-]+\.md)?(?:#[^()\s]*)?\)")
"""A link from one chapter to another or to a heading ([chapter 5](05-sphere.md),
[decision 10](08-decisions.md#decision-10)): its text is what a terminal shows."""
ANCHOR = re.compile(r"""<a id="[^"]*"></a>""")


def readable(text):
    """A chapter's Markdown for a terminal: the links between chapters as their text, the
    decisions' explicit anchors dropped."""
    return ANCHOR.sub("", LINK.sub(r"\1", text))


def section_text(text, heading):
    """The section of a chapter under `heading` (compared as plain text, case aside), down to
    the next heading of its level or above, as a terminal shows it (readable); None if the
    chapter has no such heading."""
    lines, found = text.splitlines(), headings(text)
    for j, (start, level, title) in enumerate(found):
        if plain(title).casefold() == plain(heading).casefold():
            end = next((i for i, lv, _ in found[j + 1:] if lv <= level), len(lines))
            return readable("\n".join(lines[start:end]).rstrip() + "\n")
    return None

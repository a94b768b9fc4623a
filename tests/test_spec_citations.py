"""Every spec section cited is a heading that exists.

Cited by the flag records (conformance/flags.py) and the runner's hints
(conformance/runner/hints.py) as Sections; by README.md, the chapters and
the code's comments and docstrings as
links (`[..](05-sphere.md#the-normal)`) or as text: `spec/07-scene.md,
'The closest hit'`, `spec/05, "The normal"`, `chapter 9 ("The answer
protocol")`.  A bold paragraph lead is not a heading: cite the heading above it.

And every link leads somewhere (a file, and a heading or an explicit anchor in it), and in
the spec's prose every "chapter N", "decision N", "spec/NN" and cited section is a link, so
that a reader on GitHub can follow it (linkify.py, outside the repository, makes them so).
"""
import re
from pathlib import Path

import pytest

from conformance.flags import FLAGS
from conformance.runner.hints import TABLE
from conformance.sections import FENCE, chapter, chapters, plain
from conformance.sections import headings as heading_lines

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "spec"


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = heading.replace("`", "").strip().lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def headings(path):
    """The headings of a Markdown file, outside code blocks."""
    return [heading for _, _, heading in heading_lines(path.read_text())]


EXPLICIT_ANCHOR = re.compile(r"""<a (?:id|name)=["']([^"']+)["']""")


def anchors(path):
    """The anchors a link into a Markdown file may name: its headings' slugs, a repeated
    one suffixed -1, -2 as GitHub does, and explicit anchors (`<a id="decision-1"></a>`,
    spec/08-decisions.md's numbered decisions, which are list items, not headings)."""
    found, seen = set(), {}
    for heading in headings(path):
        base = slug(heading)
        found.add(base if base not in seen else f"{base}-{seen[base]}")
        seen[base] = seen.get(base, 0) + 1
    return found | set(EXPLICIT_ANCHOR.findall(prose(path)))


def cited_heading(path, text_after_quote, close):
    """The heading of `path` the citation starting at `text_after_quote` names, or None.

    A heading may hold the quote character itself ('The lab's quadratic'),
    so the citation is the longest heading followed by the closing quote."""
    names = sorted((plain(h) for h in headings(path)), key=len, reverse=True)
    text = plain(text_after_quote)
    return next((h for h in names if text.startswith(h + close)), None)


QUOTES = {"'": "'", '"': '"', "“": "”", "‘": "’"}
TEXT_CITATION = re.compile(
    r"(?P<ref>spec/\d{2}(?:-[a-z0-9-]+\.md)?|\b\d{2}-[a-z0-9-]+\.md|\b(?i:chapter) \d+)"
    r"(?:[,:]\s+|[^()]{0,80}?\()(?P<quote>['\"“‘])")
LINK = re.compile(r"\]\((?:\.\./|\./)?(?:spec/)?(?P<file>\d{2}-[a-z0-9-]+\.md)(?:#(?P<anchor>[^)\s]+))?\)")


def citations_in(text):
    """(chapter path or None, what is cited, the problem or '') for each citation in `text`."""
    for m in TEXT_CITATION.finditer(text):
        path = chapter(re.sub(r"(?i)^chapter ", "", m.group("ref")))
        rest = text[m.end():m.end() + 200]
        close = QUOTES[m.group("quote")]
        shown = rest.split(close)[0][:80]
        if path is None:
            yield m.group("ref"), shown, "no such chapter"
        elif cited_heading(path, rest, close) is None:
            yield f"{path.relative_to(ROOT)}", shown, "not a heading"
    for m in LINK.finditer(text):
        path = SPEC / m.group("file")
        if not path.exists():
            yield m.group("file"), "", "no such chapter"
        elif m.group("anchor") and m.group("anchor") not in anchors(path):
            yield f"spec/{m.group('file')}", "#" + m.group("anchor"), "no heading with this anchor"


def prose(path):
    """A Markdown file without its code blocks (code quotes strings, not sections)."""
    lines, fenced = [], False
    for line in path.read_text().splitlines():
        if FENCE.match(line):
            fenced = not fenced
        elif not fenced:
            lines.append(line)
    return "\n".join(lines)


def record_sections():
    """(who cites, Section) for every flag record and hint."""
    for flag in FLAGS.values():
        yield f"flag {flag.name}", flag.section
    for hint in TABLE:
        for section in hint.sections:
            yield f"hint {hint.key}", section


def test_headings_are_found():
    """The test can fail: it finds the headings it checks against."""
    assert "The lab's quadratic" in headings(SPEC / "05-sphere.md")
    assert slug("What `t` measures") == "what-t-measures"
    assert list(citations_in("spec/07-scene.md, 'The first added wins'"))   # no such heading
    assert list(citations_in("spec/14-findings.md, 'Tolerances'"))          # another chapter's
    assert list(citations_in("Chapter 11,\n  'No such heading'"))             # wrapped, capital
    assert not list(citations_in("spec/05-sphere.md, 'The lab's quadratic'"))


@pytest.mark.parametrize("who,section", list(record_sections()), ids=lambda x: str(x)[:60])
def test_records_cite_headings_that_exist(who, section):
    path = ROOT / section.file
    assert path.is_file(), f"{who}: no chapter {section.file}"
    if section.heading:
        assert plain(section.heading) in {plain(h) for h in headings(path)}, \
            f"{who}: {section} is not a heading"


def test_hint_texts_cite_headings_that_exist():
    bad = [(hint.key, *c) for hint in TABLE for c in citations_in(hint.text)]
    assert not bad, bad


def markdown_files():
    """README.md, the chapters and every other Markdown file of the project (clients' READMEs...)."""
    others = [p for p in sorted(ROOT.rglob("*.md")) if SPEC not in p.parents
              and not set(p.relative_to(ROOT).parts) & {".venv", "build", "target", ".pytest_cache"}]
    return [*others, *chapters().values()]


@pytest.mark.parametrize("path", markdown_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_prose_cites_headings_that_exist(path):
    bad = list(citations_in(prose(path)))
    assert not bad, bad


def source_files():
    """The project's code (not the virtual environment, build output or this file)."""
    for path in sorted(ROOT.rglob("*")):
        parts = set(path.relative_to(ROOT).parts)
        if (path.suffix in (".py", ".rs", ".cc", ".h") and not parts & {".venv", "build", "target"}
                and path != Path(__file__).resolve()):
            yield path


def uncommented(text):
    """Source text with each line's comment marker dropped, so that a citation
    wrapped over two comment lines reads as one."""
    return re.sub(r"^[ \t]*(?://[!/]?|#|\*)[ \t]?", "", text, flags=re.M)


def test_code_cites_headings_that_exist():
    bad = [(str(path.relative_to(ROOT)), *c) for path in source_files()
           for c in citations_in(uncommented(path.read_text()))]
    assert not bad, bad


README_CITATION = re.compile(r"README(?:\.md)?, (?P<quote>['\"“‘])")


def readme_citations(text):
    """(what is cited, whether it is a heading of README.md) for each `README.md, "Heading"`
    in `text`."""
    names = sorted((plain(h) for h in headings(ROOT / "README.md")), key=len, reverse=True)
    for m in README_CITATION.finditer(text):
        rest = plain(text[m.end():m.end() + 200])
        cited = next((h for h in names if rest.startswith(h + QUOTES[m.group("quote")])), None)
        yield rest.split(QUOTES[m.group("quote")])[0][:80], cited is not None


def test_readme_citations_name_headings_that_exist():
    """pyproject.toml, the Makefile and the code cite README.md's headings by name."""
    assert [ok for _, ok in readme_citations('README.md, "No such heading"')] == [False]
    assert [ok for _, ok in readme_citations('README.md, "Every target"')] == [True]
    paths = [ROOT / "pyproject.toml", ROOT / "Makefile", *source_files()]
    bad = [(str(path.relative_to(ROOT)), cited) for path in paths
           for cited, ok in readme_citations(uncommented(path.read_text())) if not ok]
    assert not bad, bad


# -- links: every mention of a chapter, a decision or a section in the spec is one ---------

MARKDOWN_LINK = re.compile(r"!?\[(?P<text>(?:[^\[\]]|\[[^\[\]]*\])*)\]\((?P<target>[^()\s]*)\)")
INLINE_CODE = re.compile(r"(`+)(?:(?!\1).)+?\1", re.S)
MENTION = re.compile(r"\b(?:[Cc]hapters?|[Dd]ecisions?)\s+\d+|(?<![\w/.\[(-])spec/\d\d\b")
HEADING_LINE = re.compile(r"^#{1,6} ")
GENERATED = re.compile(r"^<!--(?!\s*end of)[^\n]*-->\n.*?^<!-- end of[^\n]*-->", re.M | re.S)
"""A command's output pasted between `<!-- X: command -->` and `<!-- end of X -->` (spec/14's
mutants table, which a test compares with the command's): not linked."""
OTHER_BOOK = re.compile(r"(?:Gems|pbrt(?:-v4)?)[,'’s]*\s*$")
"""Words before "chapter N" that make it another book's (Ray Tracing Gems, chapter 7)."""


def broken_links(path):
    """(target, problem) for each relative link of a Markdown file that leads nowhere: no
    such file, or no heading or explicit anchor of that name in it."""
    for m in MARKDOWN_LINK.finditer(prose(path)):
        target = m.group("target")
        if re.match(r"[a-z]+:", target):
            continue                                    # https:, mailto: — not ours to check
        file, _, anchor = target.partition("#")
        linked = (path.parent / file).resolve() if file else path
        if not linked.exists():
            yield target, "no such file"
        elif anchor and (linked.suffix != ".md" or anchor not in anchors(linked)):
            yield target, "no heading or anchor of this name"


def unlinked_mentions(path):
    """What in a chapter's prose names a chapter, a decision or a section without being a
    link: "chapter 5", "decision 10", "spec/05", "chapter 13 ("One rounding")", or a quoted
    heading of the chapter's own."""
    text = GENERATED.sub("GENERATED", prose(path))
    lines = [line for line in text.splitlines() if not HEADING_LINE.match(line)]
    text = MARKDOWN_LINK.sub("LINK", INLINE_CODE.sub("CODE", "\n".join(lines)))
    for m in MENTION.finditer(text):
        if not (m.group(0)[0] in "Cc" and OTHER_BOOK.search(text[max(0, m.start() - 40):m.start()])):
            yield " ".join(m.group(0).split())
    for m in TEXT_CITATION.finditer(text):
        yield " ".join(text[m.start():m.end() + 40].split())
    own = {plain(h) for h in headings(path)}
    for m in re.finditer(r"[\"“]([^\"“”\n]+(?:\n[^\"“”\n]+)?)[\"”]", text):
        if plain(m.group(1)) in own:
            yield m.group(0)


def test_the_link_checks_can_fail(tmp_path):
    page = tmp_path / "01-a.md"
    page.write_text('# 1. A\n\n## The part\n\n<a id="item-1"></a>\n\n[x](#the-part) [y](#item-1) '
                    '[z](#no-part) [w](02-none.md) [v](https://example.org/#whatever)\n\n'
                    'See chapter 5, decision 10 and "The part"; [chapter 1](01-a.md) is a link, '
                    '`chapter 2` code, and Ray Tracing Gems, chapter 7, another book.\n')
    assert list(broken_links(page)) == [("#no-part", "no heading or anchor of this name"),
                                        ("02-none.md", "no such file")]
    assert list(unlinked_mentions(page)) == ["chapter 5", "decision 10", '"The part"']
    page.write_text("# 1. A\n\n<!-- table: a command -->\n| chapter 5 |\n<!-- end of table -->\n"
                    "and chapter 6\n")
    assert list(unlinked_mentions(page)) == ["chapter 6"]
    assert list(unlinked_mentions(SPEC / "08-decisions.md")) == []


@pytest.mark.parametrize("path", markdown_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_link_leads_to_a_file_and_a_heading_that_exist(path):
    assert list(broken_links(path)) == []


@pytest.mark.parametrize("path", list(chapters().values()), ids=lambda p: p.name)
def test_every_chapter_decision_and_section_the_spec_names_is_a_link(path):
    """Nothing on GitHub is clickable unless it is a link: each "chapter N", "decision N",
    "spec/NN" and cited section of the spec's prose is one (the decisions, list items of
    spec/08-decisions.md, carry explicit anchors, `<a id="decision-N"></a>`)."""
    assert list(unlinked_mentions(path)) == []

"""Every formula in the spec and the README is in a form GitHub renders.

GitHub runs Markdown's backslash escapes over a plain `$…$` before MathJax
sees it, so `\\,` `\\{` `\\}` `\\!` `\\;` lose their backslash, and a `$…$`
with a space inside either dollar is not math at all (github/markup issues
1547, 1577, 1746).  Its documented safe forms are inline $`…`$ and
```` ```math ```` blocks; this test allows no other math: every `$` outside
code and outside those two forms fails, with the reason GitHub would
mangle it.
"""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
FILES = sorted((ROOT / "spec").rglob("*.md")) + [ROOT / "README.md"]

FENCE = re.compile(r"^[ \t]*(`{3,}|~{3,})(.*)$")
SAFE_INLINE = re.compile(r"\$`[^`\n]+`\$")
CODE_SPAN = re.compile(r"(`+)(?:.|\n)*?(?<!`)\1(?!`)")
DISPLAY = re.compile(r"\$\$(?:.|\n)*?\$\$")
INLINE = re.compile(r"\$(?:[^$\n]|\n(?![ \t]*\n))*?\$")
BACKSLASH_PUNCT = re.compile(r"\\[!-/:-@\[-`{-~]")


def _reason(span):
    if span.startswith("$$"):
        return "display math outside a ```math block"
    body = span[1:-1]
    if BACKSLASH_PUNCT.search(body):
        return f"GitHub strips the backslash of {BACKSLASH_PUNCT.search(body).group(0)!r}"
    if body != body.strip():
        return "a space inside the dollars: GitHub does not take it for math"
    return "plain $…$ math (write $`…`$)"


def _prose_problems(text, first_line):
    """Problems in a stretch of Markdown outside fenced blocks."""
    problems = []

    def line_of(offset):
        return first_line + text.count("\n", 0, offset)

    # A pipe splits a table cell even inside a code span, so inside $`…`$ too.
    for m in SAFE_INLINE.finditer(text):
        start = text.rfind("\n", 0, m.start()) + 1
        if text[start:start + 1] == "|" and re.search(r"(?<!\\)\|", m.group(0)):
            problems.append((line_of(m.start()), m.group(0), "a '|' inside math splits the table cell"))
    blank = lambda m: re.sub(r"[^\n]", " ", m.group(0))   # keep offsets and line numbers
    rest = CODE_SPAN.sub(blank, SAFE_INLINE.sub(blank, text))
    for pattern in (DISPLAY, INLINE):
        for m in pattern.finditer(rest):
            problems.append((line_of(m.start()), m.group(0), _reason(m.group(0))))
            rest = rest[:m.start()] + blank(m) + rest[m.end():]
    for m in re.finditer(r"\$", rest):
        problems.append((line_of(m.start()), "$", "a lone '$' outside code"))
    return problems


def math_problems(markdown):
    """[(line, snippet, why)] for every construct GitHub would not render as math."""
    problems, prose, prose_start, fence = [], [], 1, None
    for number, line in enumerate(markdown.split("\n"), 1):
        m = FENCE.match(line)
        if fence is None:
            if m:
                problems += _prose_problems("\n".join(prose), prose_start)
                fence, prose = m.group(1), []   # ```math and code alike: no prose inside
            else:
                if not prose:
                    prose_start = number
                prose.append(line)
        elif m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence) and not m.group(2).strip():
            fence = None
            prose_start = number + 1
    if fence is not None:
        problems.append((number, fence, "a fenced block that is never closed"))
    return problems + _prose_problems("\n".join(prose), prose_start)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_formula_renders_on_github(path):
    problems = math_problems(path.read_text())
    assert not problems, "\n".join(f"{path.relative_to(ROOT)}:{n}: {why}: {snippet!r}"
                                   for n, snippet, why in problems)


@pytest.mark.parametrize("bad, why", [
    (r"the sum $a\,b$ here", "backslash"),
    (r"a set $\{x\}$", "backslash"),
    (r"tight $a\!b$ and wide $a\;b$", "backslash"),
    (r"at $\mathbf X = $ `point_at(T)`", "space"),
    (r"at $ x$", "space"),
    (r"plain $x^2$", "plain"),
    ("display\n\n$$x = 1$$\n", "display"),
    ("$$\nx = 1\n$$", "display"),
    ("costs $5 a line", "lone"),
    ("| cell $`|x|`$ | b |", "table cell"),
    ("```math\nx\n", "never closed"),
])
def test_the_check_catches_what_github_mangles(bad, why):
    problems = math_problems(bad)
    assert problems and any(why in reason for _, _, reason in problems), problems


@pytest.mark.parametrize("good", [
    r"inline $`a\,b + \{x\}`$ math",
    "```math\n\\kappa = \\sum_i |x_i| \\, .\n```",
    "a shell prompt in code: `$ make` and `$(VENV)`",
    "```sh\n$ make VENV=.venv   # costs $5\n```",
    "| cell $`\\lvert x \\rvert`$ | b |",
    "````text\n```\n$x$\n````",
])
def test_the_check_passes_the_safe_forms(good):
    assert math_problems(good) == []

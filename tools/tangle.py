"""Tangle the literate spec into the reference package.

Why a script and not a tool: entangled-cli, the maintained literate tool we
looked at, declares Python >= 3.13 and this project runs on 3.11; noweb-style
tools outside PyPI cannot be installed here.  What we need is small: ordered
code blocks, named fragments, and a drift check.  This file is that, and
nothing else.

The syntax lives in ordinary fenced blocks, so GitHub still renders the spec:

    ```python file=reference/sphere.py
    def f():
        # <<Compute the discriminant>>
    ```

    ```python fragment="Compute the discriminant"
    disc = ...
    ```

* ``file=PATH`` blocks are appended to PATH in reading order (chapters sorted
  by name, blocks top to bottom).
* ``fragment="NAME"`` blocks define a named piece; a line whose only content is
  ``# <<NAME>>`` is replaced by that piece, indented like the line.  Several
  blocks with the same name are concatenated, as in noweb.  A fragment
  belongs to the whole spec: any chapter's blocks, for any file, may use it.
* Blocks with neither attribute are illustration and are not tangled.
* Blank lines where blocks meet are evened out as PEP 8 has them: at most
  two before a top-level line, at most one before an indented one.

``python -m tools.tangle`` writes the files (atomically, conformance/files.py); ``--check`` writes nothing and
exits 1, listing the files, if any committed file differs from what the spec
says it should be.
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from conformance.files import write_atomically

ROOT = Path(__file__).resolve().parent.parent
FENCE = re.compile(r"^```python(?P<attrs>[^\n`]*)\n(?P<body>.*?)^```\s*$", re.M | re.S)
FILE_ATTR = re.compile(r'\bfile=(?P<path>\S+)')
FRAGMENT_ATTR = re.compile(r'\bfragment="(?P<name>[^"]+)"')
REFERENCE = re.compile(r"^(?P<indent>[ \t]*)# <<(?P<name>[^>]+)>>[ \t]*$", re.M)
# A run of blank lines, and the indentation of the line that follows it.
BLANK_RUN = re.compile(r"\n(?:[ \t]*\n){2,}(?=(?P<indent>[ \t]*))")


class TangleError(Exception):
    """The spec's blocks do not form a consistent program."""


def read_blocks(spec_dir: Path):
    """Yield (chapter, attrs, body) for every python block, in reading order."""
    for chapter in sorted(spec_dir.glob("*.md")):
        text = chapter.read_text(encoding="utf-8")
        for m in FENCE.finditer(text):
            yield chapter, m.group("attrs"), m.group("body")


def tangle(spec_dir: Path) -> dict[str, str]:
    """Return {relative path: file text} as the spec defines them."""
    files: dict[str, list[str]] = {}
    sources: dict[str, list[str]] = {}
    fragments: dict[str, list[str]] = {}
    for chapter, attrs, body in read_blocks(spec_dir):
        file_m, frag_m = FILE_ATTR.search(attrs), FRAGMENT_ATTR.search(attrs)
        if file_m and frag_m:
            raise TangleError(f"{chapter.name}: a block is a file or a fragment, not both")
        if file_m:
            path = file_m.group("path")
            files.setdefault(path, []).append(body)
            if chapter.name not in sources.setdefault(path, []):
                sources[path].append(chapter.name)
        elif frag_m:
            fragments.setdefault(frag_m.group("name"), []).append(body)

    used: set[str] = set()

    def expand(text: str, stack: tuple[str, ...]) -> str:
        def substitute(m: re.Match) -> str:
            name = m.group("name")
            if name not in fragments:
                raise TangleError(f"fragment <<{name}>> is used but never defined")
            if name in stack:
                raise TangleError(f"fragment <<{name}>> refers to itself")
            used.add(name)
            body = expand("".join(fragments[name]), stack + (name,)).rstrip("\n")
            indent = m.group("indent")
            lines = [f"{indent}# <<{name}>>"]
            lines += [indent + line if line.strip() else "" for line in body.split("\n")]
            return "\n".join(lines)
        return REFERENCE.sub(substitute, text)

    out = {}
    for path, bodies in files.items():
        header = (f"# Tangled from spec/{', spec/'.join(sources[path])} by tools/tangle.py."
                  " Do not edit: edit the spec and run `make tangle`.\n")
        out[path] = header + even_blank_lines(expand("\n".join(bodies), ()))
    unused = set(fragments) - used
    if unused:
        raise TangleError(f"fragments defined but never used: {sorted(unused)}")
    return out


def even_blank_lines(text: str) -> str:
    """Blocks end and begin with blank lines of their own; where two meet, keep
    PEP 8's count: two blank lines before a top-level line, one inside a body."""
    return BLANK_RUN.sub(lambda m: "\n\n" if m.group("indent") else "\n\n\n", text)


def drift(spec_dir: Path, root: Path) -> list[str]:
    """Paths whose committed text differs from the tangled text."""
    return [path for path, text in sorted(tangle(spec_dir).items())
            if not (root / path).exists()
            or (root / path).read_text(encoding="utf-8") != text]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog="See the module docstring for the block syntax.")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if any tangled file is out of date")
    parser.add_argument("--spec", type=Path, default=ROOT / "spec", help="the spec's folder")
    parser.add_argument("--root", type=Path, default=ROOT, help="where tangled paths are rooted")
    args = parser.parse_args(argv)
    try:
        if args.check:
            stale = drift(args.spec, args.root)
            for path in stale:
                print(f"out of date: {path} (edit spec/, then run `make tangle`)", file=sys.stderr)
            if not stale:
                print(f"checked {len(tangle(args.spec))} tangled files: each is what spec/ says")
            return 1 if stale else 0
        files = tangle(args.spec)
        written = 0
        for path, text in files.items():
            target = args.root / path
            if not target.exists() or target.read_text(encoding="utf-8") != text:
                write_atomically(target, text)
                print(f"tangled {path}")
                written += 1
        print(f"{len(files)} tangled files, {written} rewritten")
        return 0
    except TangleError as e:
        print(f"tangle: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

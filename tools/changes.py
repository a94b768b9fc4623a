"""The CHANGELOG's id lists: which case ids a new suite adds, changes and removes.

    python -m tools.changes [--since OLD] [--vectors NEW]

OLD and NEW are vector directories or vectors archives (make dist's
scenery-vectors-V.tar.gz); without --since every case counts as added, as in
the first release.  A case is changed when anything a grader reads differs:
its JSON record (inputs, expected values, outcomes, flags) or its flat line.
The output is the Markdown that goes under the new version's heading in
CHANGELOG.md, ids grouped by family with consecutive serials as ranges; the
reasons are the maintainer's to write beside it.
"""
import argparse
import json
import sys
import tarfile
import tempfile
from collections import defaultdict
from pathlib import Path

from conformance.suite import DEFAULT_DIR, load


def open_suite(source, scratch):
    """The Suite in `source`: a directory, or an archive unpacked under `scratch`."""
    source = Path(source)
    if source.is_file():
        with tarfile.open(source) as tar:
            tar.extractall(scratch, filter="data")
        (vectors,) = Path(scratch).glob("*/vectors")
        source = vectors
    return load(source)


def record(case):
    """What a grader reads of a case, as one comparable string."""
    return json.dumps([case.input, case.expected, case.results, sorted(case.flags), case.line],
                      sort_keys=True)


def compare(old, new):
    """{'added'|'changed'|'removed': [ids]} from Suite `old` to Suite `new`."""
    before = {} if old is None else {i: record(c) for i, c in old.cases.items()}
    after = {i: record(c) for i, c in new.cases.items()}
    return {"added": [i for i in after if i not in before],
            "changed": [i for i in after if i in before and before[i] != after[i]],
            "removed": [i for i in before if i not in after]}


def ranges(ids):
    """'fam/0001-0012, fam/0020' for ids that end in a serial; others as they are."""
    by_family = defaultdict(list)
    for i in ids:
        family, _, serial = i.rpartition("/")
        by_family[family].append(serial)
    out = []
    for family, serials in by_family.items():
        if not all(s.isdigit() for s in serials):
            out += [f"{family}/{s}" for s in serials]
            continue
        numbers = sorted(int(s) for s in serials)
        width = len(serials[0])
        start = prev = numbers[0]
        for n in numbers[1:] + [None]:
            if n is not None and n == prev + 1:
                prev = n
                continue
            span = f"{start:0{width}d}" + (f"-{prev:0{width}d}" if prev != start else "")
            out.append(f"{family}/{span}")
            if n is not None:
                start = prev = n
    return out


def markdown(changes, new):
    lines = [f"vectors sha256 `{new.digest}`, {len(new.cases):,} cases, "
             f"generator {new.generator_version}", ""]
    for kind in ("added", "changed", "removed"):
        ids = changes[kind]
        lines.append(f"**{kind.capitalize()}** ({len(ids):,} ids)" + (":" if ids else ": none."))
        by_group = defaultdict(list)
        for i in ids:
            by_group[i.rpartition("/")[0]].append(i)
        for group, members in by_group.items():
            lines.append(f"- `{group}` ({len(members):,}): " + ", ".join(
                f"`{r.rpartition('/')[2]}`" for r in ranges(members)))
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--since", metavar="OLD", help="the previous release's vectors (directory or archive)")
    parser.add_argument("--vectors", metavar="NEW", default=DEFAULT_DIR, help="the new vectors (default: the committed ones)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as old_dir, tempfile.TemporaryDirectory() as new_dir:
        old = open_suite(args.since, old_dir) if args.since else None
        new = open_suite(args.vectors, new_dir)
        sys.stdout.write(markdown(compare(old, new), new))
    return 0


if __name__ == "__main__":
    sys.exit(main())

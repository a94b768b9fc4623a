"""Writing the vector files: deterministic bytes, all files replaced together.

Each JSON file is a header and one case per line, so a regenerated file
diffs case by case.  Keys keep a fixed order (the order the cases are built
in) and floats are Python's repr, so the same inputs give the same bytes on
any machine.  Every file is first written in full to a temporary file in the
target directory; only when all are written are they renamed over the old
ones (os.replace, atomic per file), with SIGINT and SIGTERM held back for
those few renames, so an interrupted run leaves the old set intact.
"""
import json
import os
import signal
import tempfile
from pathlib import Path

from .. import __version__ as SUITE_VERSION
from ..suite import FORMAT, VERSIONS_LINE
from . import FORMAT_VERSION, GENERATOR_VERSION
from .flat import BINARY64_ONLY, HEADER, line
from .trees import decimal_tree, hex_tree

HEADER_KEYS = ("format", "format_version", "suite_version", "generator_version", "operation",
               "tolerance_model", "families", "flags", "number_of_cases")


def case_document(case):
    """The case as written: decimal trees, then their hex mirrors beside them."""
    out = {}
    for key in ("id", "family", "flags", "comment", "operation"):
        if key in case:
            out[key] = case[key]
    out["input"] = decimal_tree(case["input"])
    out["input_hex"] = hex_tree(case["input"])
    out["expected"] = decimal_tree(case["expected"])
    out["expected_hex"] = hex_tree(case["expected"])
    out["results"] = case["results"]
    return out


def _dumps(value):
    return json.dumps(value, ensure_ascii=False, allow_nan=False)


def json_text(operation, header, cases):
    """The file's text: the header keys one per line, then the cases one per line."""
    head = {"format": FORMAT, "format_version": FORMAT_VERSION, "suite_version": SUITE_VERSION,
            "generator_version": GENERATOR_VERSION, "operation": operation,
            **header, "number_of_cases": len(cases)}
    parts = [f"{_dumps(k)}: {_dumps(head[k])}" for k in HEADER_KEYS]
    body = ",\n".join(_dumps(case_document(c)) for c in cases)
    return "{" + ",\n".join(parts) + ',\n"cases": [\n' + body + "\n]}\n"


def flat_text(files):
    """cases.txt: every case of every file, in file order — first those graded at both
    precisions, then the marker line, then those graded at binary64 alone."""
    lines = [HEADER,
             VERSIONS_LINE.format(suite=SUITE_VERSION, generator=GENERATOR_VERSION),
             "# one case per line: OPERATION ID NORMALIZE Px Py Pz Dx Dy Dz ..., numbers as hex "
             "floats, NORMALIZE and counts decimal (normal_at: OPERATION ID KIND ..., no ray)",
             "# the layout of each operation's line, and the answer protocol: spec/09-conformance.md",
             "# every case up to the line '# binary64 only' applies at binary32 and at binary64"]
    wide = []
    for operation, cases in files:
        for case in cases:
            text = line(case.get("operation", operation), case)
            (lines if "binary32" in case["results"] else wide).append(text)
    lines.append(f"{BINARY64_ONLY}: every case below has an input that is not a binary32 "
                 "number; a binary32 implementation skips them")
    return "\n".join(lines + wide) + "\n"


def write_all(texts):
    """Write {path: text}: all files or, if interrupted, none of them."""
    temps = []
    try:
        for path, text in texts.items():
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
            temps.append((tmp, path))
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
        held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            for tmp, final in temps:
                os.chmod(tmp, 0o644)
                os.replace(tmp, final)
            temps = []
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
    finally:
        for tmp, _ in temps:
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass

"""python -m conformance.generator: write the committed conformance vectors.

  python -m conformance.generator            regenerate conformance/vectors/ (atomically)
  python -m conformance.generator --check    regenerate in memory; exit 1 if a file differs

Fresh cases, for other implementations, are the runner's: `python -m conformance
generate` writes a fresh suite, `python -m conformance run --soak N` streams them
to an implementation (spec/11, "Fresh cases and soaking").
"""
import argparse
import json
import sys
from pathlib import Path

from ..operations import OPERATIONS
from ..progress import progress
from . import catalog
from .build import build, families, specs
from .schema import schema
from .writer import flat_text, json_text, write_all

VECTORS = Path(__file__).resolve().parent.parent / "vectors"
SCHEMA = Path(__file__).resolve().parent.parent / "schema"


def texts(show_progress=True):
    """{file name: text} for the whole suite."""
    total = sum(1 for op in OPERATIONS for _ in specs(op))
    files, out = [], {}
    with progress(total, "vectors", "case", enabled=show_progress) as bar:
        for operation in OPERATIONS.values():
            cases = build(operation.name, bar)
            header = catalog.header(families(operation.name), cases)
            out[operation.file] = json_text(operation.name, header, cases)
            files.append((operation.name, cases))
    out["cases.txt"] = flat_text(files)
    return out


def schema_text():
    return json.dumps(schema(), indent=1) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m conformance.generator",
        description="Write scenery's conformance vectors (exact expected values, derived "
                    "tolerances) to conformance/vectors/, byte for byte the same on every run.",
        epilog="Fresh cases for an implementation: python -m conformance generate --help, "
               "python -m conformance run --soak N (spec/11, 'Fresh cases and soaking').")
    parser.add_argument("--out", type=Path, default=VECTORS,
                        help="directory to write the vectors to (default: %(default)s)")
    parser.add_argument("--schema-out", type=Path, default=SCHEMA,
                        help="directory to write vectors.schema.json to (default: %(default)s)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if any file in --out differs from a fresh generation")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    generated = {args.out / name: text for name, text in texts(show_progress=not args.quiet).items()}
    generated[args.schema_out / "vectors.schema.json"] = schema_text()
    if args.check:
        stale = [path for path, text in generated.items()
                 if not path.is_file() or path.read_text() != text]
        for path in stale:
            print(f"{path} differs from a fresh generation (run `make vectors`)")
        if not stale:
            flat = generated[args.out / "cases.txt"].splitlines()
            cases = sum(1 for line in flat if not line.startswith("#"))
            print(f"checked {len(generated)} files, {cases} cases: byte-identical to a fresh "
                  f"generation ({args.out}, {args.schema_out})")
        return 1 if stale else 0
    write_all(generated)
    print(f"wrote {len(generated)} files: {args.out}, {args.schema_out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

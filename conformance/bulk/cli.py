"""scenery bulk export|grade: fresh cases as .npy files for compiled and GPU kernels, and their
answers graded (spec/09, "Bulk files").

The runner's command line (conformance/runner/cli.py) adds these as its `bulk` command;
this module imports numpy only when a bulk command runs, so that the rest of scenery
stays standard library only and a missing numpy is one line saying what to install.

Two functions are the seams the bulk checker's other parts plug into: `draw` (the
cases of an export) and `grade` (an answers directory's report).
"""
import argparse
import sys
from pathlib import Path

from ..generator import fresh
from ..precision import NAMES as PRECISIONS

from ..runner.session import KEPT
from . import INSTALL


def add_parser(commands, prog, wanted, seed, report_options):
    """The `bulk` command and its subcommands, under the runner's `commands`; the option
    types are the runner's (wanted, seed), and so are the report's options
    (report_options: --worst, --json, --junit)."""
    bulk = commands.add_parser(
        "bulk", help="fresh cases as .npy files for array kernels, and their answers graded",
        description="Write fresh cases as columns of .npy files (numpy's format; C++, Rust, Julia "
                    "and Go read it) with a manifest of each column's meaning, and grade an "
                    "implementation's answer columns written the same way "
                    f"(spec/09, 'Bulk files').  Needs numpy: {INSTALL}.",
        epilog=EPILOG.format(prog=prog), formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = bulk.add_subparsers(dest="bulk_command", required=True, metavar="{export,grade,soak}")
    export = sub.add_parser(
        "export", help="write COUNT fresh cases of a family as .npy columns and a manifest",
        description="Write COUNT fresh cases of family F at seed S (serials FIRST, FIRST+1, ...) "
                    "to the directory DIR: inputs/, expected/ and outcomes/ hold one .npy file "
                    "per column, manifest.json says what each is and which answer columns to "
                    "write back.",
        epilog=EPILOG.format(prog=prog), formatter_class=argparse.RawDescriptionHelpFormatter)
    export.add_argument("--family", required=True, metavar="F",
                        help="the family ('sphere/random', or 'random' where one operation has it)")
    export.add_argument("--count", type=wanted, required=True, metavar="N",
                        help="how many cases, 1 or more")
    export.add_argument("--seed", type=seed, default=0, metavar="S",
                        help="the seed, a whole number >= 0 (default: %(default)s)")
    export.add_argument("--first-serial", type=wanted, default=1, metavar="FIRST",
                        help="the first case's serial (default: %(default)s): exports of "
                             "consecutive ranges are shards of one draw")
    export.add_argument("--precision", choices=PRECISIONS, default="binary64",
                        help="the precision the implementation computes in; a binary32 "
                             "export's inputs are binary32 numbers (default: %(default)s)")
    export.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="the directory to write (an export there is replaced; any "
                             "other existing path is refused)")
    grading = sub.add_parser(
        "grade", help="grade an answers directory against the export it answers",
        description="Grade ANSWERS_DIR (manifest.json and one .npy file per answer column, as "
                    "DIR's manifest lists them under 'answers') against the export DIR.",
        epilog=EPILOG.format(prog=prog), formatter_class=argparse.RawDescriptionHelpFormatter)
    grading.add_argument("export_dir", type=Path, metavar="DIR", help="the export")
    grading.add_argument("answers_dir", type=Path, metavar="ANSWERS_DIR",
                         help="the implementation's answers to it")
    report_options(grading)
    soaking = sub.add_parser(
        "soak", add_help=False,
        help="a soak of an in-process array kernel, sharded on Dask (its own --help)",
        description="The options are bulk/soak.py's: scenery bulk soak --help.")
    soaking.add_argument("soak_args", nargs=argparse.REMAINDER)
    return bulk


EPILOG = """\
examples:
  {prog} bulk export --family sphere/random --count 1000000 --seed 42 --precision binary32 --out cases
  my_kernel cases answers          # reads cases/inputs/*.npy, writes answers/*.npy + manifest.json
  {prog} bulk grade cases answers --json report.json

An export directory holds manifest.json (the suite version, family, seed,
precision, count, first and last serial, id_prefix, and a record per column:
file, role, meaning, dtype, shape), inputs/NAME.npy (one row per case),
expected/NAME.npy (the exact answer) and outcomes/NAME.npy (one row per
valid or acceptable outcome).  Every column is a 1-D little-endian float64
('<f8') or int64 ('<i8') array.  The answers directory holds manifest.json
(format 'scenery-bulk-answers' and the export's family, seed, precision,
count, first_serial and last_serial) and one file per column of the export
manifest's 'answers' list: for a sphere kind.npy, count.npy, value0.npy,
value1.npy.  Case i's id is id_prefix followed by first_serial + i;
'{prog} run --case ID' runs it alone.  The whole layout: spec/09, 'Bulk files'.
"""


def main(args, prog):
    """The `bulk` command's exit status: 0 done (grade: no case failed), 1 a case failed,
    2 bad usage or files."""
    try:
        import numpy  # noqa: F401  (only to say what is missing before anything runs)
    except ImportError:
        return _usage(f"'{prog} bulk' needs numpy: {INSTALL}")
    from .files import BulkFileError
    try:
        if args.bulk_command == "export":
            return export(args, prog)
        return grade_command(args, prog)
    except (BulkFileError, FileExistsError) as exc:
        return _usage(exc)


def soak(argv, prog):
    """`bulk soak ARGS`: conformance/bulk/soak.py's own command line (needs numpy)."""
    try:
        import numpy  # noqa: F401  (only to say what is missing before anything runs)
    except ImportError:
        return _usage(f"'{prog} bulk soak' needs numpy: {INSTALL}")
    from .soak import soak_main
    return soak_main(argv)


def _usage(message):
    print(f"error: {message}", file=sys.stderr)
    return 2


# -- the seams: drawing and grading -------------------------------------------------------

def draw(family, seed, serials, precision):
    """The Columns of cases `serials` (consecutive) of `family` at `seed` and `precision`: a
    bulk family's bulk cases (api.draw: the fast path, the exact generator where it cannot
    settle a case), any other fresh family's fresh cases, each built by the exact generator
    (columns.fresh_columns)."""
    if family in fresh.BULK:
        from .api import draw as bulk_draw
        return bulk_draw(family, len(serials), seed, precision, start=serials[0])
    from .columns import fresh_columns
    return fresh_columns(family, seed, serials, precision)


def grade(columns, answers, keep=None):
    """The runner's Report (conformance/runner/report.py) of `answers` ({name: array},
    operations.answer_columns' names) to `columns`, graded on arrays (grade.grade; `keep`:
    the failures kept per family, None every one)."""
    from .grade import grade as graded
    from .. import __version__
    return graded(columns, answers, keep=keep, source=f"{len(columns)} cases of {columns.family} "
                  f"(seed {columns.seed}) in bulk files, suite {__version__}")


# -- the commands ---------------------------------------------------------------------------

def export(args, prog):
    """bulk export: the fresh cases drawn and written to --out."""
    from ..runner.selection import SelectionError, qualified
    from . import files
    try:
        [family] = qualified([args.family], set(fresh.FRESH) | set(fresh.BULK), unknown_ok=True)
        if family not in fresh.BULK:
            fresh.select([family], args.precision)
    except (fresh.FreshError, SelectionError) as exc:
        return _usage(exc)
    serials = range(args.first_serial, args.first_serial + args.count)
    try:
        columns = draw(family, args.seed, serials, args.precision)
    except ValueError as exc:          # an operation whose cases have no columns
        return _usage(f"--family {family}: {exc}")
    try:
        data = files.export(columns, args.out)
    except OSError as exc:
        return _usage(f"cannot write {args.out}: {exc}")
    print(f"wrote {data['count']} fresh cases of {family} at {args.precision} (seed {args.seed}, "
          f"serials {data['first_serial']} to {data['last_serial']}) to {args.out}: "
          f"{len(data['columns'])} columns and {files.MANIFEST}")
    print(f"answer them in {', '.join(a['file'] for a in data['answers'])} and a "
          f"{files.MANIFEST}, then: {prog} bulk grade {args.out} ANSWERS_DIR")
    return 0


def grade_command(args, prog):
    """bulk grade: the answers graded against the export, the report printed (and written)."""
    from . import files
    columns = files.read(args.export_dir)
    answers = files.read_answers(args.answers_dir, columns)
    from ..runner.cli import finish     # here: runner.cli imports this module
    return finish(grade(columns, answers, keep=max(KEPT, args.worst)), args, prog)

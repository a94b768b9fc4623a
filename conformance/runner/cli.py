"""scenery run|grade|list|cases|generate|spec (python -m conformance ... in the repository): the
command line.  It parses the arguments and hands the grading to conformance/runner/session.py,
which `run`, `grade` and `run --soak` share."""
import argparse
import difflib
import json
import math
import os
import shlex
import sys
from pathlib import Path

from .. import __version__
from ..files import write_atomically
from ..generator import GENERATOR_VERSION, fresh
from ..generator.writer import write_all
from ..operations import OPERATIONS
from ..precision import NAMES as PRECISIONS
from ..progress import progress
from ..sections import (DECISIONS, chapter_candidates, chapters, decision_number, decision_text,
                        headings, plain, section_text)
from ..suite import DEFAULT_DIR, FORMAT_VERSION, Suite, VectorError, identify, load
from ..bulk import cli as bulk_cli
from . import session
from .junit import junit_xml
from .problems import OUTPUT_CAP_FLOOR, OUTPUT_CAP_PER_CASE
from .selection import ANSWERED, LeftOut, Selection, SelectionError, qualified, unit_direction


EPILOG = """\
examples:
  {prog} run --precision binary32 -- ./my_driver
  {prog} run --precision binary64 --family sphere/far-sphere -- python my_tracer.py
  {prog} run --precision binary32 --operation sphere --unit-directions -- ./my_renderer_driver
  {prog} cases > cases.txt; my_tracer < cases.txt > answers.txt
  {prog} grade --precision binary64 answers.txt
  {prog} list
  {prog} spec 05-sphere "The lab's quadratic"     # a section of the spec a report cites

fresh cases (spec/11, 'Fresh cases and soaking'):
  {prog} generate --family far-sphere --family grazing --count 500 --seed 42 --out my-vectors
  {prog} run --vectors my-vectors --precision binary32 -- ./my_driver
  {prog} run --soak 100000 --seed 7 --precision binary32 -- ./my_driver
  {prog} run --case sphere/far-sphere/s42-17 --precision binary32 -- ./my_driver

The implementation reads case lines (conformance/vectors/cases.txt's form) on
its standard input and writes one answer line per case on its standard output:
""" + "".join(f"  ID {op.answer:<18} {op.name:<8} {op.answer_note}".rstrip() + "\n"
              for op in OPERATIONS.values() if op.answer) + f"""\
  ID error              any case whose inputs it refused
The whole protocol, with a worked example: spec/09-conformance.md and
spec/11-checking-an-implementation.md.

limits (run): the command is killed after --timeout SECONDS, or once it has
written more than {OUTPUT_CAP_PER_CASE} bytes per case (at least {OUTPUT_CAP_FLOOR >> 20} MiB) to its standard
output; what it answered by then is graded.  Its standard error is read to
the end, never graded and never a reason to stop it; the report shows its
last lines.

exit status: 0 every case passed or was acceptable and the run was clean;
1 some case failed or the implementation misbehaved (crash, timeout,
malformed, missing, extra or duplicate answers); 2 bad usage (an option's
value included), bad vectors, or a command that cannot be started (not
found, not executable); 130 interrupted by Ctrl-C (the report, and --json,
of what was graded by then).  SIGTERM and SIGHUP end the command with the
checker.
"""


def option_value(convert, what, acceptable, requirement):
    """An argparse type: `convert(text)` (int or float), which must be `acceptable`;
    argparse's error names the option, these messages say what it must be."""
    def parse(text):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not {what}") from None
        if not acceptable(value):
            raise argparse.ArgumentTypeError(f"'{text}': {requirement}")
        return value
    return parse


seconds = option_value(float, "a number of seconds", lambda v: math.isfinite(v) and v > 0,
                       "the time in seconds must be a finite number > 0")          # --timeout
case_count = option_value(int, "a whole number", lambda v: v >= 0,
                          "the count must be 0 or more")                           # --worst
wanted = option_value(int, "a whole number of cases", lambda v: v >= 1,
                      "the number of cases must be 1 or more")                     # --soak, --count
seed = option_value(int, "a whole number", lambda v: v >= 0,
                    "a seed is a whole number, 0 or more")                         # --seed
ulps_bound = option_value(float, "a number of ulps", lambda v: v >= 0,             # nan is not >= 0
                          "the bound in ulps must be a number >= 0")               # --max-ulps (inf: none)


GENERATE_EPILOG = """\
Each case is a new draw of a family with a random draw, built exactly as the
committed cases are; its id (sphere/far-sphere/s42-17: family, seed, serial)
regenerates it alone ({prog} run --case ID).  The families that can be drawn
fresh:
""" + "".join(f"  {name}\n" for name in fresh.FRESH) + """\
The directory gets one file per operation and cases.txt, the committed
suite's form (spec/09, 'Fresh cases'); run, grade and list read it with
--vectors DIR.
"""


def output_file(text):
    """--json's and --save-answers' value: a file in a directory that exists, checked before
    anything runs."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"'{text}' is a directory; give a file name")
    if not path.parent.is_dir():
        raise argparse.ArgumentTypeError(f"'{text}': the directory {path.parent} does not exist")
    return path


def report_options(parser):
    """--worst, --json and --junit: how a report is shown and written (run, grade, bulk grade)."""
    parser.add_argument("--worst", type=case_count, default=3, metavar="N",
                        help="failed cases shown per family, worst first, 0 or more (default: %(default)s)")
    parser.add_argument("--json", type=output_file, metavar="FILE",
                        help="also write the report, every failure included, as JSON")
    parser.add_argument("--junit", type=output_file, metavar="FILE",
                        help="also write the report as JUnit XML, for CI systems and graders: "
                             "a testsuite per family, a testcase per failure with the command "
                             "that runs it again (spec/11, 'In CI')")


def default_prog():
    """The command as the user typed it, for --help and for the commands the report
    suggests: 'scenery' when installed, 'python -m conformance' in the repository."""
    return "python -m conformance" if __package__.split(".")[0] == "conformance" else "scenery"


def identity(directory=DEFAULT_DIR):
    """What --version prints: the package, the suite it carries, the digest of its vectors."""
    suite_version, generator_version, count, digest = identify(directory)
    return (f"scenery {__version__}: suite {suite_version} ({count} cases, vectors sha256 {digest}), "
            f"generator {generator_version}, format {FORMAT_VERSION}")


class PrintVersion(argparse.Action):
    """--version: the suite's version and digest, read from the vectors carried."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS,
                         help="print the suite's version and the digest of its vectors, and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            print(identity())
        except VectorError as exc:
            parser.exit(2, f"error: {exc}\n")
        parser.exit(0)


def parser(prog=None):
    prog = prog or default_prog()
    epilog = EPILOG.format(prog=prog)
    top = argparse.ArgumentParser(
        prog=prog,
        description="Check a ray/scene intersection implementation against scenery's conformance vectors.",
        epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action=PrintVersion)
    commands = top.add_subparsers(dest="command", required=True,
                                  metavar="{run,grade,list,cases,generate,spec,bulk}")

    def common(sub):
        sub.add_argument("--precision", required=True, choices=PRECISIONS,
                         help="the floating-point format the implementation computes in "
                              "(the lab's float is binary32); only cases that apply there are graded")
        sub.add_argument("--operation", action="append", default=[], choices=ANSWERED, metavar="OP",
                         help=f"grade only the cases of operation OP ({', '.join(ANSWERED)}; its "
                              f"errors cases included); repeatable")
        sub.add_argument("--family", action="append", default=[], metavar="F",
                         help="grade only family F, named with its operation ('sphere/random'); a "
                              "bare name ('far-sphere') where one operation has it; repeatable")
        sub.add_argument("--flag", action="append", default=[], metavar="F",
                         help="grade only cases carrying flag F; repeatable")
        sub.add_argument("--unit-directions", action="store_true",
                         help="grade only cases whose ray is a unit direction (normalize=1, or "
                              "|D| = 1 exactly): an implementation whose contract is unit rays; "
                              "the report counts what it leaves out")
        sub.add_argument("--vectors", type=Path, default=DEFAULT_DIR, metavar="DIR",
                         help="the vector directory (default: %(default)s)")
        report_options(sub)
        sub.add_argument("--max-ulps", type=ulps_bound, metavar="X",
                         help="the strict grade: also fail an answer to a case with no flag that "
                              "makes the outcome uncertain if it is more than X ulps of the exact "
                              "value from it, at the precision (spec/11, 'A strict grade')")

    run = commands.add_parser("run", help="feed the cases to a command and grade its answers",
                              description="Feed the applicable cases to CMD's standard input, "
                                          "grade the answers on its standard output.",
                              epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    common(run)
    run.add_argument("--timeout", type=seconds, default=300.0, metavar="SECONDS",
                     help="kill the command after this long (a finite number > 0); answers so far are graded "
                          "(default: %(default)s)")
    run.add_argument("--save-answers", type=output_file, metavar="FILE",
                     help="keep the command's standard output, for 'grade' later")
    run.add_argument("--case", action="append", default=[], metavar="ID",
                     help="run only case ID: a fresh id (sphere/far-sphere/s42-17) or a bulk "
                          "one (sphere/random/p42-17) is regenerated, any other is looked up in "
                          "--vectors; repeatable")
    run.add_argument("--soak", type=wanted, metavar="N",
                     help="instead of the vectors, stream N fresh cases (of the --family "
                          "families, or of every one that can be drawn fresh, in turn) and grade "
                          "each answer as it arrives, in constant memory; --timeout is then the "
                          "longest the command may neither read a case nor write an answer")
    run.add_argument("--seed", type=seed, metavar="S",
                     help="the seed of --soak's cases, a whole number >= 0 (default 0)")
    run.add_argument("--bulk", action="store_true",
                     help="with --soak: the bulk families' cases (ids pSEED-SERIAL, of the --family "
                          "families or every one with a bulk draw, sharing N), drawn and graded "
                          "in blocks on arrays: the same protocol and report, many times "
                          "faster (needs numpy: pip install 'scenery[bulk]')")
    run.add_argument("cmd", nargs=argparse.REMAINDER, metavar="-- CMD [ARGS...]",
                     help="the implementation under test, after '--'")

    offline = commands.add_parser("grade", help="grade a results file written offline",
                                  description="Grade RESULTS_FILE, the answers an implementation "
                                              "wrote for conformance/vectors/cases.txt ('-': standard input).",
                                  epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    common(offline)
    offline.add_argument("results", metavar="RESULTS_FILE")

    listing = commands.add_parser("list", help="list the families and flags, with their case counts")
    listing.add_argument("--vectors", type=Path, default=DEFAULT_DIR, metavar="DIR")
    flat = commands.add_parser("cases", help="print the cases as the implementation reads them (cases.txt)",
                               description="Print cases.txt, every case in the flat form, for an "
                                           "implementation to answer offline ('grade' grades its answers).")
    flat.add_argument("--vectors", type=Path, default=DEFAULT_DIR, metavar="DIR")

    generating = commands.add_parser(
        "generate", help="write a fresh suite: new cases of the random families, seeded",
        description="Write COUNT fresh cases of each family F at seed S to DIR, in the "
                    "committed vectors' form (exact values, tolerances, outcomes, flags).",
        epilog=GENERATE_EPILOG.format(prog=prog),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    generating.add_argument("--family", action="append", default=[], metavar="F",
                            help="a family to draw ('sphere/far-sphere', or 'far-sphere' where one "
                                 "operation has it); repeatable; default: every family that can "
                                 "be drawn fresh")
    generating.add_argument("--count", type=wanted, default=100, metavar="N",
                            help="cases of each family, 1 or more (default: %(default)s)")
    generating.add_argument("--seed", type=seed, default=0, metavar="S",
                            help="the seed, a whole number >= 0; the ids say it (default: %(default)s)")
    generating.add_argument("--out", type=Path, required=True, metavar="DIR",
                            help="the directory to write (files of the same names are replaced)")

    reading = commands.add_parser(
        "spec", help="print a chapter of the spec, or the section of it a report cites",
        description="Print the spec's chapter CHAPTER ('05-sphere', '5', 'spec/05-sphere.md', "
                    "'sphere', or the start of one chapter's name: 'sph'), or only its section "
                    "HEADING, or a decision of chapter 8 by its number: decision 10; the chapters "
                    "travel with the checker.  With neither, list the chapters.",
        epilog=f"examples:\n  {prog} spec 05-sphere \"Where the lab's formulas lose accuracy\"\n"
               f"  {prog} spec sphere\n  {prog} spec decision 10",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    reading.add_argument("chapter", nargs="?", metavar="CHAPTER")
    reading.add_argument("heading", nargs="?", metavar="HEADING")
    bulk_cli.add_parser(commands, prog, wanted, seed, report_options)
    return top


def usage(message):
    print(f"error: {message}", file=sys.stderr)
    return 2


def main(argv=None, prog=None):
    prog = prog or default_prog()
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:2] == ["bulk", "soak"]:     # its options are its own (argparse would take them here)
        return bulk_cli.soak(argv[2:], prog)
    args = parser(prog).parse_args(argv)
    if args.command == "generate":
        return generate(args, prog)
    if args.command == "spec":
        return print_spec(args.chapter, args.heading, prog)
    if args.command == "bulk":
        return bulk_cli.main(args, prog)
    if args.command == "run":
        command = args.cmd[1:] if args.cmd[:1] == ["--"] else args.cmd
        if args.seed is not None and args.soak is None:
            return usage("--seed goes with --soak (a fresh id in --case says its own seed)")
        if args.bulk and args.soak is None:
            return usage("--bulk goes with --soak N")
        if args.soak is not None:
            return run_soak(args, command, prog)
        if args.case:
            return run_cases(args, command, prog)
    try:
        suite = load(args.vectors)
    except VectorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.command == "list":
        return list_suite(suite)
    if args.command == "cases":
        sys.stdout.write((args.vectors / "cases.txt").read_text())
        return 0
    unknown_flags = [f for f in args.flag if f not in suite.known_flags()]
    try:
        families = qualified(args.family, set(suite.known_families()))
        if unknown_flags:
            raise SelectionError(", ".join(f"no such flag '{f}'" for f in unknown_flags))
    except SelectionError as exc:
        print(f"error: {exc}; '{prog} list' shows them", file=sys.stderr)
        return 2
    chosen = Selection(args.operation, families, args.flag, args.unit_directions)
    cases, left_out = chosen.choose(suite, args.precision)
    if not cases:
        print(f"error: no case applies at {args.precision} with these options", file=sys.stderr)
        return 2
    if args.command == "run":
        if not command:
            print("error: give the command to test after '--'", file=sys.stderr)
            return 2
        report = session.grade_command(suite, cases, args.precision, command, args.timeout,
                                       args.save_answers, args.max_ulps, prog, named(args.vectors),
                                       keep_verdicts=False)
        report.left_out = left_out if left_out.cases else None
        return finish(report, args, prog)
    else:
        try:
            text = sys.stdin.buffer.read() if args.results == "-" else Path(args.results).read_bytes()
        except OSError as exc:
            print(f"error: cannot read {args.results}: {exc}", file=sys.stderr)
            return 2
        report = session.grade_text(suite, cases, args.precision, text, f"results file {args.results}",
                                    offline=True, max_ulps=args.max_ulps, keep_verdicts=False)
    report.left_out = left_out if left_out.cases else None
    return finish(report, args, prog)


def finish(report, args, prog):
    """Print the report (and write --json): the exit status."""
    sys.stdout.write(report.render(worst=args.worst, prog=prog))
    if report.interrupted:      # said where a terminal shows it, if the report went to a file
        print("interrupted: the command under test was stopped; the report is of the answers "
              "graded before", file=sys.stderr)
    for path, what, form in ((args.json, "JSON", lambda: json.dumps(report.as_dict(), indent=1) + "\n"),
                             (args.junit, "JUnit XML", lambda: junit_xml(report))):
        if path:
            try:
                write_atomically(path, form(), make_parents=False)
            except OSError as exc:
                print(f"error: cannot write the {what} report {path}: {exc}", file=sys.stderr)
                return 2
    return session.exit_status(report)


def named(vectors):
    """The --vectors directory as the commands that run a case again name it (None: the
    committed vectors, named by nothing)."""
    return None if vectors == DEFAULT_DIR else vectors


# -- fresh cases (conformance/generator/fresh.py, spec/11 'Fresh cases and soaking') --

def generate(args, prog):
    """generate: a fresh suite written to --out."""
    try:
        chosen = fresh.select(qualified(args.family, set(fresh.FRESH), unknown_ok=True))
    except (fresh.FreshError, SelectionError) as exc:
        return usage(exc)
    if isinstance(DEFAULT_DIR, Path) and args.out.resolve() == DEFAULT_DIR.resolve():
        return usage(f"{args.out} holds the committed vectors ('make vectors' regenerates them); "
                     f"a fresh suite goes elsewhere")
    if args.out.exists() and not args.out.is_dir():
        return usage(f"{args.out} is not a directory")
    total = args.count * len(chosen)
    with progress(total, "generate", "case") as bar:
        texts = fresh.suite_texts(chosen, args.count, args.seed, bar.update)
    try:
        write_all({args.out / name: text for name, text in texts.items()})
    except OSError as exc:
        return usage(f"cannot write {args.out}: {exc}")
    print(f"wrote {total} fresh cases ({args.count} of each of {len(chosen)} families, seed "
          f"{args.seed}) to {args.out}: {', '.join(sorted(texts))}")
    print(f"check an implementation on them: {prog} run --vectors {shlex.quote(str(args.out))} "
          f"--precision binary32 -- ./my_driver")
    return 0


def run_soak(args, command, prog):
    """run --soak N: fresh cases streamed to the command (conformance/runner/session.py)."""
    clash = [name for name, given in (("--case", args.case), ("--flag", args.flag),
                                      ("--save-answers", args.save_answers)) if given]
    if clash:
        return usage(f"{', '.join(clash)} does not go with --soak")
    if not command:
        return usage("give the command to test after '--'")
    if args.bulk:
        return run_bulk_soak(args, command, prog)
    try:
        names = qualified(args.family, set(fresh.FRESH), unknown_ok=True)
        mix = fresh.select(names, args.precision)
    except (fresh.FreshError, SelectionError) as exc:
        return usage(exc)
    chosen = Selection(args.operation, names, [], args.unit_directions)
    drawn = [f for f in mix if not args.operation or f.name.split("/", 1)[0] in args.operation]
    if not drawn:
        return usage(f"no family that can be drawn fresh is of {', '.join(args.operation)} "
                     f"(the families: {', '.join(f.name for f in mix)})")
    # the families asked for are the draw itself; the operations narrow it
    left_out = LeftOut(chosen, of="fresh cases drawn", families=len(mix) - len(drawn))
    source = session.FreshCases(args.soak, args.seed or 0, drawn, args.precision,
                                keep=unit_direction if args.unit_directions else None)
    report = session.soak(args.soak, args.seed or 0, drawn, args.precision, command, args.timeout,
                          args.max_ulps, prog, keep=max(session.KEPT, args.worst), source=source)
    if source.left_out:
        left_out.count["unit-directions"] = source.left_out
    report.left_out = left_out if left_out.cases or left_out.families else None
    return finish(report, args, prog)


def run_bulk_soak(args, command, prog):
    """run --soak N --bulk: bulk cases streamed to the command, graded in blocks
    (conformance/bulk/line_soak.py)."""
    if args.operation or args.unit_directions:
        return usage("--bulk draws whole families: name them with --family, without "
                     "--operation or --unit-directions")
    try:
        import numpy  # noqa: F401  (only to say what is missing before anything runs)
    except ImportError:
        return usage("--bulk needs numpy: pip install 'scenery[bulk]'")
    from ..bulk import draws, line_soak
    try:
        names = qualified(args.family, set(fresh.BULK), unknown_ok=True) or [
            name for name, b in fresh.BULK.items() if not (b.wide and args.precision == "binary32")]
        for name in names:
            draws.bulk_family(name, args.precision)
    except (draws.BulkError, SelectionError) as exc:
        return usage(exc)
    again = lambda case_id: session.reproduce(case_id, args.precision, command, args.max_ulps, prog)
    report = line_soak.soak(args.soak, args.seed or 0, names, args.precision, command, args.timeout,
                            args.max_ulps, keep=max(session.KEPT, args.worst), reproduce=again)
    return finish(report, args, prog)


def run_cases(args, command, prog):
    """run --case ID ...: those cases alone, a fresh id regenerated, any other from --vectors."""
    if args.family or args.flag or args.operation or args.unit_directions:
        return usage("--case names the cases itself: no --operation, --family, --flag or "
                     "--unit-directions with it")
    if not command:
        return usage("give the command to test after '--'")
    chosen, committed = Suite(args.vectors), None
    for case_id in dict.fromkeys(args.case):
        try:
            parsed = fresh.parse_id(case_id)
        except fresh.FreshError as exc:
            return usage(exc)
        if parsed:
            case = fresh.case_object(*parsed)
        else:
            if committed is None:
                try:
                    committed = load(args.vectors)
                except VectorError as exc:
                    return usage(exc)
            if case_id not in committed.cases:
                return usage(f"no case {case_id} in {args.vectors}, and it is no fresh id "
                             f"(OPERATION/FAMILY/sSEED-SERIAL) nor a bulk one "
                             f"(OPERATION/FAMILY/pSEED-SERIAL)")
            case = committed.cases[case_id]
        if args.precision not in case.results:
            return usage(f"case {case_id} has binary64 inputs: it applies at binary64 only")
        chosen.cases[case.id] = case
    if committed is not None:
        chosen.generator_version = committed.generator_version
        chosen.suite_version, chosen.digest = committed.suite_version, committed.digest
    else:
        chosen.generator_version, chosen.suite_version = GENERATOR_VERSION, __version__
        chosen.digest = "(fresh cases)"
    report = session.grade_command(chosen, list(chosen.cases.values()), args.precision, command,
                                   args.timeout, args.save_answers, args.max_ulps, prog,
                                   named(args.vectors), keep_verdicts=False)
    return finish(report, args, prog)


def print_spec(ref, heading, prog):
    """`spec`: the chapters, one chapter, or one of its sections (conformance/sections.py).
    The chapters are UTF-8 (κ, ≥, √); a terminal that cannot show a character gets '?'."""
    if hasattr(sys.stdout, "reconfigure"):
        sys.stdout.reconfigure(errors="replace")
    if ref is None:
        for name, path in chapters().items():
            title = next((h for _, level, h in headings(path.read_text(encoding="utf-8"))
                          if level == 1), "")
            print(f"{name[:-3]:<34} {plain(title)}")
        return 0
    wanted = decision_number(ref if heading is None else f"{ref} {heading}")
    if wanted is not None:                  # 'spec decision 10', 'spec "decision 10"'
        ref, heading = DECISIONS, f"decision {wanted}"
    found = chapter_candidates(ref)
    if len(found) != 1:
        some = (f" ('{ref}' is the start of {' and '.join(p.name[:-3] for p in found)}: say "
                f"which)" if found else "")
        return usage(f"no chapter '{ref}'{some}; '{prog} spec' lists them")
    path = found[0]
    text = path.read_text(encoding="utf-8")
    if heading is None:
        sys.stdout.write(text)
        return 0
    if path.name == DECISIONS and decision_number(heading) is not None:
        item = decision_text(text, decision_number(heading))
        if item is None:
            return usage(f"{path.name} has no {heading}; '{prog} spec {path.name[:-3]}' lists "
                         f"the decisions")
        sys.stdout.write(item)
        return 0
    section = section_text(text, heading)
    if section is None:
        names = [plain(h) for _, _, h in headings(text)]
        near = difflib.get_close_matches(plain(heading), names, n=3, cutoff=0.5)
        also = f"; did you mean {' or '.join(repr(n) for n in near)}?" if near else ""
        return usage(f"{path.name} has no heading '{heading}'{also} "
                     f"('{prog} spec {path.name[:-3]}' prints the chapter)")
    sys.stdout.write(section)
    return 0


def console(prog=None):
    """The `scenery` command (and python -m conformance, and the zipapp): main's status,
    with a reader that went away (`scenery list | head`) not counted as an error."""
    try:
        status = main(prog=prog)
        sys.stdout.flush()
    except BrokenPipeError:
        # Point stdout at devnull so the interpreter's final flush does not raise again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = 0
    except KeyboardInterrupt:
        print("\ninterrupted", file=sys.stderr)     # before any command ran, or after the report
        status = 130    # the shell's status for a process ended by SIGINT
    sys.exit(status)


def list_suite(suite):
    rows = {}
    for case in suite.cases.values():
        row = rows.setdefault(case.group, {p: 0 for p in PRECISIONS})
        for precision in case.results:
            if precision in row:
                row[precision] += 1
    print(f"{'family':<40} {'binary32':>9} {'binary64':>9}")
    for group, row in sorted(rows.items()):
        print(f"{group:<40} {row['binary32']:>9} {row['binary64']:>9}")
    print("\nflags:")
    for flag in suite.known_flags():
        print(f"  {flag}: {suite.flag_meaning(flag) or '(not defined in any header)'}")
    return 0

"""python -m conformance run|grade|list|generate: check an implementation against the vectors,
or against fresh cases (generate, run --soak, run --case)."""
import argparse
import json
import shlex
import sys
from pathlib import Path

from ..files import write_atomically
from ..generator import GENERATOR_VERSION, fresh
from ..generator.writer import write_all
from ..operations import OPERATIONS
from ..precision import NAMES as PRECISIONS
from ..suite import DEFAULT_DIR, FLAT_HEADER, Suite, VectorError, load
from . import answers as answer_protocol
from . import digits, process, soak
from .grading import grade
from .report import Report

EPILOG = """\
examples:
  python -m conformance run --precision binary32 -- build/cpp/stable/driver
  python -m conformance run --precision binary64 --family far-sphere -- python my_tracer.py
  my_tracer < conformance/vectors/cases.txt > answers.txt
  python -m conformance grade --precision binary64 answers.txt
  python -m conformance list

fresh cases (spec/11, 'Fresh cases and soaking'):
  python -m conformance generate --family far-sphere --family grazing --count 500 --seed 42 --out my-vectors
  python -m conformance run --vectors my-vectors --precision binary32 -- build/cpp/stable/driver
  python -m conformance run --soak 100000 --seed 7 --precision binary32 -- build/cpp/stable/driver
  python -m conformance run --case sphere/far-sphere/s42-17 --precision binary32 -- build/cpp/stable/driver

The implementation reads case lines (conformance/vectors/cases.txt's form) on
its standard input and writes one answer line per case on its standard output:
""" + "".join(f"  ID {op.answer:<18} {op.name:<8} {op.answer_note}".rstrip() + "\n"
              for op in OPERATIONS.values() if op.answer) + """\
  ID error              any case whose inputs it refused
The whole protocol, with a worked example: spec/09-conformance.md and
spec/11-checking-an-implementation.md.

exit status: 0 every case passed or was acceptable and the run was clean;
1 some case failed or the implementation misbehaved (crash, timeout,
malformed, missing, extra or duplicate answers); 2 bad usage or vectors.
"""

GENERATE_EPILOG = """\
Each case is a new draw of a family with a random draw, built exactly as the
committed cases are; its id (sphere/far-sphere/s42-17: family, seed, serial)
regenerates it alone (run --case ID).  The families that can be drawn fresh:
""" + "".join(f"  {name}\n" for name in fresh.FRESH) + """\
The directory gets one file per operation and cases.txt, the committed
suite's form (spec/09); run and grade read it with --vectors DIR.
"""


def count(text):
    """A number of cases: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number of cases") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: the number of cases must be 1 or more")
    return value


def seed(text):
    """A seed: an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"'{text}': a seed is a whole number >= 0")
    return value


def ulps_bound(text):
    """--max-ulps's value: a number of ulps, 0 or more (inf: no bound)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of ulps") from None
    if value != value or value < 0:
        raise argparse.ArgumentTypeError(f"'{text}': the bound in ulps must be a number >= 0")
    return value


def parser():
    top = argparse.ArgumentParser(
        prog="python -m conformance",
        description="Check a ray/scene intersection implementation against scenery's conformance vectors.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = top.add_subparsers(dest="command", required=True,
                                  metavar="{run,grade,list,generate}")

    def common(sub):
        sub.add_argument("--precision", required=True, choices=PRECISIONS,
                         help="the floating-point format the implementation computes in "
                              "(the lab's float is binary32); only cases that apply there are graded")
        sub.add_argument("--family", action="append", default=[], metavar="F",
                         help="grade only family F ('far-sphere' or 'sphere/far-sphere'); repeatable")
        sub.add_argument("--flag", action="append", default=[], metavar="F",
                         help="grade only cases carrying flag F; repeatable")
        sub.add_argument("--vectors", type=Path, default=DEFAULT_DIR, metavar="DIR",
                         help="the vector directory (default: %(default)s)")
        sub.add_argument("--worst", type=int, default=3, metavar="N",
                         help="failed cases shown per family, worst first (default: %(default)s)")
        sub.add_argument("--json", type=Path, metavar="FILE",
                         help="also write the report, every failure included, as JSON")
        sub.add_argument("--max-ulps", type=ulps_bound, metavar="X",
                         help="the strict grade: also fail an answer to a case with no flag that "
                              "makes the outcome uncertain if it is more than X ulps of the exact "
                              "value from it, at the precision (spec/11, 'A strict grade')")

    run = commands.add_parser("run", help="feed the cases to a command and grade its answers",
                              description="Feed the applicable cases to CMD's standard input, "
                                          "grade the answers on its standard output.",
                              epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    common(run)
    run.add_argument("--timeout", type=float, default=300.0, metavar="SECONDS",
                     help="kill the command after this long; answers so far are graded (default: %(default)s)")
    run.add_argument("--save-answers", type=Path, metavar="FILE",
                     help="keep the command's standard output, for 'grade' later")
    run.add_argument("--case", action="append", default=[], metavar="ID",
                     help="run only case ID: a fresh id (sphere/far-sphere/s42-17) is "
                          "regenerated, any other is looked up in --vectors; repeatable")
    run.add_argument("--soak", type=count, metavar="N",
                     help="instead of the vectors, stream N fresh cases (of the --family "
                          "families, or all that can be drawn fresh, in turn), grading each "
                          "answer as it arrives, in constant memory; --timeout is then the "
                          "longest the command may neither read a case nor answer one")
    run.add_argument("--seed", type=seed, metavar="S",
                     help="the seed of --soak's cases (default 0)")
    run.add_argument("cmd", nargs=argparse.REMAINDER, metavar="-- CMD [ARGS...]",
                     help="the implementation under test, after '--'")

    offline = commands.add_parser("grade", help="grade a results file written offline",
                                  description="Grade RESULTS_FILE, the answers an implementation "
                                              "wrote for conformance/vectors/cases.txt ('-': standard input).",
                                  epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    common(offline)
    offline.add_argument("results", metavar="RESULTS_FILE")

    listing = commands.add_parser("list", help="list the families and flags, with their case counts")
    listing.add_argument("--vectors", type=Path, default=DEFAULT_DIR, metavar="DIR")

    generating = commands.add_parser(
        "generate", help="write a fresh suite: new cases of the random families, seeded",
        description="Write COUNT fresh cases of each family F at seed S to DIR, in the "
                    "committed vectors' form (exact values, tolerances, outcomes, flags).",
        epilog=GENERATE_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    generating.add_argument("--family", action="append", default=[], metavar="F",
                            help="a family to draw ('far-sphere' or 'sphere/far-sphere'; a bare "
                                 "name draws every family of that name); repeatable; default: "
                                 "every family that can be drawn fresh")
    generating.add_argument("--count", type=count, default=100, metavar="N",
                            help="cases of each family (default: %(default)s)")
    generating.add_argument("--seed", type=seed, default=0, metavar="S",
                            help="the seed; the ids say it (default: %(default)s)")
    generating.add_argument("--out", type=Path, required=True, metavar="DIR",
                            help="the directory to write (files of the same names are replaced)")
    return top


def usage(message):
    print(f"error: {message}", file=sys.stderr)
    return 2


def main(argv=None):
    args = parser().parse_args(argv)
    if args.command == "generate":
        return generate(args)
    if args.command == "run":
        command = args.cmd[1:] if args.cmd[:1] == ["--"] else args.cmd
        if args.seed is not None and args.soak is None:
            return usage("--seed goes with --soak (a fresh id in --case says its own seed)")
        if args.soak is not None:
            return run_soak(args, command)
        if args.case:
            return run_cases(args, command)
    try:
        suite = load(args.vectors)
    except VectorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.command == "list":
        return list_suite(suite)
    unknown = [f for f in args.family if f not in {c.family for c in suite.cases.values()}
               and f not in suite.known_families()]
    unknown_flags = [f for f in args.flag if f not in suite.known_flags()]
    if unknown or unknown_flags:
        what = ", ".join([f"family '{f}'" for f in unknown] + [f"flag '{f}'" for f in unknown_flags])
        print(f"error: no such {what}; 'python -m conformance list' shows them", file=sys.stderr)
        return 2
    cases = suite.select(args.precision, args.family, args.flag)
    if not cases:
        print(f"error: no case applies at {args.precision} with these options", file=sys.stderr)
        return 2
    if args.command == "run":
        if not command:
            print("error: give the command to test after '--'", file=sys.stderr)
            return 2
        report = check_command(suite, cases, args.precision, command, args.timeout, args.save_answers,
                               max_ulps=args.max_ulps)
    else:
        try:
            text = sys.stdin.read() if args.results == "-" else Path(args.results).read_text(errors="replace")
        except OSError as exc:
            print(f"error: cannot read {args.results}: {exc}", file=sys.stderr)
            return 2
        report = check_text(suite, cases, args.precision, text, f"results file {args.results}", offline=True,
                            max_ulps=args.max_ulps)
    return finish(report, args)


def finish(report, args):
    """Print the report (and write --json): the exit status."""
    sys.stdout.write(report.render(worst=args.worst))
    if args.json:
        try:
            write_atomically(args.json, json.dumps(report.as_dict(), indent=1) + "\n")
        except OSError as exc:
            print(f"error: cannot write the JSON report {args.json}: {exc}", file=sys.stderr)
            return 2
    return 0 if report.ok else 1


# -- fresh cases (conformance/generator/fresh.py, spec/11 'Fresh cases and soaking') --

def generate(args):
    """python -m conformance generate: a fresh suite written to --out."""
    try:
        chosen = fresh.select(args.family)
    except fresh.FreshError as exc:
        return usage(exc)
    if args.out.resolve() == DEFAULT_DIR.resolve():
        return usage(f"{args.out} holds the committed vectors; 'make vectors' regenerates them, "
                     f"a fresh suite goes elsewhere")
    if args.out.exists() and not args.out.is_dir():
        return usage(f"{args.out} is not a directory")
    total = args.count * len(chosen)
    progress = soak.progress_display(total, "generate")
    done = [0]

    def step(n):
        done[0] += n
        if progress and (done[0] % 50 == 0 or done[0] == total):
            progress.show(done[0])

    try:
        texts = fresh.suite_texts(chosen, args.count, args.seed, step)
    finally:
        if progress:
            progress.close()
    try:
        write_all({args.out / name: text for name, text in texts.items()})
    except OSError as exc:
        return usage(f"cannot write {args.out}: {exc}")
    print(f"wrote {total} fresh cases ({args.count} of each of {len(chosen)} families, seed "
          f"{args.seed}) to {args.out}: {', '.join(sorted(texts))}")
    print(f"check an implementation on them: python -m conformance run --vectors {args.out} "
          f"--precision binary64 -- CMD")
    return 0


def run_soak(args, command):
    """run --soak N: fresh cases streamed to the command (conformance/runner/soak.py)."""
    seed_value = args.seed or 0
    clash = [name for name, given in (("--case", args.case), ("--flag", args.flag),
                                      ("--save-answers", args.save_answers)) if given]
    if clash:
        return usage(f"{', '.join(clash)} does not go with --soak")
    if not command:
        return usage("give the command to test after '--'")
    try:
        mix = fresh.select(args.family, args.precision)
    except fresh.FreshError as exc:
        return usage(exc)
    return soak.soak(args.soak, seed_value, mix, args.precision, command, args.timeout,
                     args.max_ulps, args.json)


def run_cases(args, command):
    """run --case ID ...: those cases alone, a fresh id regenerated, any other from --vectors."""
    if args.family or args.flag:
        return usage("--case names the cases itself: no --family or --flag with it")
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
                             f"(OPERATION/FAMILY/sSEED-SERIAL)")
            case = committed.cases[case_id]
            chosen.generator_version = committed.generator_version
        if args.precision not in case.results:
            return usage(f"case {case_id} has binary64 inputs: it applies at binary64 only")
        chosen.cases[case.id] = case
    if committed is None:
        chosen.generator_version = GENERATOR_VERSION
    cases = list(chosen.cases.values())
    report = check_command(chosen, cases, args.precision, command, args.timeout,
                           args.save_answers, max_ulps=args.max_ulps)
    return finish(report, args)


def feed_text(cases):
    """What the implementation reads: the flat header, then one line per case."""
    return "\n".join([FLAT_HEADER] + [c.line for c in cases]) + "\n"


def check_command(suite, cases, precision, command, timeout, save_answers=None, max_ulps=None):
    """Run `command` on `cases` and grade it (`max_ulps`: the strict grade's bound): the Report."""
    cap = max(16 << 20, 1000 * len(cases))
    bar = None
    if sys.stderr.isatty():   # a progress bar for a person watching, nothing in logs
        from tqdm import tqdm
        bar = tqdm(total=len(cases), unit="answer", desc=command[0], leave=False)
    try:
        outcome = process.run(command, feed_text(cases), timeout, cap, bar.update if bar else None)
    finally:
        if bar:
            bar.close()
    if save_answers:
        try:
            write_atomically(save_answers, outcome.stdout)
        except OSError as exc:
            print(f"warning: cannot save the answers to {save_answers}: {exc}", file=sys.stderr)
    source = f"command: {shlex.join(command)}"
    report = check_text(suite, cases, precision, outcome.stdout, source, offline=False, max_ulps=max_ulps)
    report.stderr = outcome.stderr
    answered = len(cases) - sum("unanswered" in v.tags for v in report.verdicts)
    progress = f"after answering {answered} of {len(cases)} cases"
    run_problems = []
    if outcome.start_error:
        run_problems.append(f"could not start {command[0]!r}: {outcome.start_error}")
    if outcome.timed_out:
        run_problems.append(f"timed out after {timeout:g} s and was killed, {progress} (--timeout SECONDS)")
    elif outcome.truncated:
        run_problems.append(f"printed more than {cap} bytes and was stopped, {progress}")
    elif process.describe_status(outcome.status):
        run_problems.append(f"{process.describe_status(outcome.status)} {progress}")
    if outcome.stopped_reading and answered < len(cases):
        run_problems.append("stopped reading its standard input before the last case")
    report.problems[:0] = run_problems
    report.source += f" ({outcome.seconds:.2f} s)"
    return report


def check_text(suite, cases, precision, text, source, offline, max_ulps=None):
    """Grade answer `text` for `cases` (`max_ulps`: the strict grade's bound): the Report
    (protocol problems included)."""
    operations = {c.id: c.operation for c in cases}
    everything = {c.id: c.operation for c in suite.cases.values()}
    answers = answer_protocol.read(text, everything)
    verdicts = [grade(c, answers.by_id.get(c.id), precision, max_ulps) for c in cases]
    report = Report(precision, source, verdicts, generator_version=suite.generator_version,
                    printing=digits.check(text, verdicts, precision), max_ulps=max_ulps)
    problems = report.problems

    def examples(items, show):
        return "; ".join(show(x) for x in items[:3]) + (" ..." if len(items) > 3 else "")

    not_asked = [i for i in answers.by_id if i not in operations]
    if not_asked and not offline:
        problems.append(f"{len(not_asked)} answers for cases that were not asked: "
                        f"{examples(not_asked, str)}")
    unanswered = [v.case.id for v in verdicts if "unanswered" in v.tags]
    if unanswered:
        problems.append(f"{len(unanswered)} cases got no answer: {examples(unanswered, str)}")
    malformed = [v.answer for v in verdicts if "malformed" in v.tags]
    if malformed:
        problems.append(f"{len(malformed)} malformed answers (graded as failures): "
                        + examples(malformed, lambda a: f"line {a.line_number} '{_short(a.text)}': {a.problem}"))
    if answers.unknown:
        problems.append(f"{len(answers.unknown)} answers for ids that are no case: "
                        + examples(answers.unknown, lambda x: f"line {x[0]} '{_short(x[1])}'"))
    if answers.garbage:
        problems.append(f"{len(answers.garbage)} lines that are no answer (no case id first): "
                        + examples(answers.garbage, lambda x: f"line {x[0]} '{_short(x[1])}'"))
    duplicated = [i for i in answers.duplicates if i in operations]
    if duplicated:
        problems.append(f"{len(duplicated)} cases answered more than once (the first answer is graded): "
                        f"{examples(duplicated, str)}")
    nans = [v.case.id for v in verdicts if "nan" in v.tags]
    if nans:
        problems.append(f"{len(nans)} answers contain NaN: {examples(nans, str)}")
    return report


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


def _short(text, limit=60):
    return text if len(text) <= limit else text[:limit - 3] + "..."

"""One grading session: cases in, verdicts out, folded into one report.

`run` (the vectors, or the cases --case names), `grade` (a results file
written offline) and `run --soak` (fresh cases streamed) are this one
session with different sources of cases:

* SuiteCases: cases known before anything runs, fed all at once; the
  command's time is the whole run's (--timeout);
* FreshCases: N fresh draws (conformance/generator/fresh.py) of the
  families asked for, mixed in turn — case SERIAL is drawn from family
  number (SERIAL - 1) mod (number of families), and its id
  (sphere/far-sphere/s42-17) regenerates it alone — each drawn as its line
  is written; the command's time is the longest it may neither read a case
  nor write an answer.  A case is kept from the writing of its line to the
  reading of its answer in a window of WINDOW cases; one that left the
  window (a program that reads all its input before it answers) is drawn
  again from its id.  What is kept of the answers is a set of serials as
  runs (one run when the answers come in order).

Each answer line goes through `Session.read_line` as it arrives: it is
parsed (answers.parse), graded (grading.grade, through suite.grade) and
folded into the Report (report.py), which keeps counts, errors in ulps and
the worst failures of each family, so that memory does not grow with the
number of cases.  The problems of the run and of the output are said by
problems.py, once for all three.

The public entry points: `grade_text` (answers in a text), `grade_command`
(answers from a command), `soak` (fresh cases streamed to a command), and
`reproduce` (the command that runs one case again).
"""
import bisect
import sys
import shlex
import threading
from collections import OrderedDict

from .. import __version__ as SUITE_VERSION
from ..files import write_atomically
from ..generator import GENERATOR_VERSION, fresh
from ..progress import progress
from ..suite import FAIL, FLAT_HEADER
from . import answers as answer_protocol
from . import diagnose, digits, problems, process
from . import text as output_text
from .grading import Verdict, grade
from .report import Report

PROG = "python -m conformance"
"""The checker as it is run in the repository (installed: 'scenery'), for the commands said."""
WINDOW = 2048
"""Fresh cases kept between writing a line and reading its answer; an answer after that
draws its case again."""
KEPT = 100
"""Failures a soak keeps of each family, the worst (the report shows --worst of them, --json
lists them all)."""

ANSWER, DUPLICATE, REPEAT, NOT_ASKED, NO_CASE, GARBAGE = (
    "answer", "duplicate", "repeat", "not asked", "no case", "garbage")
"""What an answer line's id is to the source of cases: the first answer to a case asked; its
second (said once per case) or a later one; a case that was not asked; an id that is no case;
no id at all."""


def reproduce(case_id, precision, command, max_ulps=None, prog=PROG, vectors=None):
    """The command that runs the one case `case_id` again (`prog`: the checker as the user
    runs it; `vectors`: the directory to name for an id that is not fresh, None for the
    committed vectors)."""
    strict = [] if max_ulps is None else ["--max-ulps", f"{max_ulps:g}"]
    try:
        is_fresh = fresh.parse_id(case_id) is not None
    except fresh.FreshError:
        is_fresh = False
    where = [] if is_fresh or vectors is None else ["--vectors", str(vectors)]
    return prog + " " + shlex.join(["run", "--case", case_id, *where, "--precision", precision,
                                    *strict, "--", *command])


def feed_text(cases):
    """What the implementation reads: the flat header, then one line per case."""
    return "\n".join([FLAT_HEADER] + [c.line for c in cases]) + "\n"


class SuiteCases:
    """Cases known before anything runs (`cases`, of `suite`), fed all at once."""
    idle = False
    buffered = None         # the output waiting to be graded is bounded by the cap alone

    def __init__(self, suite, cases):
        self.suite, self.cases = suite, list(cases)
        self.by_id = {case.id: case for case in self.cases}
        self.order = {case_id: n for n, case_id in enumerate(self.by_id, 1)}
        self.answered, self.duplicated = set(), set()
        self.skipped = self.regenerated = 0

    @property
    def asked(self):
        """The cases asked (a case listed twice is asked once)."""
        return len(self.by_id)

    def chunks(self):
        yield feed_text(self.cases)

    def claim(self, case_id):
        """(what the id is, its Case or None, its place among the cases asked)."""
        if case_id in self.order:
            if case_id in self.answered:
                if case_id in self.duplicated:
                    return REPEAT, None, 0
                self.duplicated.add(case_id)
                return DUPLICATE, None, 0
            self.answered.add(case_id)
            return ANSWER, self.by_id[case_id], self.order[case_id]
        if case_id in self.suite.cases:
            return NOT_ASKED, None, 0
        return (NO_CASE if "/" in case_id else GARBAGE), None, 0

    def fold_unanswered(self, report, output):
        """Every case asked and not answered: a failure of its family, unanswered."""
        for case_id, case in self.by_id.items():
            if case_id not in self.answered:
                report.add(Verdict(case, FAIL, None, "no answer", tags={"unanswered"}), self.order[case_id])
                output.unanswered.note(case_id)


class Serials:
    """A set of serials kept as sorted, disjoint runs [lo, hi]."""

    def __init__(self):
        self.lo, self.hi = [], []

    def __contains__(self, x):
        i = bisect.bisect_right(self.lo, x) - 1
        return i >= 0 and x <= self.hi[i]

    def add(self, x):
        i = bisect.bisect_right(self.lo, x) - 1
        if i >= 0 and x <= self.hi[i]:
            return
        left = i >= 0 and self.hi[i] == x - 1
        right = i + 1 < len(self.lo) and self.lo[i + 1] == x + 1
        if left and right:
            self.hi[i] = self.hi[i + 1]
            del self.lo[i + 1], self.hi[i + 1]
        elif left:
            self.hi[i] = x
        elif right:
            self.lo[i + 1] = x
        else:
            self.lo.insert(i + 1, x)
            self.hi.insert(i + 1, x)

    def gaps(self, n):
        """The runs (a, b) of 1 ... n that are not in the set."""
        start = 1
        for lo, hi in zip(self.lo, self.hi):
            if lo > n:
                break
            if lo > start:
                yield start, lo - 1
            start = max(start, hi + 1)
        if start <= n:
            yield start, n


class FreshCases:
    """`n` fresh cases of the families `mix` in turn at `seed`, drawn as they are written
    (the module's docstring); those that do not apply at `precision` are skipped."""
    idle = True
    buffered = 64           # blocks of output waiting to be graded: 4 MiB, whatever `n`

    def __init__(self, n, seed, mix, precision, window=WINDOW, keep=None):
        self.n, self.seed, self.mix, self.precision, self.window = n, seed, mix, precision, window
        self.keep = keep                  # case -> whether to give it (None: every one); --unit-directions
        self.left_out = 0                 # cases drawn and not given: `keep` said no
        self.names = {f.name for f in mix}
        self.pending = OrderedDict()      # id -> Case: written, not yet answered
        self.done = Serials()             # answered, or skipped (binary64 inputs at binary32)
        self.duplicated = Serials()       # answered more than once
        self.asked = 0                    # cases 1 ... asked have been drawn
        self.skipped = self.regenerated = 0
        self.lock = threading.Lock()

    def family(self, serial):
        return self.mix[(serial - 1) % len(self.mix)]

    def chunks(self):
        yield FLAT_HEADER + "\n"
        for serial in range(1, self.n + 1):
            case = fresh.case_object(self.family(serial), self.seed, serial)
            with self.lock:
                self.asked = serial
                if self.precision not in case.results:
                    self.done.add(serial)
                    self.skipped += 1
                    continue
                if self.keep is not None and not self.keep(case):
                    self.done.add(serial)
                    self.left_out += 1
                    continue
                self.pending[case.id] = case
                while len(self.pending) > self.window:
                    self.pending.popitem(last=False)
            yield case.line + "\n"

    def claim(self, case_id):
        """(what the id is, its Case or None, its serial)."""
        try:
            parsed = fresh.parse_id(case_id)
        except fresh.FreshError:
            parsed = None
        if parsed is None:
            return (NO_CASE if "/" in case_id else GARBAGE), None, 0
        family, seed, serial = parsed
        if not (seed == self.seed and family.name in self.names and 1 <= serial <= self.n
                and self.family(serial) is family):
            return NOT_ASKED, None, 0
        with self.lock:
            if serial > self.asked:
                return NOT_ASKED, None, 0
            if serial not in self.done:
                self.done.add(serial)
                case = self.pending.pop(case_id, None)
                if case is None:
                    case = fresh.case_object(family, seed, serial)
                    self.regenerated += 1
                return ANSWER, case, serial
        # answered before, or skipped (never asked): only the case itself says which
        case = fresh.case_object(family, seed, serial)
        if self.precision not in case.results or (self.keep is not None and not self.keep(case)):
            return NOT_ASKED, None, 0
        if serial in self.duplicated:
            return REPEAT, None, 0
        self.duplicated.add(serial)
        return DUPLICATE, None, 0

    def fold_unanswered(self, report, output):
        """Every case drawn and neither answered nor skipped: a failure of its family,
        unanswered, counted by arithmetic on the runs of serials (none is drawn again)."""
        m = len(self.mix)
        for a, b in self.done.gaps(self.asked):
            for j, family in enumerate(self.mix):
                # serials s in [a, b] with (s - 1) mod m == j
                k = (b - 1 - j) // m - (a - 2 - j) // m
                if k:
                    report.add_unanswered(family.name, k)
            for s in range(a, min(b, a + problems.EXAMPLES - 1) + 1):
                output.unanswered.note(fresh.fresh_id(self.family(s).name, self.seed, s))
        # the examples are noted above; the count is the report's
        output.unanswered.count = sum(row.unanswered for row in report.families.values())


class Session:
    """One grading: answer lines in (`read_line`), the Report out (`finish`)."""

    def __init__(self, source, precision, max_ulps=None, offline=False, report=None):
        self.source, self.precision, self.max_ulps, self.offline = source, precision, max_ulps, offline
        self.report = report or Report(precision, max_ulps=max_ulps)
        self.output = problems.Output()
        self.carried = digits.Carried()
        self.binary32 = diagnose.Binary32()
        self.answered = 0
        self.on_answer = None             # called after each answer graded (a progress line)

    def read_line(self, number, text):
        """Read one line of the implementation's output (`number`: its line number)."""
        stripped = text.strip()
        if not stripped or stripped.startswith("#"):
            return
        case_id = stripped.split(None, 1)[0]
        state, case, order = self.source.claim(case_id)
        if state == REPEAT:         # said once per case: a flood of them costs nothing more
            return
        words = stripped.split()
        example = problems.line_example(number, stripped)
        if state == NOT_ASKED:
            if not self.offline:
                self.output.not_asked.note(words[0])
        elif state == NO_CASE:
            self.output.unknown.note(example)
        elif state == GARBAGE:
            self.output.garbage.note(example)
        elif state == DUPLICATE:
            self.output.duplicated.note(words[0])
        elif state == ANSWER:
            here = self.carried.see(words)      # the digits of the answers graded
            answer = answer_protocol.parse(case.operation, words[1:], number, stripped)
            verdict = grade(case, answer, self.precision, self.max_ulps)
            shaped = diagnose.telling_binary32(case, answer, self.precision)
            self.binary32.see(shaped)
            if "malformed" in verdict.tags:
                self.output.malformed.note(f"{example}: {answer.problem}")
            if "nan" in verdict.tags:
                self.output.nan.note(case.id)
            if verdict.status == FAIL:
                if diagnose.binary32_explains(case, answer, self.precision, shaped):
                    verdict.diagnosable.add(diagnose.BINARY32)
                digits.explain_failure(verdict, case, answer, self.precision, here,
                                       self.carried.line_decimals)
            self.report.add(verdict, order)
            self.answered += 1
            if self.on_answer:
                self.on_answer(self)

    def finish(self, reproduce=None, interrupted=False):
        """The Report: the unanswered cases folded in, the digit count, the output's problems
        (`reproduce(id)`: the command that runs a case again, if one ran; `interrupted`: the
        user stopped the run, and the cases not answered are not counted, as not run)."""
        report = self.report
        report.interrupted = interrupted
        if not interrupted:
            self.source.fold_unanswered(report, self.output)
        digits.diagnose_answers(report, self.carried, self.precision, [self.binary32.diagnosis()])
        report.output_problems = self.output.problems(reproduce)
        report.skipped = self.source.skipped
        return report


def _suite_report(suite, precision, source, max_ulps, keep_verdicts):
    return Report(precision, source, max_ulps, keep_verdicts=keep_verdicts,
                  suite_version=suite.suite_version, generator_version=suite.generator_version,
                  vectors_digest=suite.digest)


def grade_text(suite, cases, precision, text, source, offline=False, max_ulps=None,
               keep_verdicts=True):
    """The Report on answer `text` for `cases` of `suite` (`source`: what the text is, for the
    title; `offline`: a results file, whose answers to cases not asked are no problem;
    `max_ulps`: the strict grade's bound; `keep_verdicts`: keep every Verdict).  `text` may
    be bytes, as a results file is read: its encoding is then told from its first bytes
    (conformance/runner/text.py), and a byte-order mark or UTF-16 is said."""
    session = Session(SuiteCases(suite, cases), precision, max_ulps, offline,
                      _suite_report(suite, precision, source, max_ulps, keep_verdicts))
    if isinstance(text, bytes):
        text, session.output.found = output_text.decode(text)
    for number, line in enumerate(text.splitlines(), 1):
        session.read_line(number, line)
    return session.finish()


def grade_command(suite, cases, precision, command, timeout, save_answers=None, max_ulps=None,
                  prog=PROG, vectors=None, keep_verdicts=True):
    """Run `command` on `cases` of `suite` and grade it: the Report (`save_answers`: a file
    to keep its standard output in; `vectors`: the directory the cases came from, named in
    the commands that run a case again, None for the committed vectors)."""
    session = Session(SuiteCases(suite, cases), precision, max_ulps,
                      report=_suite_report(suite, precision, "", max_ulps, keep_verdicts))
    again = lambda case_id: reproduce(case_id, precision, command, max_ulps, prog, vectors)
    with progress(session.source.asked, command[0], "answer") as bar:
        session.on_answer = lambda s: bar.update(1)
        run = run_command(session, command, timeout, keep_output=bool(save_answers), reproduce=again)
    if save_answers:
        try:
            write_atomically(save_answers, run.output.decode("utf-8", errors="replace"),
                             make_parents=False)
        except OSError as exc:
            print(f"warning: cannot save the answers to {save_answers}: {exc}", file=sys.stderr)
    session.report.source = f"command: {shlex.join(command)} ({run.seconds:.2f} s)"
    return session.report


def soak(n, seed, mix, precision, command, timeout=300.0, max_ulps=None, prog=PROG,
         window=WINDOW, keep=KEPT, show_progress=True, source=None):
    """Stream `n` fresh cases of the families `mix` at `seed` to `command` and grade each answer
    as it arrives: the Report (`keep`: the failures kept per family; `source`: a FreshCases
    to use instead of a new one)."""
    cases = source or FreshCases(n, seed, mix, precision, window)
    report = Report(precision, max_ulps=max_ulps, keep=keep, suite_version=SUITE_VERSION,
                    generator_version=GENERATOR_VERSION, vectors_digest="(fresh cases)")
    session = Session(cases, precision, max_ulps, report=report)
    again = lambda case_id: reproduce(case_id, precision, command, max_ulps, prog)
    with progress(n, f"soak {command[0]}", "case", enabled=show_progress) as bar:
        def moved(s):
            if s.report.failures:
                bar.desc = f"soak {command[0]} ({s.report.failures} failed)"
            bar.update(s.answered + cases.skipped + cases.left_out - bar.done)
        session.on_answer = moved
        run = run_command(session, command, timeout, reproduce=again, wanted=n)
    rate = session.answered / run.seconds if run.seconds else 0.0
    report.source = (f"{n} fresh cases of {len(mix)} families in turn, seed {seed}, command: "
                     f"{shlex.join(command)} ({run.seconds:.2f} s, {rate:.0f} cases/s)")
    report.fresh = {"cases": n, "seed": seed, "families": [f.name for f in mix],
                    "regenerated": cases.regenerated}
    if run.start_error:
        return report
    notes = [f"{cases.skipped} cases skipped (binary64 inputs)"] if cases.skipped else []
    if cases.regenerated:
        notes.append(f"{cases.regenerated} drawn again from their ids (answered after "
                     f"{window} more cases were written)")
    if cases.asked < n and not report.run_problems and not report.interrupted:
        report.run_problems.append(f"the soak stopped after drawing {cases.asked} of {n} cases")
    report.notes = ["; ".join(notes)] if notes else []
    return report


def run_command(session, command, timeout, keep_output=False, reproduce=None, wanted=None):
    """Run `command` fed by the session's source, each answer line read by the session: the
    process.Run, the session's report finished with what went wrong."""
    source = session.source
    cap = problems.output_cap(wanted or source.asked)
    run = process.run(command, source.chunks(), session.read_line, timeout, cap, idle=source.idle,
                      keep_output=keep_output, buffered=source.buffered)
    session.output.found = run.found
    report = session.finish(reproduce if not run.start_error else None, run.interrupted)
    report.stderr, report.stderr_bytes = run.stderr, run.stderr_bytes
    report.started = not run.start_error
    report.reproduce = reproduce
    report.run_problems = problems.run_problems(run, session.answered, source.asked, command,
                                                timeout, cap, idle=source.idle)
    return run


INTERRUPTED = 130
"""The exit status of a run stopped by Ctrl-C: the shell's for a process ended by SIGINT."""


def exit_status(report):
    """0: every case passed or was acceptable and the run was clean; 1: not; 2: the command
    could not be started (a usage problem, not a failure); INTERRUPTED: Ctrl-C stopped it."""
    if report.interrupted:
        return INTERRUPTED
    if not report.started:
        return 2
    return 0 if report.ok else 1

"""python -m conformance run --soak N: N fresh cases streamed to the implementation, each graded
as its answer arrives.

The cases are fresh draws (conformance/generator/fresh.py) of the families
asked for, or of every drawable one, mixed in turn: case SERIAL is drawn from
family number (SERIAL - 1) mod (number of families), and its id
(sphere/far-sphere/s42-17) regenerates it alone.  One thread draws each case
and writes its line to the command's standard input, another reads the
answer lines and grades each with the one grader (grading.grade, through
suite.grade) as it arrives; neither waits for the other, so neither pipe can
fill and deadlock.

Memory does not grow with N: a case is kept from the writing of its line to
the reading of its answer in a window of WINDOW cases; a case that left the
window (a program that reads all its input before it answers) is drawn
again from its id.  What is kept of the answers is a set of serials as runs
(one run when the answers come in order), the counts per family, and the
first LISTED failures.

At the end: the counts per family, and for each failure (the first SHOWN)
the one command that reproduces it,

    python -m conformance run --case sphere/far-sphere/s42-17 --precision binary32 -- CMD
"""
import bisect
import json
import shlex
import subprocess
import sys
import threading
import time
import traceback
from collections import Counter, OrderedDict

from .. import __version__ as SUITE_VERSION
from ..files import write_atomically
from ..generator import GENERATOR_VERSION, fresh
from ..progress import progress
from ..suite import ACCEPTABLE, FAIL, FLAT_HEADER, PASS
from . import answers as answer_protocol
from . import process
from .grading import grade
from .report import shorten, stderr_tail

WINDOW = 2048
"""Cases kept between writing a line and reading its answer; an answer after that regenerates."""
SHOWN = 20
"""Failures printed, each with its command; the rest are counted."""
LISTED = 1000
"""Failures kept for --json."""
COLUMNS = (PASS, ACCEPTABLE, FAIL, "skipped")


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


class Noted:
    """A count and the first few examples of one kind of protocol problem."""

    def __init__(self):
        self.count, self.examples = 0, []

    def note(self, example):
        self.count += 1
        if len(self.examples) < 3:
            self.examples.append(example)

    def __str__(self):
        return "; ".join(map(str, self.examples)) + (" ..." if self.count > 3 else "")


def reproduce(case_id, precision, command, max_ulps=None, prog="python -m conformance"):
    """The command that runs the one case `case_id` again (`prog`: the checker as the user
    runs it)."""
    strict = [] if max_ulps is None else ["--max-ulps", f"{max_ulps:g}"]
    return prog + " " + shlex.join(["run", "--case", case_id, "--precision", precision,
                                    *strict, "--", *command])


class Soak:
    def __init__(self, n, seed, mix, precision, command, timeout=300.0, max_ulps=None,
                 window=WINDOW, prog="python -m conformance"):
        self.n, self.seed, self.mix, self.precision, self.prog = n, seed, mix, precision, prog
        self.command, self.timeout, self.max_ulps, self.window = command, timeout, max_ulps, window
        self.names = {f.name for f in mix}
        self.tally = {f.name: Counter() for f in mix}
        self.failed, self.failures = 0, []
        self.pending = OrderedDict()      # id -> Case: written, not yet answered
        self.done = Serials()             # answered, or skipped (binary64 inputs at binary32)
        self.asked = 0                    # cases 1 ... asked have been drawn
        self.graded = self.skipped = 0
        self.regenerated = 0
        self.not_asked, self.garbage, self.duplicates = Noted(), Noted(), Noted()
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.last = time.monotonic()      # when either side last moved
        self.stopped_reading = self.timed_out = self.flooded = False
        self.start_error, self.status, self.seconds = "", None, 0.0
        self.stderr, self.stderr_bytes = bytearray(), 0    # its tail, as `run` keeps it
        self.internal_error = ""          # a bug of ours (a draw or the grader raised)
        self.unanswered, self.unanswered_ids = 0, []

    def family(self, serial):
        return self.mix[(serial - 1) % len(self.mix)]

    # -- the two sides of the pipe --------------------------------------------

    def _write(self, stdin):
        try:
            stdin.write((FLAT_HEADER + "\n").encode())
            for serial in range(1, self.n + 1):
                if self.stop.is_set():
                    break
                family = self.family(serial)
                case = fresh.case_object(family, self.seed, serial)
                with self.lock:
                    self.asked = serial
                    if self.precision not in case.results:
                        self.done.add(serial)
                        self.tally[family.name]["skipped"] += 1
                        self.skipped += 1
                        continue
                    self.pending[case.id] = case
                    while len(self.pending) > self.window:
                        self.pending.popitem(last=False)
                stdin.write((case.line + "\n").encode())
                stdin.flush()          # at once: the command may answer before it reads more
                self.last = time.monotonic()
        except (BrokenPipeError, OSError, ValueError):
            self.stopped_reading = True
        except Exception:
            self.internal_error = traceback.format_exc()
        finally:
            try:
                stdin.close()
            except OSError:
                pass

    def _read(self, stdout, proc):
        cap = 4 * self.n + 10000          # lines: far more than any answers need (spec/11)
        number = 0
        while True:
            raw = stdout.readline(1 << 16)
            if not raw:
                return
            number += 1
            self.last = time.monotonic()
            if number > cap:
                self.flooded = True
                process.kill(proc)
                return
            text = raw.decode("utf-8", errors="replace").strip()
            if text and not text.startswith("#"):
                words = text.split()
                try:
                    self._answer(words[0], words[1:], number, text)
                except Exception:
                    self.internal_error = traceback.format_exc()
                    self.stop.set()
                    process.kill(proc)
                    return

    def _drain(self, stream):
        """Standard error, read to the end and never graded: its last STDERR_KEPT bytes kept."""
        while block := stream.read1(65536):
            self.stderr_bytes += len(block)
            self.stderr.extend(block)
            del self.stderr[:-process.STDERR_KEPT]

    def _answer(self, case_id, fields, number, text):
        try:
            parsed = fresh.parse_id(case_id)
        except fresh.FreshError:
            parsed = None
        if parsed is None or not self._ours(*parsed):
            (self.not_asked if "/" in case_id else self.garbage).note(f"line {number} '{shorten(text, 80)}'")
            return
        family, seed, serial = parsed
        with self.lock:
            if serial > self.asked:
                case, state = None, "not asked"
            elif serial in self.done:
                case, state = None, "done"
            else:
                case, state = self.pending.pop(case_id, None), "open"
                self.done.add(serial)
        if state == "not asked":
            self.not_asked.note(f"line {number} '{shorten(text, 80)}'")
            return
        if state == "done":
            # answered before, or skipped (never asked): only the case itself says which
            again = fresh.case_object(family, seed, serial)
            (self.duplicates if self.precision in again.results else self.not_asked).note(case_id)
            return
        if case is None:
            case = fresh.case_object(family, seed, serial)
            self.regenerated += 1
        answer = answer_protocol.parse(case.operation, fields, number, text)
        verdict = grade(case, answer, self.precision, self.max_ulps)
        with self.lock:
            self.graded += 1
            self.tally[family.name][verdict.status] += 1
            if verdict.status == FAIL:
                self.failed += 1
                if len(self.failures) < LISTED:
                    self.failures.append(self._failure(verdict))

    def _ours(self, family, seed, serial):
        return (seed == self.seed and family.name in self.names and 1 <= serial <= self.n
                and self.family(serial) is family)

    def _failure(self, verdict):
        case = verdict.case
        return {"id": case.id, "family": case.group, "reason": verdict.reason,
                "answer": verdict.answer.text if verdict.answer else None,
                "multiple": _finite(verdict.multiple), "ulps": _finite(verdict.ulps),
                "reproduce": self.reproduce(case.id)}

    def reproduce(self, case_id):
        return reproduce(case_id, self.precision, self.command, self.max_ulps, self.prog)

    # -- the run --------------------------------------------------------------

    def run(self, show_progress=True):
        """Run the soak (a progress line on standard error if it is a terminal): self."""
        label = f"soak {self.command[0]}"
        with progress(self.n, label, "case", enabled=show_progress) as bar:
            self._run(bar, label)
        return self

    def _run(self, bar, label):
        started = time.monotonic()
        try:
            proc = subprocess.Popen(self.command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, start_new_session=True)
        except (OSError, ValueError) as exc:
            self.start_error = str(exc)
            return
        try:
            threads = [threading.Thread(target=self._write, args=(proc.stdin,), daemon=True),
                       threading.Thread(target=self._read, args=(proc.stdout, proc), daemon=True),
                       threading.Thread(target=self._drain, args=(proc.stderr,), daemon=True)]
            for thread in threads:
                thread.start()
            self.last = time.monotonic()
            reader = threads[1]
            while reader.is_alive():
                reader.join(0.25)
                if self.failed:
                    bar.desc = f"{label} ({self.failed} failed)"
                bar.update(self.graded + self.skipped - bar.done)
                if time.monotonic() - self.last > self.timeout:
                    self.timed_out = True
                    break
        except KeyboardInterrupt:   # Ctrl-C reaches us alone (its own session): take it down too
            self.stop.set()
            process.kill(proc)
            raise
        self.stop.set()
        if self.timed_out:
            process.kill(proc)
        try:
            proc.wait(timeout=max(1.0, self.timeout - (time.monotonic() - self.last)))
        except subprocess.TimeoutExpired:
            self.timed_out = True
            process.kill(proc)
            proc.wait()
        for thread in threads:
            thread.join(timeout=5)
        self.status = proc.returncode
        self.seconds = time.monotonic() - started
        self._count_unanswered()

    def _count_unanswered(self):
        """Every case asked and neither answered nor skipped counts as failed: unanswered."""
        self.unanswered, self.unanswered_ids = 0, []
        m = len(self.mix)
        for a, b in self.done.gaps(self.asked):
            for j, family in enumerate(self.mix):
                # serials s in [a, b] with (s - 1) mod m == j
                k = (b - 1 - j) // m - (a - 2 - j) // m
                self.tally[family.name][FAIL] += k
                self.tally[family.name]["unanswered"] += k
                self.unanswered += k
            for s in range(a, min(b, a + 3) + 1):
                if len(self.unanswered_ids) < 3:
                    self.unanswered_ids.append(fresh.fresh_id(self.family(s).name, self.seed, s))

    # -- the verdict ----------------------------------------------------------

    def problems(self):
        out = []
        so_far = f"after {self.graded} answers to {self.asked} cases"
        if self.internal_error:
            out.append(f"the soak itself failed (a bug in the runner or the generator, not in "
                       f"the command):\n{self.internal_error}")
        if self.start_error:
            out.append(f"could not start {self.command[0]!r}: {self.start_error}")
        if self.timed_out:
            out.append(f"neither read a case nor wrote an answer for {self.timeout:g} s, and was "
                       f"killed, {so_far} (--timeout SECONDS)")
        elif self.flooded:
            out.append(f"printed far more lines than there are cases and was stopped, {so_far}")
        elif process.describe_status(self.status):
            out.append(f"{process.describe_status(self.status)} {so_far}")
        if self.stopped_reading and self.asked < self.n:
            out.append(f"stopped reading its standard input after {self.asked} of {self.n} cases")
        elif self.asked < self.n and not self.start_error:
            out.append(f"the soak stopped after drawing {self.asked} of {self.n} cases")
        if self.unanswered:
            out.append(f"{self.unanswered} cases got no answer: {', '.join(self.unanswered_ids)}"
                       f"{' ...' if self.unanswered > 3 else ''}; the first again: "
                       f"{self.reproduce(self.unanswered_ids[0])}")
        for noted, what in ((self.not_asked, "answers for cases that were not asked"),
                            (self.garbage, "lines that are no answer (no case id first)"),
                            (self.duplicates, "cases answered more than once (the first graded)")):
            if noted.count:
                out.append(f"{noted.count} {what}: {noted}")
        return out

    @property
    def ok(self):
        return not self.failed and not self.problems()

    def totals(self):
        total = Counter()
        for row in self.tally.values():
            total.update(row)
        return total

    def render(self):
        total = self.totals()
        rate = self.graded / self.seconds if self.seconds else 0.0
        strict = f", --max-ulps {self.max_ulps:g}" if self.max_ulps is not None else ""
        out = [f"scenery soak at {self.precision}{strict}: {self.n} fresh cases, seed {self.seed}, "
               f"{len(self.mix)} families in turn (suite {SUITE_VERSION}, generator "
               f"{GENERATOR_VERSION}), command: {shlex.join(self.command)} "
               f"({self.seconds:.2f} s, {rate:.0f} cases/s)"]
        problems = self.problems()
        out += [f"  ! {p}" for p in problems]
        out += stderr_tail(self.stderr.decode("utf-8", errors="replace"), self.stderr_bytes)
        out.append(f"  {self.graded} answers graded"
                   + (f"; {total['skipped']} cases skipped (binary64 inputs)" if total["skipped"] else "")
                   + (f"; {self.regenerated} drawn again from their ids" if self.regenerated else ""))
        width = max(len(name) for name in [*self.tally, "family"])
        out += ["", f"{'family':<{width}}" + "".join(f"{c:>11}" for c in COLUMNS)]
        for name, row in self.tally.items():
            out.append(f"{name:<{width}}" + "".join(f"{row[c]:>11}" for c in COLUMNS)
                       + ("  <-- FAIL" if row[FAIL] else ""))
        out.append(f"{'total':<{width}}" + "".join(f"{total[c]:>11}" for c in COLUMNS))
        if self.failures:
            out += ["", f"Failures, each with the command that runs it again:"]
            for failure in self.failures[:SHOWN]:
                out.append(f"  {failure['id']}: {shorten(failure['reason'], 200)}")
                out.append(f"    {failure['reproduce']}")
            if self.failed > SHOWN:
                out.append(f"  ... and {self.failed - SHOWN} more (--json FILE lists the first "
                           f"{LISTED})")
        out.append("")
        counts = f"{total[PASS]} passed, {total[ACCEPTABLE]} acceptable, {total[FAIL]} failed"
        if self.unanswered:
            counts += f" ({self.unanswered} of them unanswered)"
        if self.ok:
            out.append(f"PASS: {counts}.")
        else:
            out.append(f"FAIL: {counts}" + ("; the run was not clean (! above)" if problems else "")
                       + ".")
        return "\n".join(out) + "\n"

    def as_dict(self):
        return {"soak": self.n, "seed": self.seed, "precision": self.precision,
                "command": self.command, "max_ulps": self.max_ulps, "ok": self.ok,
                "seconds": self.seconds, "graded": self.graded,
                "regenerated": self.regenerated,
                "families": {name: {c: row[c] for c in (*COLUMNS, "unanswered")}
                             for name, row in self.tally.items()},
                "suite_version": SUITE_VERSION, "generator_version": GENERATOR_VERSION,
                "problems": self.problems(), "failed": self.failed,
                "stderr": {"bytes": self.stderr_bytes,
                           "tail": self.stderr.decode("utf-8", errors="replace")},
                "failures_listed": f"the first {LISTED}", "failures": self.failures}


def soak(n, seed, mix, precision, command, timeout=300.0, max_ulps=None, json_path=None,
         out=None, window=WINDOW, prog="python -m conformance"):
    """Run the soak and print its summary: the exit status (0 clean, 1 not, 2 for a
    command that cannot start or a --json that cannot be written)."""
    out = out or sys.stdout
    run = Soak(n, seed, mix, precision, command, timeout, max_ulps, window, prog).run()
    out.write(run.render())
    if json_path:
        try:
            write_atomically(json_path, json.dumps(run.as_dict(), indent=1) + "\n", make_parents=False)
        except OSError as exc:
            print(f"error: cannot write the JSON report {json_path}: {exc}", file=sys.stderr)
            return 2
    if run.start_error:         # as for run: a command that cannot start is a usage problem
        return 2
    return 0 if run.ok else 1


def _finite(x):
    return x if x is None or x == x and abs(x) != float("inf") else str(x)



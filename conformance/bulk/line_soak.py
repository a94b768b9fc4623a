"""The line protocol at bulk speed: `scenery run --soak N --bulk -- COMMAND`.

The same soak as the runner's (conformance/runner/session.py: the command reads
case lines on its standard input and writes one answer line per case, spec/09)
with the cases drawn as the bulk checker draws them and graded as it grades
them: blocks of BLOCK bulk cases (ids OPERATION/FAMILY/pSEED-SERIAL) are
drawn as columns (api.draw: the fast path, the exact generator where it
cannot settle a case), written as their flat lines (lines.case_lines), and
each block, once all its answers are read, is graded on arrays (grade.fold:
every failure by the runner itself, its case built again from its id).  The
families asked for share the N cases, a block of each in turn.

What the runner's soak says of the output — answers for cases not asked, ids
that are no case, lines with no id, cases answered twice or never — is said
here too, in the same words, and so is what the digits of the lines explain:
the report is the runner's (tests/test_bulk_line_soak.py).
"""
import shlex
import threading
from dataclasses import dataclass

import numpy as np

from .. import operations
from ..generator import fresh
from ..runner import answers as answer_protocol
from ..runner import digits, problems, process
from ..suite import FLAT_HEADER
from . import api, grade
from .columns import rows_of
from .lines import case_lines

BLOCK = 4096
"""Cases drawn, written and graded together: 4,096 at about 1 KiB each, whatever N."""
KEPT_BLOCKS = 16
"""Pending blocks whose columns are kept; an older one keeps its answers alone and is drawn
again when its last answer arrives (a command that reads all its input first, or leaves
cases unanswered, costs its answers' memory, not its cases')."""


@dataclass
class _Block:
    columns: object          # columns.Columns of its cases
    answers: list            # operations.Answer per row, None until answered
    digits: list             # per row, (the most digits its line carries, the decimals its
    #                          numbers share): what explains a failure by its digits
    left: int                # rows not yet answered


class BulkLines:
    """`n` bulk cases of `families` at `seed`, shared out in blocks, each graded once all its
    answers are in (a source for process.run: `chunks` the input, `read_line` each answer)."""
    idle = True              # the timeout is the longest the command may neither read nor write
    buffered = 64            # blocks of output waiting to be read: 4 MiB

    def __init__(self, n, seed, families, precision, max_ulps=None, keep=None, block=BLOCK):
        self.n, self.seed, self.families, self.precision = n, seed, families, precision
        self.block = block
        share, extra = divmod(n, len(families))
        self.counts = {f: share + (i < extra) for i, f in enumerate(families)}
        self.state = grade.State(precision, max_ulps, keep)
        self.carried = digits.Carried()     # the digits of every answer line read
        self.pending = {}        # (family, first serial) -> _Block: written, not all answered
        self.duplicated = set()  # (family, serial) answered more than once: said once each
        self.drawn = {f: 0 for f in families}   # serials 1 ... drawn[f] have been written
        self.asked = self.answered = 0
        self.lock = threading.Lock()
        self.on_answer = None    # called with the source after each answer is read (progress)

    def chunks(self):
        yield FLAT_HEADER + "\n"
        first = 1
        while any(self.drawn[f] < self.counts[f] for f in self.families):
            for family in self.families:
                size = min(self.block, self.counts[family] - first + 1)
                if size <= 0:
                    continue
                cols = api.draw(family, size, self.seed, self.precision, start=first)
                with self.lock:
                    self.pending[family, first] = _Block(cols, [None] * size, [None] * size, size)
                    self.drawn[family] = first + size - 1
                    self.asked += size
                    kept = [b for b in self.pending.values() if b.columns is not None]
                    for old in kept[:-KEPT_BLOCKS]:      # the oldest first (insertion order)
                        old.columns = None
                yield "\n".join(case_lines(cols)) + "\n"
            first += self.block

    def read_line(self, number, text):
        """Read one line of the command's output (`number`: its line number)."""
        stripped = text.strip()
        if not stripped or stripped.startswith("#"):
            return
        words = stripped.split()
        output = self.state.output
        try:
            parsed = fresh.parse_id(words[0])
        except fresh.FreshError:
            parsed = None
        if parsed is None:
            if "/" in words[0]:
                output.unknown.note(problems.line_example(number, stripped))
            else:
                output.garbage.note(problems.line_example(number, stripped))
            return
        drawn, seed, serial = parsed
        family = drawn.name
        if seed != self.seed or family not in self.counts or not isinstance(drawn, fresh.Bulk):
            output.not_asked.note(words[0])
            return
        first = (serial - 1) // self.block * self.block + 1
        with self.lock:
            if serial > self.drawn[family] or serial > self.counts[family]:
                output.not_asked.note(words[0])
                return
            block = self.pending.get((family, first))
            row = serial - first
            if block is None or block.answers[row] is not None:
                if (family, serial) not in self.duplicated:     # said once a case, as the runner
                    self.duplicated.add((family, serial))
                    output.duplicated.note(words[0])
                return
            operation = drawn.operation
            here = self.carried.see(words)
            block.digits[row] = here, self.carried.line_decimals
            block.answers[row] = answer_protocol.parse(operation, words[1:], number, stripped)
            block.left -= 1
            self.answered += 1
            if not block.left:
                del self.pending[family, first]
                self._fold(self._columns(family, first, block), block.answers, block.digits)
        if self.on_answer:
            self.on_answer(self)

    def _columns(self, family, first, block):
        """The block's Columns: kept, or drawn again (the same arrays: a draw is a function of
        its family, seed, serials and precision)."""
        if block.columns is None:
            block.columns = api.draw(family, len(block.answers), self.seed, self.precision,
                                     start=first)
        return block.columns

    def _fold(self, cols, answers, shown):
        """Grade a block's `answers` (Answer per row) with `shown` (the digits of each line)."""
        columns = operations.answer_columns(cols.operation, answers)
        arrays = {name: np.frombuffer(c, dtype=np.float64 if c.typecode == "d" else np.int64)
                  for name, c in columns.items()}

        def explain(verdict, case, answer, row):
            digits.explain_failure(verdict, case, answer, self.precision, *shown[row])
        grade.fold(cols, arrays, self.state, answer_of=answers.__getitem__, explain=explain)

    def finish(self, interrupted=False):
        """Fold the blocks not wholly answered: their answered rows graded, and (unless the
        run was interrupted: then the cases not answered are not counted, as not run) the
        others each a failure of its family, unanswered."""
        output = self.state.output
        for (family, first), block in sorted(self.pending.items()):
            answered = [i for i, a in enumerate(block.answers) if a is not None]
            if answered:
                cols = self._columns(family, first, block)
                self._fold(rows_of(cols, answered), [block.answers[i] for i in answered],
                           [block.digits[i] for i in answered])
            if interrupted:
                continue
            missing = [i for i, a in enumerate(block.answers) if a is None]
            self.state.report.add_unanswered(family, len(missing))
            for i in missing[:problems.EXAMPLES - len(output.unanswered.examples)]:
                output.unanswered.note(fresh.bulk_id(family, self.seed, first + i))
        self.pending.clear()
        # the examples are noted above; the count is the report's
        output.unanswered.count = sum(row.unanswered for row in self.state.report.families.values())


def soak(n, seed, families, precision, command, timeout=300.0, max_ulps=None, keep=None,
         reproduce=None, show_progress=True):
    """Stream `n` bulk cases of `families` ('operation/family' names of fresh.BULK) at `seed`
    to `command`, graded in blocks: the runner's Report."""
    from ..progress import progress
    source = BulkLines(n, seed, families, precision, max_ulps, keep)
    cap = problems.output_cap(n)
    with progress(n, f"soak {command[0]}", "case", enabled=show_progress) as bar:
        def moved(s):
            if s.answered - bar.done >= 1024 or s.answered == n:     # a drawing per 1,024
                bar.update(s.answered - bar.done)
        source.on_answer = moved
        run = process.run(command, source.chunks(), source.read_line, timeout, cap, idle=True,
                          buffered=source.buffered)
    source.state.output.found = run.found
    source.finish(run.interrupted)
    rate = source.answered / run.seconds if run.seconds else 0.0
    report = source.state.render(
        f"{n} bulk cases of {len(families)} families, seed {seed}, command: "
        f"{shlex.join(command)} ({run.seconds:.2f} s, {rate:.0f} cases/s)",
        reproduce if not run.start_error else None, carried=source.carried)
    report.fresh = {"cases": n, "seed": seed, "families": list(families), "regenerated": 0}
    report.interrupted = run.interrupted
    report.stderr, report.stderr_bytes = run.stderr, run.stderr_bytes
    report.started = not run.start_error
    report.run_problems = problems.run_problems(run, source.answered, source.asked, command,
                                                timeout, cap, idle=True)
    return report

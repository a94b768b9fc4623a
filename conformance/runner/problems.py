"""What went wrong besides the answers' values: with the run itself, and with the output.

Written once for `run`, `grade` and `run --soak` (conformance/runner/session.py):
`run_problems` says what stopped the command or how it ended, `Output`
counts what was wrong with its lines as they are read (each kind with its
first few examples, so that a soak of any length keeps a few lines), and
`Output.problems` says it.
"""
from . import process
from .report import shorten
from .text import escape

OUTPUT_CAP_PER_CASE = 1000
OUTPUT_CAP_FLOOR = 16 << 20
"""What a command may write to its standard output: enough for any honest answers, not
endless output (spec/11, 'Limits')."""
EXAMPLES = 3        # examples kept and shown of each kind of problem


def output_cap(cases):
    """The bytes of standard output allowed for `cases` cases."""
    return max(OUTPUT_CAP_FLOOR, OUTPUT_CAP_PER_CASE * cases)


class Noted:
    """A count and the first EXAMPLES examples of one kind of problem."""

    def __init__(self):
        self.count, self.examples = 0, []

    def note(self, example):
        self.count += 1
        if len(self.examples) < EXAMPLES:
            self.examples.append(example)

    def __str__(self):
        """The examples, what a terminal would hide in them escaped (text.escape)."""
        return "; ".join(escape(str(e)) for e in self.examples) + (" ..." if self.count > EXAMPLES else "")


class Output:
    """The problems of the output, counted as its lines are read."""

    def __init__(self):
        self.not_asked = Noted()     # answers for cases of the suite (or fresh ids) not asked
        self.unanswered = Noted()    # cases asked and never answered
        self.malformed = Noted()     # answers that are not of the documented shape
        self.unknown = Noted()       # answers for ids that are no case
        self.garbage = Noted()       # lines with no case id first
        self.duplicated = Noted()    # cases answered more than once
        self.nan = Noted()           # answers with a NaN
        self.found = None            # what its first bytes say of its encoding (text.detect)

    def problems(self, reproduce=None):
        """The lines, one per kind, in the order a reader fixes them; `reproduce(id)`, if
        given, is the command that runs a case again, said for the first unanswered one."""
        out = [self.found] if self.found else []       # first: it explains the lines below
        if self.not_asked.count:
            out.append(f"{self.not_asked.count} answers for cases that were not asked: {self.not_asked}")
        if self.unanswered.count:
            again = (f"; the first again: {reproduce(self.unanswered.examples[0])}"
                     if reproduce else "")
            out.append(f"{self.unanswered.count} cases got no answer: {self.unanswered}{again}")
        if self.malformed.count:
            out.append(f"{self.malformed.count} malformed answers (graded as failures): {self.malformed}")
        if self.unknown.count:
            out.append(f"{self.unknown.count} answers for ids that are no case: {self.unknown}")
        if self.garbage.count:
            out.append(f"{self.garbage.count} lines that are no answer (no case id first): {self.garbage}")
        if self.duplicated.count:
            out.append(f"{self.duplicated.count} cases answered more than once (the first answer is "
                       f"graded): {self.duplicated}")
        if self.nan.count:
            out.append(f"{self.nan.count} answers contain NaN: {self.nan}")
        return out


def line_example(number, text):
    """How a problem line shows one line of the output."""
    return f"line {number} '{shorten(text)}'"


def run_problems(run, answered, asked, command, timeout, cap, idle=False):
    """What went wrong with the run itself (process.Run `run`, `answered` of the `asked`
    cases): a failure of ours first, then what stopped the command, else how it ended if
    not well, else that it answered nothing or stopped reading.  Each of the command's
    explains the ones after it, so the first that applies is said alone: a list of at most
    two lines, empty for a clean run.  `idle`: `timeout` was the longest the command could
    neither read nor write (a soak), not the whole run's."""
    out = []
    if run.internal_error:
        out.append(f"the session itself failed (a bug in the runner or the generator, not in "
                   f"the command):\n{run.internal_error}")
    so_far = f"after answering {answered} of {asked} cases"
    if run.start_error:
        return out + [f"could not start {command[0]!r}: {run.start_error}"]
    if run.interrupted:
        return out + [f"interrupted (Ctrl-C) and stopped {so_far}; the cases not answered "
                      f"are not counted"]
    if run.timed_out:
        what = (f"neither read a case nor wrote an answer for {timeout:g} s" if idle
                else f"timed out after {timeout:g} s")
        return out + [f"{what} and was killed, {so_far} (the limit: --timeout SECONDS)"]
    if run.truncated:
        return out + [f"wrote more than {cap} bytes to standard output and was stopped, {so_far} "
                      f"(the cap: {OUTPUT_CAP_PER_CASE} bytes per case, at least "
                      f"{OUTPUT_CAP_FLOOR >> 20} MiB)"]
    if process.describe_status(run.status):
        return out + [f"{process.describe_status(run.status)} {so_far}"]
    if run.internal_error:
        return out
    if not answered:
        return [f"exited with status 0 without answering any of the {asked} cases"]
    if run.stopped_reading and answered < asked:
        return [f"stopped reading its standard input before the last case, {so_far}"]
    return []

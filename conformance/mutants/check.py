"""Grade the reference and the mutants through the runner's grading, in one process.

The answers come from the Python client's adapter (conformance/clients/python),
line by line, so this is `python -m conformance run -- python -m
conformance.mutants.client NAME` without a subprocess per variant.
"""
from ..progress import progress as show_progress
from ..runner import session
from . import MUTANTS
from .compiled import build


def answer_lines(answer, cases):
    """{case id: the answer line `answer` (line -> answer line) gives}, as the client would print them."""
    lines = {}
    for case in cases:
        try:
            lines[case.id] = answer(case.line)
        except Exception as exc:   # a mutant may break deeper than a ValueError: that case fails
            lines[case.id] = f"{case.id} crashed:{type(exc).__name__}"
    return lines


def report_for(answer, suite, cases, precision, label, lines=None):
    """The runner's Report for `answer` on `cases` (or for its answer `lines`, given)."""
    lines = answer_lines(answer, cases) if lines is None else lines
    return session.grade_text(suite, cases, precision, "\n".join(lines.values()) + "\n", label,
                          offline=False)


def failed_ids(report):
    return {v.case.id for v in report.failed}


def catches(suite, precision, cases=None, mutants=None, progress=False):
    """(the reference's Report, {mutant name: [ids of the cases it fails and the reference passes]}).

    The reference is compiled for `precision` as the mutants are; `cases`
    defaults to every case of the suite at `precision`, `mutants` to all.
    """
    cases = suite.select(precision) if cases is None else cases
    reference = report_for(build(precision).answer, suite, cases, precision,
                           f"the reference at {precision}")
    passed = [c for c in cases if c.id not in failed_ids(reference)]
    variants = list(MUTANTS.values() if mutants is None else mutants)
    variants = show_progress(variants, f"mutants at {precision}", "mutant", enabled=progress)
    caught = {}
    for mutant in variants:
        report = report_for(mutant.build(precision).answer, suite, passed, precision,
                            f"mutant {mutant.name} at {precision}")
        caught[mutant.name] = [v.case.id for v in report.failed]
    return reference, caught

"""Grade the reference and its variants through the runner's grading, in one process.

The answers come from the Python client's adapter (conformance/clients/python),
line by line, so this is `python -m conformance run -- python -m
conformance.variants.client NAME` without a subprocess per variant.
`graded` is the one call into the runner.
"""
from ..progress import progress as show_progress
from ..runner import session
from ..suite import FAIL
from .compiled import build
from .mutants import MUTANTS


def graded(suite, cases, precision, lines, label, max_ulps=None):
    """The runner's Report on the answer `lines` ({case id: answer line}) to `cases` (`max_ulps`:
    the strict grade's bound, or None)."""
    return session.grade_text(suite, cases, precision, "\n".join(lines.values()) + "\n", label,
                          offline=False, max_ulps=max_ulps)


def answer_lines(answer, cases):
    """{case id: the answer line `answer` (line -> answer line) gives}, as the client would print them."""
    lines = {}
    for case in cases:
        try:
            lines[case.id] = answer(case.line)
        except Exception as exc:   # a variant may break deeper than a ValueError: that case fails
            lines[case.id] = f"{case.id} crashed:{type(exc).__name__}"
    return lines


def report_for(answer, suite, cases, precision, label, lines=None, max_ulps=None):
    """The runner's Report for `answer` on `cases` (or for its answer `lines`, given)."""
    lines = answer_lines(answer, cases) if lines is None else lines
    return graded(suite, cases, precision, lines, label, max_ulps)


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


def claimed(suite, formulation, precision):
    """The cases of `suite` at `precision` that `formulation`'s contract claims."""
    return [c for c in suite.select(precision) if formulation.contract.claims(c, precision)]


def formulation_report(suite, formulation, precision, cases=None, lines=None):
    """The runner's Report on `formulation` at `precision`, on `cases` (default: every case it
    claims), or on its answer `lines` to them, given."""
    cases = claimed(suite, formulation, precision) if cases is None else cases
    return report_for(formulation.answer(precision), suite, cases, precision,
                      f"formulation {formulation.name} at {precision}", lines, formulation.max_ulps)


def worst_margin(report):
    """(the largest |error| / tolerance over the answers `report` does not fail, that case's id), or
    (None, None) when no such answer has a measured error."""
    measured = [v for v in report.verdicts if v.status != FAIL and v.multiple is not None]
    if not measured:
        return None, None
    worst = max(measured, key=lambda v: (v.multiple, v.case.id))
    return worst.multiple, worst.case.id

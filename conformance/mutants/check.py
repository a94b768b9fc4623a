"""Run the reference and every mutant through the runner's grading, in one process.

The answers come from the same adapter the protocol client uses
(conformance/clients/python), line by line, so this is `python -m conformance
run -- python -m conformance.mutants.client NAME` without a
subprocess per variant.
"""
from ..clients.python.adapter import REFERENCE, answer
from ..runner import cli
from . import MUTANTS


def answer_lines(kit, cases):
    """{case id: the answer line `kit` gives}, as the protocol client would print them."""
    lines = {}
    for case in cases:
        try:
            lines[case.id] = answer(case.line, kit)
        except Exception as exc:   # a mutant may break deeper than a ValueError: that case fails
            lines[case.id] = f"{case.id} crashed:{type(exc).__name__}"
    return lines


def report_for(kit, suite, cases, precision, label, lines=None):
    """The runner's Report for `kit` answering `cases` (or for its answer `lines`, given)."""
    lines = answer_lines(kit, cases) if lines is None else lines
    return cli.check_text(suite, cases, precision, "\n".join(lines.values()) + "\n", label,
                          offline=False)


def catches(suite, precision="binary64", progress=False, reference=None):
    """(reference Report, {mutant name: [ids of the cases it fails and the reference passes]}).

    `reference`, if given, is the reference's Report on these cases, graded already."""
    cases = suite.select(precision)
    if reference is None:
        reference = report_for(REFERENCE, suite, cases, precision, "the reference")
    reference_failed = {v.case.id for v in reference.failed}
    caught = {}
    variants = MUTANTS.values()
    if progress:
        from tqdm import tqdm
        variants = tqdm(variants, desc="mutants", unit="mutant")
    for mutant in variants:
        report = report_for(mutant.kit(), suite, cases, precision, f"mutant {mutant.name}")
        caught[mutant.name] = [v.case.id for v in report.failed if v.case.id not in reference_failed]
    return reference, caught

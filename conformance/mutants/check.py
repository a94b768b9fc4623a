"""Run the reference and every mutant through the runner's grading, in one process.

The answers come from the same adapter the protocol client uses
(conformance/clients/python), line by line, so this is `python -m conformance
run -- python -m conformance.mutants.client NAME` without a
subprocess per variant.
"""
from ..clients.python.adapter import REFERENCE, answer
from ..runner import cli
from . import MUTANTS


def report_for(kit, suite, cases, precision, label):
    """The runner's Report for `kit` answering `cases`."""
    lines = []
    for case in cases:
        try:
            reply = answer(case.line, kit)
        except Exception as exc:   # a mutant may break deeper than a ValueError: that case fails
            reply = f"{case.id} crashed:{type(exc).__name__}"
        lines.append(reply)
    return cli.check_text(suite, cases, precision, "\n".join(lines) + "\n", label, offline=False)


def catches(suite, precision="binary64", progress=False):
    """(reference Report, {mutant name: [ids of the cases it fails and the reference passes]})."""
    cases = suite.select(precision)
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

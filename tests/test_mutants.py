"""The mutation check: every deliberately wrong variant of the reference is caught by some vector,
while the reference itself passes every one.

Runs on the hand-made fixture and, once they are committed, on the
generated vectors; the catching cases are printed (pytest -s, or
`python -m conformance.mutants` for the table).
"""
import pytest

import runner_vectors
from conformance import mutants
from conformance.mutants.check import catches
from conformance import suite as vectors

SUITES = ["fixture"] + (["committed"] if (vectors.DEFAULT_DIR / "cases.txt").exists() else [])


@pytest.fixture(scope="module", params=SUITES)
def graded(request, tmp_path_factory):
    if request.param == "fixture":
        suite = vectors.load(runner_vectors.write(tmp_path_factory.mktemp("vectors")))
        reference = None
    else:   # the reference's grading on the committed vectors is shared (conftest.py)
        suite = request.getfixturevalue("committed_suite")
        reference = request.getfixturevalue("reference_report")
    reference, caught = catches(suite, "binary64", reference=reference)
    return request.param, reference, caught


def test_the_reference_passes_every_binary64_case(graded):
    name, reference, _ = graded
    failed = [f"{v.case.id}: {v.reason}" for v in reference.failed[:10]]
    assert not reference.problems, reference.problems
    assert not failed, f"the reference fails {len(reference.failed)} {name} cases: {failed}"


@pytest.mark.parametrize("mutant", sorted(mutants.MUTANTS))
def test_every_mutant_is_caught(graded, mutant):
    name, reference, caught = graded
    targets = mutants.MUTANTS[mutant].targets
    if not {v.case.file for v in reference.verdicts} & set(targets):
        pytest.skip(f"no {'/'.join(targets)} vectors in the {name} suite yet")
    ids = caught[mutant]
    print(f"\n[{name}] {mutant}: caught by {len(ids)} cases, e.g. {', '.join(ids[:5])}")
    assert ids, f"no {name} vector catches the mutant '{mutant}': {mutants.MUTANTS[mutant].description}"


def test_a_mutant_whose_snippet_is_gone_fails_loudly():
    from reference import sphere
    with pytest.raises(mutants.MutantError, match="occurs 0 times"):
        mutants.patched(sphere.lab_convention, "this text is not in the reference", "")


def test_mutants_are_the_reference_with_one_change():
    """Every mutant still solves the lab's own example (they differ only where they are wrong)."""
    from conformance.clients.python.adapter import answer
    line = "sphere x 1 0x0p+0 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x0p+0 0x1p+1 0x0p+0 0x0p+0 0x1p+0"
    for mutant in mutants.MUTANTS.values():
        assert answer(line, mutant.kit()) == "x 2 1.0 3.0", mutant.name

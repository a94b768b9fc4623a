"""The mutation check: every mistake in the catalogue (conformance/variants) is caught at binary32 and
at binary64 by the cases its table (catching.json) names, on which the reference compiled for that
precision passes — or the catalogue says why it cannot be caught there.

Each mutant runs only on the cases named for it, so this is quick; the full
run over every case, which writes the table, is `python -m conformance.variants
--record`.
"""
import ast
import functools

import pytest

from conformance import variants as mutants
from conformance.variants import compiled
from conformance.variants.__main__ import load_table, markdown
from conformance.variants.check import failed_ids, report_for
from conformance.precision import NAMES

TABLE = load_table()["mutants"]
PRECISIONS = NAMES
RERECORD = "run python -m conformance.variants --record"


@functools.cache
def reference(precision):
    return compiled.build(precision)


def test_the_table_is_the_catalogue():
    assert set(TABLE) == set(mutants.MUTANTS), RERECORD
    for name, by_precision in TABLE.items():
        assert set(by_precision) == set(PRECISIONS), f"{name}: {RERECORD}"
    assert len(mutants.MUTANTS) >= 25


@pytest.mark.parametrize("precision", PRECISIONS)
def test_the_reference_compiled_passes_every_case(committed_suite, precision):
    """The reference compiled for binary32 is a correct binary32 implementation (and for binary64,
    the reference)."""
    report = report_for(reference(precision).answer, committed_suite, committed_suite.select(precision), precision,
                        f"the reference at {precision}")
    failed = [f"{v.case.id}: {v.reason}" for v in report.failed[:10]]
    assert not report.problems, report.problems
    assert not failed, f"the reference compiled for {precision} fails {len(report.failed)} cases: {failed}"


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("name", sorted(mutants.MUTANTS))
def test_every_mutant_is_caught_by_the_cases_named(committed_suite, name, precision):
    mutant, recorded = mutants.MUTANTS[name], TABLE[name][precision]
    equivalent = mutant.equivalent.get(precision)
    if equivalent:
        assert not recorded["cases"], f"{name} is said to be equivalent at {precision}, yet caught"
        pytest.skip(f"equivalent at {precision}: {equivalent}")
    ids = recorded["cases"]
    assert ids, f"no case catches {name} at {precision} ({mutant.description})"
    missing = [i for i in ids if i not in committed_suite.cases]
    assert not missing, f"{name}: cases {missing} are not in the vectors; {RERECORD}"
    cases = [committed_suite.cases[i] for i in ids]
    passed = report_for(reference(precision).answer, committed_suite, cases, precision, "the reference")
    assert not failed_ids(passed), f"the reference fails {sorted(failed_ids(passed))} at {precision}"
    caught = report_for(mutant.build(precision).answer, committed_suite, cases, precision, name)
    assert failed_ids(caught) == set(ids), \
        f"{name} at {precision}: {sorted(set(ids) - failed_ids(caught))} no longer catch it"


def test_binary32_rounds_every_result():
    vector = compiled.build("binary32").package.vector

    def square(x):
        v = vector.vector((x, 0, 0), "v")
        return v.dot(v)
    x = 1 + 2.0 ** -23                      # binary32's successor of 1
    assert square(x) == 1 + 2.0 ** -22      # (1 + 2^-23)^2 rounded: its 2^-46 is gone
    assert square(2.0 ** 64) == float("inf")            # past binary32's range
    assert square(2.0 ** -75) == 0.0                    # below its smallest subnormal, 2^-149
    assert (vector.vector((x, 0, 0), "v") * 2.0 ** -140).x == 2.0 ** -140   # on its subnormal grid
    assert vector.real(0.1, "x") == compiled.round32(0.1) != 0.1   # inputs are rounded
    assert compiled.build("binary64").package.vector.real(0.1, "x") == 0.1


def test_a_change_whose_line_is_gone_fails_loudly():
    gone = compiled.Change("sphere", "lab_convention", "this text is not in the reference", "")
    with pytest.raises(mutants.MutantError, match="occurs 0 times"):
        compiled.build("binary64", gone)
    two_lines = compiled.Change("sphere", "lab_convention", "valid", "valid\nvalid")
    with pytest.raises(mutants.MutantError, match="not once on one line"):
        compiled.build("binary64", two_lines)


def test_spec_14_shows_the_table():
    """spec/14's table of the catalogue is `python -m conformance.variants --markdown`."""
    from pathlib import Path
    text = (Path(__file__).resolve().parent.parent / "spec" / "14-findings.md").read_text()
    shown = text.split("<!-- mutants table: python -m conformance.variants --markdown -->\n", 1)[1]
    shown = shown.split("<!-- end of mutants table -->", 1)[0]
    assert shown == markdown(TABLE), "spec/14's mutants table is stale: paste python -m conformance.variants --markdown"


def test_binary32_rounds_augmented_assignments():
    tree = compiled.rounded(ast.parse("x = 1.0\nx += 2.0 ** -30\ny = 1.0\ny -= 3 * 2.0 ** -26\n"))
    namespace = {compiled.ROUND: compiled.round32}
    exec(compile(tree, "<test>", "exec"), namespace)
    assert namespace["x"] == 1.0                        # 1 + 2^-30 rounded to binary32
    assert namespace["y"] == 1.0 - 2.0 ** -24           # 1 - 0.75 ulp: to the nearer, 1 - 1 ulp

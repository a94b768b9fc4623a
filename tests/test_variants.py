"""The variants' two tables (conformance/variants).

Must fail: every mistake in the catalogue is caught at binary32 and at
binary64 by the cases its table (catching.json) names, on which the
reference compiled for that precision passes — or the catalogue says why it
cannot be caught there.  Must pass: every correct formulation passes the
cases its contract claims but its known failures, exactly those, on a sample
of them; its worst margin to the tolerance is the one passing.json records.

Each mutant runs only on the cases named for it, and each formulation on a
sample, so this is quick; the full run over every case, which writes both
tables, is `python -m conformance.variants --record` (make variants, without
--record).
"""
import ast
import functools

import pytest

from conformance import variants as mutants
from conformance.variants import FORMULATIONS, compiled
from conformance.variants.__main__ import PASSING, load_table, markdown, markdown_passing, unfair_problems
from conformance.variants.check import answer_lines, claimed, failed_ids, formulation_report, report_for, worst_margin
from conformance.variants.formulations import Compiled, one_right_answer
from conformance.precision import NAMES

TABLE = load_table()["mutants"]
PASSED = load_table(PASSING)["formulations"]
PRECISIONS = NAMES
RERECORD = "run python -m conformance.variants --record"
SAMPLE = 50   # a formulation is graded here on every 50th case it claims (make variants: on all)


@functools.cache
def reference(precision):
    return compiled.build(precision)


def test_the_table_is_the_catalogue():
    assert set(TABLE) == set(mutants.MUTANTS), RERECORD
    for name, by_precision in TABLE.items():
        assert set(by_precision) == set(PRECISIONS), f"{name}: {RERECORD}"
    assert len(mutants.MUTANTS) >= 25


@pytest.mark.parametrize("every", [pytest.param(4, id="every-4th"),
                                   pytest.param(1, id="all", marks=pytest.mark.slow)])
@pytest.mark.parametrize("precision", PRECISIONS)
def test_the_reference_compiled_passes_every_case(committed_suite, precision, every):
    """The reference compiled for binary32 is a correct binary32 implementation (and for binary64,
    the reference): make test on every 4th case, -m slow (make's check-slow) and make variants
    on every case."""
    report = report_for(reference(precision).answer, committed_suite, committed_suite.select(precision)[::every],
                        precision, f"the reference at {precision}")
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
    with pytest.raises(mutants.VariantError, match="occurs 0 times"):
        compiled.build("binary64", gone)
    two_lines = compiled.Change("sphere", "lab_convention", "valid", "valid\nvalid")
    with pytest.raises(mutants.VariantError, match="not once on one line"):
        compiled.build("binary64", two_lines)


def test_a_replacement_whose_function_is_gone_fails_loudly():
    gone = compiled.Replacement("sphere", "intersections_exact", "def intersections_exact(ray, C, r):\n    pass\n")
    with pytest.raises(mutants.VariantError, match="no function 'intersections_exact'"):
        compiled.build("binary64", gone)
    other = compiled.Replacement("sphere", "intersections_stable", "def something_else(ray, C, r):\n    pass\n")
    with pytest.raises(mutants.VariantError, match="does not define 'intersections_stable'"):
        compiled.build("binary64", other)


def test_a_replacement_replaces_the_whole_function():
    """A method replaced in its class, at its indentation; the rest of the module as it was."""
    normal = compiled.Replacement("sphere", "Sphere.normal_at", """
        def normal_at(self, point):
            return vector((0, 0, 7), "n")
    """)
    package = compiled.build("binary32", normal).package
    sphere = package.sphere.Sphere((0, 0, 0), 1)
    assert tuple(sphere.normal_at((1, 0, 0))) == (0, 0, 7)
    assert sphere.intersection(package.Ray((0, 0, -3), (0, 0, 1))) == 2.0


def test_spec_14_shows_the_tables():
    """spec/14's tables of the two catalogues are `python -m conformance.variants --markdown`'s."""
    from pathlib import Path
    text = (Path(__file__).resolve().parent.parent / "spec" / "14-findings.md").read_text()
    for name, table in (("mutants", markdown(TABLE)), ("formulations", markdown_passing(PASSED))):
        shown = text.split(f"<!-- {name} table: python -m conformance.variants --markdown -->\n", 1)[1]
        shown = shown.split(f"<!-- end of {name} table -->", 1)[0]
        assert shown == table, f"spec/14's {name} table is stale: paste python -m conformance.variants --markdown"
    assert f"every {SAMPLE}th case it" in " ".join(text.split()), "spec/14 says how the tests sample a formulation"


def test_binary32_rounds_augmented_assignments():
    tree = compiled.rounded(ast.parse("x = 1.0\nx += 2.0 ** -30\ny = 1.0\ny -= 3 * 2.0 ** -26\n"))
    namespace = {compiled.ROUND: compiled.round32}
    exec(compile(tree, "<test>", "exec"), namespace)
    assert namespace["x"] == 1.0                        # 1 + 2^-30 rounded to binary32
    assert namespace["y"] == 1.0 - 2.0 ** -24           # 1 - 0.75 ulp: to the nearer, 1 - 1 ulp


# -- the must-pass table --

def test_the_passing_record_is_the_table(committed_suite):
    assert set(PASSED) == set(FORMULATIONS), RERECORD
    assert not set(FORMULATIONS) & set(mutants.MUTANTS), "a variant's name is a mutant's and a formulation's"
    for name, formulation in FORMULATIONS.items():
        assert set(PASSED[name]) == set(formulation.contract.precisions), f"{name}: {RERECORD}"
        for precision, row in PASSED[name].items():
            assert row["claimed"] == len(claimed(committed_suite, formulation, precision)), f"{name}: {RERECORD}"
            assert row["known_unfair"] == len(formulation.unfair(precision)), f"{name}: {RERECORD}"
            assert row["worst_margin"] is not None and 0 <= row["worst_margin"] <= 1, (name, precision, row)
            assert (row["differ"] == 0) == (name == "reference-stable"), \
                f"{name} answers every case as the reference does at {precision}: it proves nothing"
    # the seeds: the reference itself, the rounds-once reference, two whole-function sphere formulations
    assert {"reference-stable", "rounds-once"} <= set(FORMULATIONS)
    replaced = [r for f in FORMULATIONS.values() if isinstance(f.answers, Compiled)
                for r in _replacements(f)]
    assert len({r.source for r in replaced if r.function == "intersections_stable"}) >= 2


@pytest.mark.parametrize("name", sorted(FORMULATIONS))
def test_known_failures_are_claims_of_one_right_answer(committed_suite, name):
    """A known failure is a claimed case where the suite admits one answer only (issue 18), not a
    failure the formulation owes."""
    formulation = FORMULATIONS[name]
    assert bool(formulation.known_unfair) == bool(formulation.unfair_because), name
    for precision in formulation.contract.precisions:
        for case_id in sorted(formulation.unfair(precision)):
            assert case_id in committed_suite.cases, f"{name}: {case_id} is no case"
            case = committed_suite.cases[case_id]
            assert formulation.contract.claims(case, precision), f"{name}: {case_id} is not claimed"
            assert one_right_answer(case, precision), f"{name}: {case_id} has acceptable outcomes"


def test_every_formulation_is_replayed_where_one_answer_is_claimed():
    """The `exact` flag and the zero-root rule are decided by the catalogue (issue 18): each
    formulation names its replay in exact rationals (generator/exactness.py), and one replacing the
    sphere's intersections has a replay of its own, not the reference's."""
    from conformance.generator.exactness import SPHERE_FORMULATIONS
    assert {"lab", "stable"} <= set(SPHERE_FORMULATIONS)
    for name, formulation in FORMULATIONS.items():
        assert formulation.exact_replay in SPHERE_FORMULATIONS, name
        if any(r.function == "intersections_stable" for r in _replacements(formulation)):
            assert formulation.exact_replay != "stable", f"{name} computes intermediates of its own"


def _replacements(formulation):
    """The Replacements a formulation makes (a list, one, or none)."""
    made = getattr(formulation.answers, "replacement", None)
    return made if isinstance(made, list) else [] if made is None else [made]


def _sample(suite, formulation, precision):
    cases = claimed(suite, formulation, precision)
    keep = formulation.unfair(precision) | {PASSED[formulation.name][precision]["worst_case"]}
    return [c for i, c in enumerate(cases) if i % SAMPLE == 0 or c.id in keep]


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("name", sorted(FORMULATIONS))
def test_every_formulation_passes_its_sample(committed_suite, name, precision):
    """On a sample of its claimed cases (its known failures and its worst case among them) a
    formulation fails exactly its known failures, and its worst margin is the recorded one."""
    formulation, recorded = FORMULATIONS[name], PASSED[name][precision]
    cases = _sample(committed_suite, formulation, precision)
    lines = answer_lines(formulation.answer(precision), cases)
    ours = answer_lines(reference(precision).answer, cases)
    assert sum(lines[c.id] != ours[c.id] for c in cases) <= recorded["differ"], RERECORD
    report = formulation_report(committed_suite, formulation, precision, cases, lines)
    assert not report.problems, report.problems
    failed = failed_ids(report)
    known = formulation.unfair(precision)
    assert failed == known, (f"{name} at {precision}: fails {sorted(failed - known)[:5]} (not known), "
                             f"passes {sorted(known - failed)[:5]} (known failures)")
    margin, where = worst_margin(report)
    assert (margin, where) == (recorded["worst_margin"], recorded["worst_case"]), RERECORD


def test_a_formulation_failing_otherwise_than_recorded_is_reported(committed_suite):
    """The check cannot pass a failure set that grew, shrank, or holds a case with acceptable outcomes."""
    # No formulation has a known failure now (issue 18): one is made up, on a case flagged exact.
    shift = FORMULATIONS["origin-shift"]._replace(known_unfair={"binary64": {"sphere/exact-tiny-t": (1,)}},
                                                   unfair_because="made up for this test")
    known = shift.unfair("binary64")
    assert one_right_answer(committed_suite.cases["sphere/exact-tiny-t/0001"], "binary64") == "exact"
    assert not unfair_problems(committed_suite, shift, "binary64", set(known))
    grown = unfair_problems(committed_suite, shift, "binary64", known | {"sphere/random/0001"})
    assert grown == ["FAILS sphere/random/0001, inside its contract and not a known failure"]
    gone = sorted(known)[0]
    assert unfair_problems(committed_suite, shift, "binary64", known - {gone}) == \
        [f"PASSES {gone}, a known failure: remove it from known_unfair"]
    loose = shift._replace(known_unfair={"binary64": {"sphere/random": (1,)}})
    assert unfair_problems(committed_suite, loose, "binary64", {"sphere/random/0001"}) == \
        ["sphere/random/0001 is a known failure, but the suite claims no one right answer there"]


@pytest.mark.parametrize("precision", PRECISIONS)
def test_the_fused_multiply_add_rounds_once(precision):
    """compiled.fused_multiply_add is x*y + z rounded once (the FMA of fma-contracted and of the
    Replacements' emulation alike): against exact rationals rounded by the precision's own rounding."""
    import math
    import random
    from fractions import Fraction
    from conformance.precision import to_binary32
    fma = compiled.fused_multiply_add(precision)
    narrow = precision == "binary32"
    rand = random.Random(18)
    for _ in range(3000):
        x, y, z = (rand.uniform(-4, 4) * 2.0 ** rand.randint(-40, 40) for _ in range(3))
        if narrow:
            x, y, z = map(to_binary32, (x, y, z))
        exact = Fraction(x) * Fraction(y) + Fraction(z)
        got = fma(x, y, z)
        # nearest at the precision: no number of the precision next to `got` is nearer
        step = math.ulp(got) * (2.0 ** 29 if narrow else 1.0)
        assert abs(Fraction(got) - exact) <= Fraction(step) / 2, (x, y, z)
        if narrow:
            assert to_binary32(got) == got
    # one rounding, not two: x = 1 + 2^(1-p), x*x = 1 + 2^(2-p) + 2^(2-2p) rounds to 1 + 2^(2-p),
    # and fma(x, x, -fl(x*x)) is the exact 2^(2-2p), which the unfused x*x - fl(x*x) loses
    p = 24 if narrow else 53
    x = 1.0 + 2.0 ** (1 - p)
    assert fma(x, x, -(1.0 + 2.0 ** (2 - p))) == 2.0 ** (2 - 2 * p)
    big = 2.0 ** (127 if narrow else 1023)
    assert fma(big, 4.0, -big) == math.inf                       # overflow, as hardware's
    assert fma(2.0 ** -100, 2.0 ** -100, 0.0) == (0.0 if narrow else 2.0 ** -200)


def test_contraction_fuses_every_product_sum():
    tree = compiled.contracted(ast.parse("a = x * y + z\nb = z - x * y\nc = x * y - z\nd = x + y"))
    text = ast.unparse(tree)
    assert text.count(compiled.FUSE) == 3 and "x + y" in text, text
    fused = compiled.build("binary64", fused=True)
    assert fused.package.vector.Vec3(1.0, 2.0, 3.0).dot(fused.package.vector.Vec3(4.0, 5.0, 6.0)) == 32.0

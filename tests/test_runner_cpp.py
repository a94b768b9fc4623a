"""The lab's C++ classes through the runner: the stable build passes, the lab's fails as spec/05 predicts,
and the rounded build (spec/15) passes with every unflagged sphere root within half an ulp.

The two builds are compiled once per session into a temporary directory
(skipped, with the reason, where g++ is missing).  Against the hand-made
fixture the expectations are worked out by hand; against the committed
vectors they are spec/05's prediction (conformance/clients/cpp/predicted.py).
"""
import dataclasses
import shutil
import subprocess

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.clients.cpp import predicted, rounded_check
from conformance.runner import cli

COMMITTED = (vectors.DEFAULT_DIR / "cases.txt").exists()


@pytest.fixture(scope="session")
def drivers(cpp_drivers):
    return cpp_drivers


@pytest.fixture(scope="module")
def fixture_suite(tmp_path_factory):
    return vectors.load(runner_vectors.write(tmp_path_factory.mktemp("vectors")))


def graded(suite, command, precision="binary32"):
    return cli.check_command(suite, suite.select(precision), precision, command, timeout=120)


def test_stable_build_passes_the_fixture(drivers, fixture_suite):
    report = graded(fixture_suite, drivers["stable"])
    assert report.ok, report.render()


def test_lab_build_fails_the_fixture_only_where_the_discriminant_cancels(drivers, fixture_suite):
    report = graded(fixture_suite, drivers["lab"])
    assert not report.problems, report.problems
    assert [v.case.id for v in report.failed] == ["sphere/far-sphere/0000"]
    # 65536 +- 0.66 at binary32: b*b and 4ac round to the same float, so the ray looks tangent
    assert report.failed[0].answer.text.split()[1:] == ["1", "65536", "-1"]


def test_the_driver_answers_bad_inputs_with_error_and_reports_unreadable_lines(drivers):
    lines = (vectors.FLAT_HEADER + "\n"
             "sphere a 1 0 0 0 1 0 0 2 0 0 -1\n"          # radius < 0: the class throws
             "plane b 1 0 0 0 1 0 0 0 0 0 1\n"            # zero normal
             "point_at c 1 0 0 0 1 0 0 -0x1p+0\n"         # t < 0
             "sphere d 1 0 0 0 0 0 0 2 0 0 1\n"           # zero direction
             "sphere e 1 0 0 0 1 0 0 2 0 0 zero\n"        # not a number: no answer
             "scene f 1 0 0 0 0 0 1 2 sphere 0 5 0 1 sphere 0 0 5 1\n")
    for command in drivers.values():
        done = subprocess.run(command, input=lines, capture_output=True, text=True, timeout=30)
        assert done.returncode == 0
        assert done.stdout.splitlines() == ["a error", "b error", "c error", "d error", "f 1 4 0 0 -1"]
        assert "'zero' is not a number" in done.stderr


@pytest.mark.skipif(not COMMITTED, reason="the generated vectors are not committed yet")
@pytest.mark.parametrize("build", ["stable", "rounded"])
def test_build_passes_every_binary32_case(cpp_reports, build):
    report = cpp_reports[build]
    failed = [f"{v.case.id}: {v.reason}" for v in report.failed[:20]]
    # A failure here is a finding about the formulas or the tolerances: never loosen to pass.
    assert not report.problems and not failed, (report.problems, len(report.failed), failed)


@pytest.mark.skipif(not COMMITTED, reason="the generated vectors are not committed yet")
def test_lab_build_fails_exactly_in_the_predicted_families(cpp_reports, committed_suite):
    suite = committed_suite
    report = cpp_reports["lab"]
    assert not report.problems, report.problems
    ok, lines = predicted.check(report.as_dict(), suite)
    assert ok, "\n".join(lines)


@pytest.mark.skipif(not COMMITTED, reason="the generated vectors are not committed yet")
def test_the_prediction_check_can_fail(committed_suite):
    """A failure where the lab's formulas are not involved, or a provoking family that passes, is caught."""
    # the families the check is about (those that must fail, a plane's, the random
    # spheres), not all of them: the prediction is per case
    keep = set(predicted.MUST_FAIL) | {"plane/random", "sphere/random"}
    suite = dataclasses.replace(committed_suite, cases={
        i: c for i, c in committed_suite.cases.items() if c.group in keep})
    quiet = {"precision": "binary32", "failures": []}
    ok, lines = predicted.check(quiet, suite)
    assert not ok and any("NOT CAUGHT: sphere/far-sphere" in line for line in lines)
    plane = next(c.id for c in suite.select("binary32") if c.file == "plane")
    far = [c.id for c in suite.select("binary32") if c.group in predicted.MUST_FAIL]
    wrong = {"precision": "binary32", "failures": [{"id": i} for i in far + [plane]]}
    ok, lines = predicted.check(wrong, suite)
    assert not ok and any(f"UNEXPECTED failure {plane}" in line for line in lines)
    # and the bound does not allow everything: most well-conditioned random spheres cannot fail
    random = [c for c in suite.select("binary32") if c.group == "sphere/random"]
    assert sum(not predicted.may_fail(c, "binary32") for c in random) > len(random) // 4


@pytest.mark.skipif(not COMMITTED, reason="the generated vectors are not committed yet")
def test_rounded_build_rounds_once(cpp_drivers, committed_suite):
    """Every unflagged sphere root within half a binary32 ulp of the exact value (the
    binary64 expected value, within 2**-29 ulp of it), and every answer, flagged cases
    included, the reference's rounds-once answer bit for bit, settled on the same rung."""
    answers, cases = rounded_check.run(cpp_drivers["rounded"], committed_suite)
    m = rounded_check.measure(answers, cases)
    assert m["unflagged"] > 5000 and m["roots"] > m["unflagged"]
    assert m["over"] == [] and m["every_max"] <= rounded_check.LIMIT, m["over"][:5]
    differ, rungs = rounded_check.against_reference(answers, cases)
    assert differ == [], differ[:5]
    assert all(ours == theirs for ours, theirs in rungs), rungs
    assert set(m["rungs"]) == {"binary64", "double-word", "exact"}


def test_rounded_build_rounds_a_tie_to_even_and_merges(drivers):
    """Roots 3 -+ 2**-23, both binary32 midpoints next to 3: both round to 3 (even), so
    they are one intersection (decision 1); a hair inside, the two neighbours of 3."""
    lines = ("sphere a 1 0 0 0 1 0 0 0x1.8p+1 0 0 0x1p-23\n"
             "sphere b 0 0 0 0 1 0 0 0x1.8p+1 0 0 0x1.000002p-23\n")
    done = subprocess.run(drivers["rounded"], input=lines, capture_output=True, text=True, timeout=30,
                          env={"SCENERY_RUNGS": "1"})
    assert done.returncode == 0
    assert done.stdout.splitlines() == ["a 1 3 -1", "b 2 2.99999976 3.00000024"]
    # the tie is an exact midpoint: no error bound separates it from one, only the exact rung
    assert done.stderr.splitlines()[0] == "rung a exact"

"""The lab's C++ classes through the runner: the stable build passes, the lab's fails as spec/05 predicts,
and the rounded build (spec/15) passes every binary32 case at --max-ulps 0.5 with the rounds-once
reference's answers, bit for bit.

The two builds are compiled once per session into a temporary directory
(skipped, with the reason, where g++ is missing).  Against the hand-made
fixture the expectations are worked out by hand; against the committed
vectors they are spec/05's prediction (conformance/variants/predicted.py).
"""
import dataclasses
import math
import os
import random
import shutil
import subprocess

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.variants import predicted
from conformance.clients.python import rounds_once as rounds_once_client
from conformance.precision import to_binary32
from conformance.runner import session


@pytest.fixture(scope="session")
def drivers(cpp_drivers):
    return cpp_drivers


@pytest.fixture(scope="module")
def fixture_suite(tmp_path_factory):
    return vectors.load(runner_vectors.write(tmp_path_factory.mktemp("vectors")))


def graded(suite, command, precision="binary32"):
    return session.grade_command(suite, suite.select(precision), precision, command, timeout=120)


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


@pytest.mark.parametrize("build", ["stable", "rounded"])
def test_build_passes_every_binary32_case(cpp_reports, build):
    report = cpp_reports[build]
    failed = [f"{v.case.id}: {v.reason}" for v in report.failed[:20]]
    # A failure here is a finding about the formulas or the tolerances: never loosen to pass.
    assert not report.problems and not failed, (report.problems, len(report.failed), failed)


def test_lab_build_fails_exactly_in_the_predicted_families(cpp_reports, committed_suite):
    suite = committed_suite
    report = cpp_reports["lab"]
    assert not report.problems, report.problems
    ok, lines = predicted.check(report.as_dict(), suite)
    assert ok, "\n".join(lines)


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


def driver_answers(command, text, **env):
    """({case id: answer words}, stderr) of `command` fed the case lines `text`."""
    done = subprocess.run(command, input=text, capture_output=True, text=True, timeout=300,
                          env={**os.environ, **env})
    assert done.returncode == 0, done.stderr[-2000:]
    return {w[0]: w[1:] for w in (line.split() for line in done.stdout.splitlines())}, done.stderr


def numbers(words):
    """A binary32 answer's words as the numbers they name (strtof's reading: %.9g names a float
    uniquely); 'error' kept."""
    return [w if w == "error" else to_binary32(float(w)) for w in words]


@pytest.mark.parametrize("exact", [False, True], ids=["rungs", "exact-rungs-alone"])
def test_rounded_build_is_the_rounds_once_reference(cpp_drivers, committed_suite, rounded_spheres,
                                                     rounded_answers, exact):
    """Every binary32 answer, flagged cases included, is the rounds-once reference's bit for bit
    (reference/rounded.py), each sphere case settled on the reference's rung.  With SCENERY_EXACT
    set every answer comes from the C++ exact rungs alone, and a scene compares every pair of
    hits exactly: still the reference's answers, on the cases the fast rungs settle too."""
    cases = committed_suite.select("binary32")
    answers, stderr = driver_answers(cpp_drivers["rounded"], session.feed_text(cases),
                                     **({"SCENERY_EXACT": "1"} if exact else {"SCENERY_RUNGS": "1"}))
    spheres, solved = rounded_spheres["binary32"]
    want = {c.id: [count, t1, t2] for c, ((count, t1, t2), _) in zip(spheres, solved)}
    want.update({i: numbers(line.split()[1:]) for i, line in rounded_answers.items()})
    assert want.keys() == {c.id for c in cases}
    differ = [(i, answers.get(i), w) for i, w in want.items() if numbers(answers.get(i, [])) != w]
    assert differ == [], differ[:5]
    if not exact:
        rungs = dict(line.split()[1:] for line in stderr.splitlines() if line.startswith("rung "))
        # The C++ build climbs spec/15's ladder without its binary32 rung (not ported)
        wrong = [(c.id, rungs.get(c.id), path) for c, (_, path) in zip(spheres, solved)
                 if rungs.get(c.id) != (path if path != "binary32" else without_binary32_rung(c))]
        assert wrong == [], wrong[:5]
        assert set(rungs.values()) == {"binary64", "double-word", "exact"}


def without_binary32_rung(case):
    """The rung reference/rounded.py settles a binary32 sphere case on without its binary32 rung."""
    from reference import rounded
    ray, sphere = case.input["ray"], case.input["sphere"]
    P, D = (rounded.binary32_vector(ray[k], k) for k in ("origin", "direction"))
    C, r = rounded.sphere_inputs(sphere["center"], sphere["radius"], "binary32")
    return rounded.rounded_roots(P, D, C, r, ray["normalize"], "binary32", binary32_rung=False)[1]


def hard_lines(rng):
    """Case lines where only the exact rungs can answer: a plane's t and a point's x on a
    binary32 midpoint or a hair beside one, and scenes whose hits all round to one t (the
    constructions of tests/test_rounded_operations.py)."""
    from test_rounded_operations import near_ties, plane_beside_midpoint, point_beside_midpoint, tie_choices
    h = float.hex
    lines = []
    for i in range(40):
        m, e = rng.randrange(2 ** 23 + 1, 2 ** 24 - 1), rng.randrange(-20, 21)
        sigma, normalize = rng.choice([-1, 0, 1]), rng.random() < 0.5
        d = min(rng.choice([2, 5, 24, 40, 100, 140]), 149 + e)      # 2**(e-d): a binary32 number
        P, D, N, dist, _ = plane_beside_midpoint(m, e, d, sigma, rng.randrange(-3, 4), normalize)
        lines.append(f"plane p{i} {int(normalize)} " + " ".join(map(h, (*P, *D, *N, dist))))
        P, D, t, _ = point_beside_midpoint(m, e, rng.randrange(1, 12 if normalize else 24), sigma,
                                           rng.randrange(-3, 4), normalize)
        lines.append(f"point_at x{i} {int(normalize)} " + " ".join(map(h, (*P, *D, t))))
        T = math.ldexp(rng.randrange(2 ** 23, 2 ** 24 - 16), rng.randrange(-22, -19))
        objects, _, _ = near_ties(T, [tie_choices(T, rng.choice) for _ in range(rng.randrange(2, 5))])
        words = [f"sphere {h(o.center[0])} 0x0p+0 0x0p+0 {h(o.radius)}" if hasattr(o, "radius")
                 else f"plane 0x1p+0 0x0p+0 0x0p+0 {h(o.distance)}" for o in objects]
        lines.append(f"scene s{i} {int(normalize)} 0x0p+0 0x0p+0 0x0p+0 {h(2.0 ** rng.randrange(-2, 3))} "
                     f"0x0p+0 0x0p+0 {len(objects)} " + " ".join(words))
    return lines


def test_rounded_build_answers_rounding_boundaries_as_the_reference(drivers):
    lines = hard_lines(random.Random(15))
    want = {w[0]: numbers(w[1:]) for w in (rounds_once_client.answer(l, "binary32").split() for l in lines)}
    for env in ({}, {"SCENERY_EXACT": "1"}):
        answers, _ = driver_answers(drivers["rounded"], "\n".join(lines) + "\n", **env)
        differ = [(i, answers.get(i), w) for i, w in want.items() if numbers(answers.get(i, [])) != w]
        assert differ == [], (env, differ[:5])


def test_rounded_build_rounds_a_tie_to_even_and_merges(drivers):
    """Roots 3 -+ 2**-23, both binary32 midpoints next to 3: both round to 3 (even), so
    they are one intersection (decision 1); a hair inside, the two neighbours of 3."""
    lines = ("sphere a 1 0 0 0 1 0 0 0x1.8p+1 0 0 0x1p-23\n"
             "sphere b 0 0 0 0 1 0 0 0x1.8p+1 0 0 0x1.000002p-23\n")
    done = subprocess.run(drivers["rounded"], input=lines, capture_output=True, text=True, timeout=30,
                          env={"SCENERY_RUNGS": "1"})
    assert done.returncode == 0
    # (%.9g: strtof reads each back as the float printed)
    assert done.stdout.splitlines() == ["a 1 3 -1", "b 2 2.99999976 3.00000024"]
    assert [to_binary32(float(w)) for w in done.stdout.split()[-2:]] == [3 - 2.0 ** -22, 3 + 2.0 ** -22]
    # the tie is an exact midpoint: no error bound separates it from one, only the exact rung
    assert done.stderr.splitlines()[0] == "rung a exact"

"""The lab's classes in Rust (conformance/clients/rust) through the runner.

The crate is built once per session, offline, into build/rust-tests/ (cargo
rebuilds there what its sources changed, and a later run reuses the rest;
skipped, with the reason, where cargo is missing), in binary64
and, with its `binary32` feature, in binary32; its own unit tests — the
hex-float parser, the exact power-of-two scalings, the length — run from
here too, in both.  Against the committed vectors each build must pass every
case at its precision, and the binary64 build must answer exactly what the
reference answers: the two share no code, so agreement bit for bit checks both.
"""
import math
import os
import re
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.runner import session
from conformance.runner.numbers import parse_number

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "conformance" / "clients" / "rust" / "Cargo.toml"


FEATURES = {"binary64": [], "binary32": ["--features", "binary32"]}


def cargo(target, precision, *args):
    env = dict(os.environ, CARGO_TARGET_DIR=str(target / precision))
    command = ["cargo", *args, "--release", "--offline", *FEATURES[precision], "--manifest-path", str(MANIFEST)]
    return subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)


@pytest.fixture(scope="session")
def target():
    if shutil.which("cargo") is None:
        pytest.skip("cargo is not installed: the Rust client cannot be built (https://rustup.rs)")
    target = ROOT / "build" / "rust-tests"
    for precision in FEATURES:
        done = cargo(target, precision, "build")
        assert done.returncode == 0, done.stdout + done.stderr
    return target


@pytest.fixture(scope="session")
def drivers(target):
    return {precision: [str(target / precision / "release" / "scenery-driver")] for precision in FEATURES}


@pytest.fixture(scope="session")
def driver(drivers):
    return drivers["binary64"]


def graded(suite, command, precision="binary64"):
    return session.grade_command(suite, suite.select(precision), precision, command, timeout=120)


@pytest.mark.parametrize("precision", FEATURES)
def test_the_crates_own_tests_pass(target, precision):
    """The hex-float parser, frexp/ldexp, the length, and the classes' contracts (tests/classes.rs)."""
    done = cargo(target, precision, "test")
    assert done.returncode == 0, done.stdout + done.stderr
    ran = sum(int(n) for n in re.findall(r"test result: ok\. (\d+) passed", done.stdout))
    assert ran >= 10, done.stdout   # the parser's tests really ran, not zero of them
    assert "hexfloat::tests::rounds_into_the_subnormals_once ... ok" in done.stdout
    assert "hexfloat::tests::binary32_is_rounded_once_not_through_binary64 ... ok" in done.stdout
    assert "errors_name_the_argument ... ok" in done.stdout


@pytest.mark.parametrize("precision", FEATURES)
def test_the_driver_passes_the_hand_made_fixture(drivers, precision, tmp_path):
    suite = vectors.load(runner_vectors.write(tmp_path))
    report = graded(suite, drivers[precision], precision)
    assert report.ok, report.render()


@pytest.mark.parametrize("precision", FEATURES)
def test_the_driver_answers_bad_inputs_with_error_and_reports_unreadable_lines(drivers, precision):
    lines = (vectors.FLAT_HEADER + "\n"
             "sphere a 1 0 0 0 1 0 0 2 0 0 -1\n"          # radius < 0: Sphere::new refuses it
             "plane b 1 0 0 0 1 0 0 0 0 0 1\n"            # zero normal
             "point_at c 1 0 0 0 1 0 0 -0x1p+0\n"         # t < 0
             "sphere d 1 0 0 0 0 0 0 2 0 0 1\n"           # zero direction
             "sphere e 1 0 0 0 1 0 0 2 0 0 zero\n"        # not a number: no answer
             "sphere f 1 0 0 0 1 0 0 2 0 0 inf\n"         # infinite radius
             "scene g 1 0 0 0 0 0 1 2 sphere 0 5 0 1 sphere 0 0 5 1\n"
             "scene h 1 0 0 0 1 0 0 1 cone 0 0 0 1\n")    # unknown object: no answer
    done = subprocess.run(drivers[precision], input=lines, capture_output=True, text=True, timeout=30)
    assert done.returncode == 0
    assert done.stdout.splitlines() == ["a error", "b error", "c error", "d error", "f error",
                                        "g 1 4e0 0e0 0e0 -1e0"]
    assert "'zero' is not a number" in done.stderr and "unknown object 'cone'" in done.stderr


@pytest.mark.parametrize("precision", FEATURES)
def test_the_driver_passes_every_case_at_its_precision(drivers, committed_suite, precision):
    report = graded(committed_suite, drivers[precision], precision)
    failed = [f"{v.case.id}: {v.reason}" for v in report.failed[:20]]
    # A failure here is a finding about the formulas or the tolerances: never loosen to pass.
    assert not report.problems and not failed, (report.problems, len(report.failed), failed)


def test_the_answers_are_the_references_bit_for_bit(driver, committed_suite, reference_answers):
    cases = committed_suite.select("binary64")
    text = session.feed_text(cases)
    done = subprocess.run(driver, input=text, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    answered, differ = runner_vectors.bit_differences(done.stdout, cases, reference_answers, "rust")
    # Rounding differences (a length by sqrt(v.v) instead of hypot, a fused
    # multiply-add, another order of a sum) show up here first, well inside
    # the tolerances: see spec/14, 'The Rust client'.
    assert answered == len(cases) and not differ, (len(differ), differ[:10])


def _is_binary32(x):
    return math.isnan(x) or math.isinf(x) or struct.unpack("f", struct.pack("f", x))[0] == x


def test_binary32_answers_are_written_as_the_exact_binary32_numbers(drivers, committed_suite):
    """The runner reads answers in binary64: f32's shortest form ('1.5343146e2') is not the f32 it names."""
    cases = committed_suite.select("binary32")
    done = subprocess.run(drivers["binary32"], input=session.feed_text(cases), capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    inexact = [line for line in done.stdout.splitlines()
               if not all(_is_binary32(parse_number(w)) for w in line.split()[1:] if w != "error")]
    assert not inexact, (len(inexact), inexact[:5])

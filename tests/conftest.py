"""Fixtures shared by the test files: the committed vectors, the reference graded on them once,
and the calibration of K (bench/calibrate.py) run once.

Loading the suite and grading the reference against every binary64 case
takes seconds; test_vectors_reference.py, test_mutants.py and
test_runner_rust.py all need it, so it is done once per session.
"""
import pytest

from conformance import suite as vectors
from conformance.clients.python.adapter import REFERENCE
from conformance.mutants.check import answer_lines, report_for

COMMITTED = (vectors.DEFAULT_DIR / "cases.txt").exists()


@pytest.fixture(scope="session")
def committed_suite():
    if not COMMITTED:
        pytest.skip("the generated vectors are not committed yet")
    return vectors.load()


@pytest.fixture(scope="session")
def reference_answers(committed_suite):
    """{case id: the reference's answer line} for every binary64 case."""
    return answer_lines(REFERENCE, committed_suite.select("binary64"))


@pytest.fixture(scope="session")
def reference_report(committed_suite, reference_answers):
    """The runner's Report on the reference's answers to every binary64 case."""
    return report_for(REFERENCE, committed_suite, committed_suite.select("binary64"), "binary64",
                      "the reference", reference_answers)


@pytest.fixture(scope="session")
def calibration_report(committed_suite):
    """bench.calibrate's table: the stable and lab formulas graded against the vectors."""
    from bench import calibrate
    return calibrate.calibrate()

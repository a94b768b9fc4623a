"""K is right: the stable formulation passes with margin, the lab's formulas fail where predicted.

The margins spec/13 ("The value of K") argues from; tests/test_spec_numbers.py
checks the numbers it quotes.
"""
import pytest

from conformance.generator.tolerance import K
from conformance.suite import FAIL


@pytest.fixture(scope="module")
def report(calibration_report):
    return calibration_report


def fails(row):
    return {family: counts.get(FAIL, 0) for family, counts in row["families"].items()
            if counts.get(FAIL, 0)}


def test_stable_binary64_passes_every_case_with_margin(report):
    for stem in ("sphere", "plane"):
        name = "stable" if stem == "sphere" else "lab"   # the plane's formula is the stable one
        row = report[(stem, name, "binary64")]
        assert not fails(row)
        assert row["worst"] < K / 2


def test_stable_binary32_passes_every_case_with_margin(report):
    for stem in ("sphere", "plane"):
        name = "stable" if stem == "sphere" else "lab"
        row = report[(stem, name, "binary32")]
        assert not fails(row)
        assert row["worst"] < K / 2


@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_lab_formula_fails_in_the_predicted_families(report, precision):
    failed = fails(report[("sphere", "lab", precision)])
    # spec/05: far spheres, both far from the origin, and range (D.D) problems.
    assert {"far-sphere", "far-from-origin", "direction-scale"} <= set(failed)
    assert "lab-examples" not in failed and "tangent" not in failed

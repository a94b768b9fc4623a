"""K is right: the stable formulation passes with margin, the lab's formulas fail where predicted.

spec/09 ("The value of K") quotes these numbers; this test keeps them true.
"""
import pytest

from conformance.generator.calibrate import FAIL, calibrate
from conformance.generator.tolerance import K

# The stable formulation of spec/05 scales D but not f = P - C, so at binary32
# f.f overflows past |f| ~ 1.8e19 and underflows into subnormals below ~1e-19:
# a range limit of that formulation (a finding, reported in spec/09), not of K.
BINARY32_RANGE_FAMILIES = {"huge-radius", "tiny-radius"}


@pytest.fixture(scope="module")
def report():
    return calibrate()


def fails(row):
    return {family: counts.get(FAIL, 0) for family, counts in row["families"].items()
            if counts.get(FAIL, 0)}


def test_stable_binary64_passes_every_case_with_margin(report):
    for stem in ("sphere", "plane"):
        name = "stable" if stem == "sphere" else "lab"   # the plane's formula is the stable one
        row = report[(stem, name, "binary64")]
        assert not fails(row)
        assert row["worst"] < K / 2


def test_stable_binary32_fails_only_past_its_range(report):
    row = report[("sphere", "stable", "binary32")]
    assert set(fails(row)) <= BINARY32_RANGE_FAMILIES
    assert not fails(report[("plane", "lab", "binary32")])
    assert report[("plane", "lab", "binary32")]["worst"] < K / 2


def test_stable_binary32_error_within_half_of_k_elsewhere(report):
    assert report[("sphere", "stable", "binary32")]["worst_in_range"] < K / 2


@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_lab_formula_fails_in_the_predicted_families(report, precision):
    failed = fails(report[("sphere", "lab", precision)])
    # spec/05: far spheres, both far from the origin, and range (D.D) problems.
    assert {"far-sphere", "far-from-origin", "direction-scale"} <= set(failed)
    assert "lab-examples" not in failed and "tangent" not in failed

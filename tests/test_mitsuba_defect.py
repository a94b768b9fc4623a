"""Mitsuba's 0/0 (issue 18): where its shifted origin is on the sphere, B = C = 0 and
math::solve_quadratic divides 0 by 0, so an exact tangent is reported as a miss.  The
rule that decides it from the inputs (MitsubaOracle.zero_over_zero) is checked here
against the wheel itself, and cross-validation must call those answers oracle defects —
neither agreement nor a disagreement of the suite (spec/10, "Where Mitsuba's answer is its
own defect")."""
import json
import math
from fractions import Fraction
from pathlib import Path

import pytest

from conformance.crossval import report
from conformance.crossval.explanations import ORACLE_DEFECTS
from conformance.crossval.run import CrossValidation
from conformance.oracles import cases as casesmod
from conformance.oracles import geometry
from conformance.oracles.mitsuba_oracle import ZERO_OVER_ZERO, MitsubaOracle, llvm_available

LLVM, LLVM_WHY = llvm_available()
# every variant of the wheel that traces on a CPU here; crossval runs the first and the last
VARIANTS = ("scalar_rgb", "scalar_spectral") + (("llvm_ad_rgb",) if LLVM else ())
VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
HARD = ("tangent", "origin-on-surface", "grazing", "just-missing")


def _tangent(radius):
    """Issue 18's example: from (-2^-17, 0, 2^-20) along +x at the sphere of `radius` about
    the origin — for radius 2^-20 exactly tangent at t = 2^-17, where Mitsuba's foot of the
    perpendicular, (0, 0, 2^-20), is exactly on the sphere."""
    raw = {"id": "sphere/hand/0001", "family": "hand", "flags": [],
           "input": {"ray": {"origin": [-2.0 ** -17, 0.0, 2.0 ** -20],
                             "direction": [1.0, 0.0, 0.0], "normalize": True},
                     "sphere": {"center": [0.0, 0.0, 0.0], "radius": radius}},
           "expected": {"count": 1, "t": [2.0 ** -17]}, "results": {}}
    return casesmod.parse_case(json.loads(json.dumps(raw)), "sphere")


def _trace(oracle, case):
    ray = geometry.ray_geom(case.origin, case.direction, case.normalize)
    return ray, oracle.trace(case.objects, [ray])[0][0]


@pytest.fixture(scope="module", params=VARIANTS)
def oracle(request):
    return MitsubaOracle(request.param)


def test_the_example_has_B_and_C_zero_and_mitsuba_misses_it(oracle):
    """At r = 2^-20 every step of Mitsuba's is exact: A = 1, plane_t = 2^-17, B = C = 0,
    so solve_quadratic's double root is plane_t itself — and the wheel reports a miss."""
    case = _tangent(2.0 ** -20)
    ray, hit = _trace(oracle, case)
    q = oracle.shifted_quadratic(ray, case.objects[0])
    assert (q.A, q.B, q.C, q.plane_t) == (1, 0, 0, Fraction(1, 2 ** 17))
    assert oracle.zero_over_zero(ray, case.objects[0]) == q
    assert math.isinf(hit.t) and hit.index == -1, hit


def test_one_ulp_of_radius_either_way_mitsuba_is_right(oracle):
    """The miss is the 0/0, not a rounding: one binary32 ulp larger, C < 0 and Mitsuba
    hits at 2^-17 to within the chord; one ulp smaller, C > 0 and the miss is exact."""
    r = 2.0 ** -20
    bigger, smaller = _tangent(r * (1 + 2.0 ** -23)), _tangent(r * (1 - 2.0 ** -24))
    ray, hit = _trace(oracle, bigger)
    q = oracle.shifted_quadratic(ray, bigger.objects[0])
    assert q.B == 0 and q.C < 0 and oracle.zero_over_zero(ray, bigger.objects[0]) is None
    assert abs(hit.t - 2.0 ** -17) <= 2.0 ** -20 * 2.0 ** -10, hit
    ray, hit = _trace(oracle, smaller)
    q = oracle.shifted_quadratic(ray, smaller.objects[0])
    assert q.B == 0 and q.C > 0 and oracle.zero_over_zero(ray, smaller.objects[0]) is None
    assert math.isinf(hit.t)


@pytest.fixture(scope="module")
def hard_cases():
    cases = casesmod.load_file(VECTORS / "sphere.json")[1]
    return [c for c in cases if c.family in HARD and not casesmod.squares_out_of_range(c)]


def test_the_rule_is_what_the_wheel_does_on_the_committed_hard_families(oracle, hard_cases):
    """On every committed tangent, origin-on-surface, grazing and just-missing sphere case:
    wherever the rule says B = C = 0 with plane_t >= 0, the wheel reports a miss; and the
    rule holds on tangent and origin-on-surface cases in every variant (it is not vacuous)."""
    found = set()
    for case in hard_cases:
        ray, hit = _trace(oracle, case)
        if oracle.zero_over_zero(ray, case.objects[0]) is not None:
            assert math.isinf(hit.t), (oracle.variant, case.id, hit)
            found.add(case.family)
    assert {"tangent", "origin-on-surface"} <= found, (oracle.variant, found)


@pytest.mark.parametrize("name", ["mitsuba-scalar_rgb"] + (["mitsuba-llvm_ad_rgb"] if LLVM else []))
def test_crossval_calls_the_miss_an_oracle_defect(name):
    """The example is counted as an oracle defect for Mitsuba and for the reference against
    Mitsuba — not agreed, ambiguous or disagreed; its neighbour one ulp larger is graded."""
    def row(case):
        cv = CrossValidation([name], quiet=True)
        cv.run_file("sphere", [case])
        return cv.tally.as_dict()["sphere/hand"]
    rows = row(_tangent(2.0 ** -20))
    for check in (name, f"reference~{name}"):
        r = rows[check]
        assert (r["checked"], r["oracle_defect"], r["agreed"], r["ambiguous"], r["disagreed"]) \
            == (1, 1, 0, 0, 0), (check, r)
        assert r["oracle_defects"] == [{"id": "sphere/hand/0001", "causes": [ZERO_OVER_ZERO]}]
    neighbour = _tangent(2.0 ** -20 * (1 + 2.0 ** -23))
    # two roots 2^-17 -+ h, h = sqrt(r'^2 - r^2) (the exact geometry, not the oracle's)
    g = geometry.sphere_geom(geometry.ray_geom(neighbour.origin, neighbour.direction, True),
                             neighbour.objects[0])
    neighbour.expected = {"count": 2, "t": [g.t_mid - g.h, g.t_mid + g.h]}
    r = row(neighbour)[name]
    assert r["oracle_defect"] == 0 and r["disagreed"] == 0, r


def test_the_report_documents_each_defect_cause_and_flags_an_undocumented_one():
    assert ZERO_OVER_ZERO in ORACLE_DEFECTS
    row = {"checked": 2, "agreed": 0, "ambiguous": 0, "disagreed": 0, "oracle_defect": 2,
           "worst_multiple": 0.0, "worst_case": None, "ambiguous_causes": {}, "disagreements": [],
           "oracle_defects": [{"id": "sphere/hand/0001", "causes": [ZERO_OVER_ZERO]},
                              {"id": "sphere/hand/0002", "causes": ["a defect nobody wrote up"]}]}
    doc = report.build({"sphere/hand": {"mitsuba-scalar_rgb": row}},
                       {"oracles": {}, "files": {}, "not_applicable": {}})
    assert doc["oracle_defects"] == {ZERO_OVER_ZERO: {"explanation": ORACLE_DEFECTS[ZERO_OVER_ZERO],
                                                      "checked": {"mitsuba-scalar_rgb": 1}}}
    assert [d["id"] for d in doc["unexplained_disagreements"]] == ["sphere/hand/0002"]
    md = report.markdown(doc)
    assert f"**{ZERO_OVER_ZERO}**" in md and "* `sphere/hand` (mitsuba-scalar_rgb): 0001" in md
    assert "2 / 0 / 0 / **0** / — + 2 oracle defect" in md

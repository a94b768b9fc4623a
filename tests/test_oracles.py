"""The oracles: a fast sample of the cross-validation, and proof that an
oracle does catch a wrong expected value (so its check can fail)."""
import copy
import json
from pathlib import Path

import pytest

from conformance.oracles import cases as casesmod
from conformance.oracles import geometry, outcomes
from conformance.oracles.mitsuba_oracle import llvm_available
from conformance.crossval.run import CrossValidation

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
FILES = ("sphere", "plane", "scene", "point_at")
LLVM, LLVM_WHY = llvm_available()


def _load(name):
    return casesmod.load_file(VECTORS / f"{name}.json")[1]


@pytest.fixture(scope="module")
def vectors():
    return {name: _load(name) for name in FILES}


def _sample(cases, n):
    """Every k-th case, and every family represented."""
    step = max(1, len(cases) // n)
    picked = cases[::step]
    seen = {c.family for c in picked}
    picked += [next(c for c in cases if c.family == f) for f in sorted({c.family for c in cases} - seen)]
    return picked


def _run(oracles, vectors, per_file):
    cv = CrossValidation(oracles, quiet=True)
    for name in FILES:
        cv.run_file(name, _sample(vectors[name], per_file[name]))
    return cv.tally.as_dict()


def _totals(families, check):
    rows = [checks[check] for checks in families.values() if check in checks]
    return {k: sum(r[k] for r in rows) for k in ("checked", "agreed", "ambiguous", "disagreed")}


@pytest.mark.parametrize("per_file, least", [
    pytest.param({"sphere": 150, "plane": 60, "scene": 60, "point_at": 25}, 250, id="300"),
    # make's check-slow; make's crossval checks every case
    pytest.param({"sphere": 600, "plane": 250, "scene": 250, "point_at": 100}, 1000, id="1200",
                 marks=pytest.mark.slow)])
def test_sample_both_oracles_agree(vectors, per_file, least):
    """Over a sample of every file and family (make test: 300 cases; -m slow: 1,200): no oracle
    disagrees, and most cases are decided (a check that is always 'ambiguous' checks nothing)."""
    families = _run(["trimesh-embree", "mitsuba-scalar_rgb"], vectors, per_file)
    for check in ("trimesh-embree", "mitsuba-scalar_rgb", "reference~trimesh-embree",
                  "reference~mitsuba-scalar_rgb", "mitsuba-scalar_rgb:point",
                  "mitsuba-scalar_rgb:normal"):
        t = _totals(families, check)
        assert t["disagreed"] == 0, (check, [d for f in families.values() if check in f
                                              for d in f[check]["disagreements"]][:5])
        assert t["agreed"] >= 0.6 * t["checked"], (check, t)
    assert _totals(families, "mitsuba-scalar_rgb")["checked"] >= least
    every = {c.family for name in FILES for c in vectors[name]}
    assert {f.split("/", 1)[1] for f in families} >= every


def test_sample_second_intersector_and_variant(vectors):
    """trimesh's numpy intersector and Mitsuba's llvm_ad_rgb on a smaller sample."""
    oracles = ["trimesh-numpy"] + (["mitsuba-llvm_ad_rgb"] if LLVM else [])
    per_file = {"sphere": 200, "plane": 80, "scene": 80, "point_at": 30}
    families = _run(oracles, vectors, per_file)
    for check in oracles:
        t = _totals(families, check)
        assert t["checked"] > 300 and t["disagreed"] == 0, (check, t)
    if not LLVM:
        pytest.skip(f"llvm_ad_rgb not run: {LLVM_WHY}")


# ---------------------------------------------------------------------------
# an oracle catches a wrong expected value

def _grade_single(case, oracle_name):
    cv = CrossValidation([oracle_name], quiet=True)
    cv.run_file(case.operation, [case])
    row = cv.tally.as_dict()[f"{case.operation}/{case.family}"][oracle_name]
    return "agreed" if row["agreed"] else "ambiguous" if row["ambiguous"] else \
        "oracle_defect" if row["oracle_defect"] else "disagreed"


def _with_expected(case, **changes):
    wrong = copy.deepcopy(case)
    wrong.expected = dict(wrong.expected, **changes)
    return wrong


ORACLES = ["trimesh-embree", "trimesh-numpy", "mitsuba-scalar_rgb"] + \
    (["mitsuba-llvm_ad_rgb"] if LLVM else [])


@pytest.fixture(scope="module")
def decided(vectors):
    """A few random hits every oracle agrees on, per operation."""
    out = {}
    for name in ("sphere", "plane", "scene"):
        picked = []
        for case in vectors[name]:
            if case.family not in ("random", "nested-spheres", "room"):
                continue
            hit = casesmod.expected_scene(case)[0] >= 0 if name == "scene" else \
                len(casesmod.expected_hits(case)) == (2 if name == "sphere" else 1)
            if not hit:
                continue
            if all(_grade_single(case, o) == "agreed" for o in ORACLES):
                picked.append(case)
            if len(picked) == 3:
                break
        out[name] = picked
    return out


@pytest.mark.parametrize("oracle", ORACLES)
def test_wrong_t_is_caught(decided, oracle):
    """Every t moved by one part in 10^4 (far beyond any vector tolerance's
    width, within the reach of a sloppy generator) is a disagreement."""
    for case in decided["sphere"] + decided["plane"]:
        ts = [casesmod.number(t) * (1 + 1e-4) for t in case.expected["t"]]
        assert _grade_single(_with_expected(case, t=ts), oracle) == "disagreed", case.id
    for case in decided["scene"]:
        t = casesmod.number(case.expected["t"]) * (1 + 1e-4)
        assert _grade_single(_with_expected(case, t=t), oracle) == "disagreed", case.id


@pytest.mark.parametrize("oracle", ORACLES)
def test_wrong_verdict_is_caught(decided, oracle):
    """A hit reported as a miss, a lost root, the wrong object: disagreements."""
    for case in decided["sphere"] + decided["plane"]:
        assert _grade_single(_with_expected(case, count=0, t=[]), oracle) == "disagreed"
    for case in decided["sphere"]:
        ts = case.expected["t"]
        if len(ts) == 2 and not oracle.startswith("mitsuba"):   # Mitsuba sees the first only
            assert _grade_single(_with_expected(case, count=1, t=ts[1:]), oracle) == "disagreed"
    for case in decided["scene"]:
        other = (int(case.expected["index"]) + 1) % len(case.objects)
        assert _grade_single(_with_expected(case, index=other), oracle) == "disagreed"


def test_wrong_point_is_caught(decided):
    """Mitsuba's si.p is checked: a hit point moved by 1e-4 of its size fails."""
    case = decided["sphere"][0]
    points = [[casesmod.number(x) * (1 + 1e-4) + 1e-4 for x in p] for p in case.expected["points"]]
    cv = CrossValidation(["mitsuba-scalar_rgb"], quiet=True)
    cv.run_file("sphere", [_with_expected(case, points=points)])
    row = cv.tally.as_dict()[f"sphere/{case.family}"]["mitsuba-scalar_rgb:point"]
    assert row["disagreed"] == 1


# ---------------------------------------------------------------------------
# hand-built cases in the spec/09 form


def _hand_case(operation, inputs, expected, family="hand"):
    raw = {"id": f"{operation}/{family}/0001", "family": family, "flags": [family],
           "input": inputs, "expected": expected, "results": {}}
    return casesmod.parse_case(json.loads(json.dumps(raw)), operation)


def test_spec_example_far_sphere_is_witnessed_by_mitsuba():
    """The spec's own example (unit sphere at 1e12 along x): Mitsuba's binary32
    rounding of the foot point is along the ray, so the t is still witnessed
    (to binary32: 1e12 - 1 and 1e12 + 1 round alike); a tessellated sphere far
    from the origin cannot decide it and says so."""
    case = _hand_case("sphere", {
        "ray": {"origin": [0.0, 0.0, 0.0], "direction": [1.0, 0.0, 0.0], "normalize": True},
        "sphere": {"center": [1e12, 0.0, 0.0], "radius": 1.0}},
        {"count": 2, "t": [999999999999.0, 1000000000001.0]})
    assert _grade_single(case, "mitsuba-scalar_rgb") == "agreed"
    assert _grade_single(_with_expected(case, t=[999999000000.0, 1e12]), "mitsuba-scalar_rgb") \
        == "disagreed"


def test_hand_built_plane_and_scene():
    plane = _hand_case("plane", {
        "ray": {"origin": [0.0, 5.0, 0.0], "direction": [0.0, -2.0, 0.0], "normalize": False},
        "plane": {"normal": [0.0, 2.0, 0.0], "distance": 2.0}},
        {"count": 1, "t": [3.0]})             # y = -1 reached at t = 3 along D = (0, -2, 0)
    for oracle in ORACLES:
        assert _grade_single(plane, oracle) == "agreed", oracle
        assert _grade_single(_with_expected(plane, t=[6.0]), oracle) == "disagreed", oracle
    scene = _hand_case("scene", {
        "ray": {"origin": [0.0, 0.0, 5.0], "direction": [0.0, 0.0, -1.0], "normalize": True},
        "scene": {"objects": [{"plane": {"normal": [0.0, 0.0, 1.0], "distance": 3.0}},
                              {"sphere": {"center": [0.0, 0.0, 0.0], "radius": 2.0}}]}},
        {"index": 1, "t": 3.0})
    for oracle in ORACLES:
        assert _grade_single(scene, oracle) == "agreed", oracle
        assert _grade_single(_with_expected(scene, index=0, t=8.0), oracle) == "disagreed"


# ---------------------------------------------------------------------------
# the outcome model


def _sphere_prediction(P, D, C, r, budget, first_hit=False):
    ray = geometry.ray_geom(P, D, True)
    g = geometry.sphere_geom(ray, casesmod.Sphere(C, r))
    exp = [t for t in (g.t_mid - g.h, g.t_mid + g.h) if t >= 0] if g.h2 > 0 else []
    return outcomes.sphere_prediction(g, budget, exp, first_hit)


def test_tangency_within_the_error_is_ambiguous_not_failed():
    budget = outcomes.SphereBudget(lat=1e-6, along=1e-6, r_lo=1.0, r_hi=1.0, rel_t=0.0)
    near = _sphere_prediction((0, 1 - 1e-9, -5), (0, 0, 1), (0, 0, 0), 1.0, budget)
    assert near.ambiguous and () in near.alternatives
    clear = _sphere_prediction((0, 0.5, -5), (0, 0, 1), (0, 0, 0), 1.0, budget)
    assert not clear.ambiguous
    assert outcomes.verdict(clear, clear.expected_ts)[0] == outcomes.AGREED
    assert outcomes.verdict(clear, ())[0] == outcomes.DISAGREED


def test_repeated_crossing_counts_once():
    iv = ((1.0, 1.1), (3.0, 3.1))
    assert outcomes.matches((1.05, 1.06, 3.05), iv, repeats=True)
    assert not outcomes.matches((1.05, 1.06, 3.05), iv, repeats=False)
    assert not outcomes.matches((1.05, 2.0, 3.05), iv, repeats=True)


# ---------------------------------------------------------------------------
# the report


def test_report_is_deterministic_and_says_what_ran(tmp_path, vectors):
    from conformance.crossval import report
    cv = CrossValidation(["mitsuba-scalar_rgb"], quiet=True)
    cv.run_file("plane", vectors["plane"][:40])
    cv.run_file("errors", [{}] * 3)
    meta = {"oracles": {"mitsuba-scalar_rgb": {"what": "Mitsuba", "ran": True, "why": ""},
                        "mitsuba-llvm_ad_rgb": {"what": "Mitsuba llvm", "ran": False,
                                                "why": "no libLLVM"}},
            "files": {"plane.json": 40}, "not_applicable": cv.not_applicable, "numpy_every": 1}
    texts = []
    for run in ("a", "b"):
        (tmp_path / run).mkdir()
        report.write(report.build(cv.tally.as_dict(), meta), tmp_path / run / "report.md",
                     tmp_path / run / "report.json")
        texts.append(((tmp_path / run / "report.md").read_text(),
                      (tmp_path / run / "report.json").read_text()))
    assert texts[0] == texts[1]
    md = texts[0][0]
    assert "**skipped**: no libLLVM" in md and "`errors`: 3 cases" in md


def test_cli_help():
    from conformance.crossval.__main__ import main
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0


def test_mitsuba_sphere_precision_is_what_its_source_says():
    """Mitsuba's `sphere` solves its quadratic in binary64 in scalar_rgb and in
    binary32 in llvm_ad_rgb (sphere.cpp, `Value`).  A near-grazing ray whose
    impact vector has full binary32 mantissas shows it: |o'|^2 - r^2 rounds
    in binary32 to a few per cent of h^2.  Each variant stays inside its own
    budget, and only the scalar one inside the other's."""
    import numpy as np
    from fractions import Fraction
    y = float(np.float32(0.6))
    z = float(np.float32(np.sqrt(1 - 1e-6 - y * y)))
    near = 5 - float(1 - Fraction(y) ** 2 - Fraction(z) ** 2) ** 0.5
    case = _hand_case("sphere", {
        "ray": {"origin": [-5.0, y, z], "direction": [1.0, 0.0, 0.0], "normalize": True},
        "sphere": {"center": [0.0, 0.0, 0.0], "radius": 1.0}},
        {"count": 2, "t": [near, 5 + (5 - near)]})
    from conformance.oracles.mitsuba_oracle import MitsubaOracle
    ray = geometry.ray_geom(case.origin, case.direction, True)
    errors = {}
    for variant in ("scalar_rgb", "llvm_ad_rgb") if LLVM else ("scalar_rgb",):
        hit = MitsubaOracle(variant).trace(case.objects, [ray])[0][0]
        errors[variant] = abs(hit.t - near)
        assert _grade_single(case, f"mitsuba-{variant}") == "agreed", variant
    assert errors["scalar_rgb"] < 2.5e-7           # the binary32 rounding of t alone
    if LLVM:
        assert errors["llvm_ad_rgb"] > 10 * errors["scalar_rgb"]


def test_a_wrong_reference_is_caught(decided, monkeypatch):
    """The reference's check against an oracle can fail: a reference whose t
    is off by one part in 10^4 disagrees with Mitsuba and trimesh."""
    from conformance.crossval import run
    real = run.reference_answer

    def off(case):
        ts, points = real(case)
        return [t * (1 + 1e-4) for t in ts], points

    monkeypatch.setattr(run, "reference_answer", off)
    for oracle in ("trimesh-embree", "mitsuba-scalar_rgb"):
        case = decided["sphere"][0]
        cv = CrossValidation([oracle], quiet=True)
        cv.run_file("sphere", [case])
        row = cv.tally.as_dict()[f"sphere/{case.family}"]
        assert row[oracle]["agreed"] == 1 and row[f"reference~{oracle}"]["disagreed"] == 1

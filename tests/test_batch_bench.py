"""The benchmark's code path on a few hundred rays (no timing is asserted), and
its exact roots against the generator's."""
import json

import numpy as np
import pytest

from bench import exact, vectors
from bench import run as bench_run
from bench import sweeps as bench_sweeps


def test_exact_roots_agree_with_the_committed_vectors():
    """bench/exact.py and conformance/generator are independent; on every
    normalize=False sphere case they must give the same bits."""
    if not vectors.SPHERE_VECTORS.exists():
        pytest.skip("no committed sphere vectors")
    doc = json.loads(vectors.SPHERE_VECTORS.read_text())
    checked = 0
    for case in doc["cases"]:
        if case["input"]["ray"]["normalize"]:
            continue
        ray, sphere = case["input_hex"]["ray"], case["input_hex"]["sphere"]
        roots = exact.sphere_roots([float.fromhex(x) for x in ray["origin"]],
                                   [float.fromhex(x) for x in ray["direction"]],
                                   [float.fromhex(x) for x in sphere["center"]],
                                   float.fromhex(sphere["radius"]))
        want = [float.fromhex(t) for t in case["expected_hex"]["t"]]
        assert list(roots) == want, case["id"]
        checked += 1
    assert checked > 100


def test_exact_roots_small_cases():
    assert exact.sphere_roots((0.0, 0, 0), (1.0, 0, 0), (2.0, 0, 0), 1.0) == (1.0, 3.0)
    assert exact.sphere_roots((0.0, 1, 0), (1.0, 0, 0), (5.0, 0, 0), 1.0) == (5.0,)   # tangent
    assert exact.sphere_roots((1.0, 0, 0), (1.0, 0, 0), (0.0, 0, 0), 1.0) == (0.0,)   # t = 0
    assert exact.sphere_roots((0.0, 0, 0), (1.0, 0, 0), (-5.0, 0, 0), 1.0) == ()      # behind
    # irrational roots 3 -+ sqrt(3/4), each rounded once (mpmath at 60 digits, an
    # independent check)
    import mpmath
    mpmath.mp.dps = 60
    want = tuple(float(3 + s * mpmath.sqrt(mpmath.mpf(3) / 4)) for s in (-1, 1))
    assert exact.sphere_roots((0.0, 0, 0), (1.0, 0, 0), (3.0, 0.5, 0), 1.0) == want
    # r = float(sqrt 2) is not sqrt 2: r^2 - 1 = 1 + 4.4e-16, whose root rounds up
    assert exact.sphere_roots((0.0, 0, 0), (1.0, 0, 0), (0.0, 1, 0), 2.0 ** 0.5) == \
        (float(mpmath.sqrt(mpmath.mpf(2.0 ** 0.5) ** 2 - 1)),)


def test_benchmark_smoke(tmp_path, capsys):
    result = bench_run.main(["--rays", "300", "--rounds", "1", "--family-rays", "60",
                             "--vector-sample", "2", "--out", str(tmp_path / "r.json")])
    names = {m["name"] for m in result["methods"]}
    assert {"reference-stable", "jit-stable-32", "numpy-lab-64", "mitsuba-llvm",
            "embree", "trimesh-numpy"} <= names
    by = {m["name"]: m for m in result["methods"]}
    # the stable formula at binary64: a few ulps on well-conditioned rays, the lab's
    # formula loses a far sphere (these are accuracy facts, not timings)
    assert by["numpy-stable-64"]["errors"]["well-conditioned"]["max_ulps"] <= 8
    assert by["numpy-lab-64"]["errors"]["far-sphere"]["wrong_verdict"] > 0
    assert by["jit-stable-64"]["errors"] == by["numpy-stable-64"]["errors"]
    assert all(m["rays_per_second"] > 0 for m in result["methods"])
    out = capsys.readouterr().out
    assert "goals (ratios measured in this run" in out and "Mitsuba llvm" in out
    assert json.loads((tmp_path / "r.json").read_text())["methods"]


def test_report_renders_from_a_smoke_run(tmp_path):
    from bench.report.__main__ import main as report
    bench_run.main(["--rays", "200", "--rounds", "1", "--family-rays", "30",
                    "--vector-sample", "1", "--out", str(tmp_path / "results.json"),
                    "--only", "numpy-stable-32", "numpy-lab-64", "embree"])
    bench_sweeps.main(["--quick", "--out", str(tmp_path)])
    report(["--bench", str(tmp_path), "--out", str(tmp_path / "report")])
    for name in ("speed_error.svg", "distance.svg", "picture.svg", "growth.svg", "tables.md"):
        assert (tmp_path / "report" / name).stat().st_size > 1000
    first = (tmp_path / "report" / "picture.svg").read_bytes()
    report(["--bench", str(tmp_path), "--out", str(tmp_path / "again")])
    assert (tmp_path / "again" / "picture.svg").read_bytes() == first   # deterministic

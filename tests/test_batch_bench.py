"""The benchmark's code path on a few hundred rays (no timing is asserted), and
its exact roots against the generator's."""
import contextlib
import io
import json
import re
import warnings

import numpy as np
import pytest

import committed_vectors
from bench import exact, goals, measure, vectors
from bench import run as bench_run
from bench import sweeps as bench_sweeps


def test_exact_roots_agree_with_the_committed_vectors():
    """bench/exact.py and conformance/generator are independent; on every
    normalize=False sphere case they must give the same bits."""
    committed_vectors.require()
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


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """One tiny run of the benchmark (every method, meshes of 80 triangles) and of
    the sweeps, shared by the tests below: its console output and its directory."""
    out = tmp_path_factory.mktemp("bench")
    # make's benchmark must print no warning: any warning raised here fails the run.
    with contextlib.redirect_stdout(io.StringIO()) as console, warnings.catch_warnings():
        warnings.simplefilter("error")
        result = bench_run.main(["--rays", "300", "--rounds", "1", "--family-rays", "60",
                                 "--vector-sample", "2", "--mesh-subdivisions", "1",
                                 "--out", str(out / "results.json")])
        bench_sweeps.main(["--quick", "--out", str(out)])
    return result, console.getvalue(), out


@pytest.mark.slow    # the benchmark's smoke run: make check-slow (make runs the benchmark itself)
def test_benchmark_smoke(smoke):
    result, console, out = smoke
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
    assert "goals (ratios measured in this run" in console and "Mitsuba llvm" in console
    assert json.loads((out / "results.json").read_text())["methods"]


@pytest.mark.slow    # the benchmark's smoke run: make check-slow (make runs the benchmark itself)
def test_goals_are_marked_met_or_missed(smoke):
    """Every goal with a bound is met or missed by the number printed beside it,
    in the console as in the summary of `make` (one definition: bench.goals)."""
    result, console, out = smoke
    bounded = [g for g in result["goals"] if g["op"]]
    assert len(bounded) >= 10
    for g, line in zip(result["goals"], goals.lines(result["goals"])):
        if g["op"]:
            assert line.split()[0] == goals.verdict(g) in ("met", "missed")
        else:
            assert line.startswith(" ")
        assert line in console
    wrong = next(g for g in bounded if "wrong verdicts, bench rays" in g["measured"])
    assert goals.verdict(dict(wrong, value=0)) == "met"
    assert goals.verdict(dict(wrong, value=1)) == "missed"
    assert goals.verdict(dict(wrong, value=None)) == "missed"


@pytest.mark.slow    # the benchmark's smoke run: make check-slow (make runs the benchmark itself)
def test_summary_marks_the_same_goals(smoke, monkeypatch, capsys):
    from tools import summary
    result, _, out = smoke
    monkeypatch.setattr(summary, "BENCH", out / "results.json")
    summary.bench()
    printed = capsys.readouterr().out
    for line in goals.lines(result["goals"]):
        assert line in printed


@pytest.mark.slow    # the benchmark's smoke run: make check-slow (make runs the benchmark itself)
def test_console_shows_no_nonsense(smoke):
    """No nan or inf in the console's tables."""
    _, console, _ = smoke
    assert not re.search(r"\b(nan|inf)\b", console)


def test_a_root_at_zero_is_no_infinite_error():
    """An exact root at t = 0 has the smallest subnormal for its ulp, so an
    answer of 1e-3 there is an error beyond binary64's range in ulps: inf,
    without a warning, and left out of the error statistics (flagged
    root-near-zero, or exactly 0 in an `exact` case), which stay finite."""
    committed_vectors.require()
    cases = vectors.load("binary64")
    zero = cases.t == 0
    assert zero.sum() > 10
    t_hat = cases.t.copy()
    t_hat[zero] = 1e-3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isinf(measure.ulps(t_hat[zero], cases.t[zero], "binary64")).all()
        stats = vectors.statistics(cases, t_hat, "binary64")
    numbers = [v for s in stats.values() for v in s.values() if isinstance(v, float)]
    numbers += [v for b in stats["all"]["by_condition"] for v in b.values()
                if isinstance(v, float)]
    assert numbers and all(np.isfinite(numbers))


@pytest.mark.slow    # the benchmark's smoke run: make check-slow (make runs the benchmark itself)
def test_report_renders_from_a_smoke_run(smoke, tmp_path):
    from bench.report import figures
    from bench.report.__main__ import main as report
    _, _, out = smoke
    report(["--bench", str(out), "--out", str(tmp_path / "report")])
    for name in ("speed_error.svg", "distance.svg", "picture.svg", "growth.svg", "tables.md"):
        assert (tmp_path / "report" / name).stat().st_size > 1000
    sweeps = json.loads((out / "sweeps.json").read_text())
    # with the generator's timing beside the benchmark's, its goal joins the table
    measured = goals.generator({"median": 4e4, "min": 3e4, "max": 5e4},
                               {"median": 12.0, "min": 11.0, "max": 13.0}, 10_000)
    (tmp_path / "bench").mkdir()
    for name in ("results.json", "sweeps.json", "picture.npz"):
        (tmp_path / "bench" / name).write_bytes((out / name).read_bytes())
    (tmp_path / "bench" / "generator.json").write_text(json.dumps({"goals": measured}))
    report(["--bench", str(tmp_path / "bench"), "--out", str(tmp_path / "report2")])
    table = (tmp_path / "report2" / "tables.md").read_text().split("\n## Goals\n")[1]
    assert measured[0]["measured"] in table and "missed" in table
    again = tmp_path / "again.svg"                                     # deterministic
    figures.picture(dict(np.load(out / "picture.npz")), sweeps["picture_distance"], again)
    assert again.read_bytes() == (tmp_path / "report" / "picture.svg").read_bytes()

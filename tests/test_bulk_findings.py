"""spec/14's bulk findings table is bench/bulk_findings.py's rendering of its JSON (the
numbers are generated, never pasted), the JSON is of the runs the script makes, and what the
text says of the kernels holds in it."""
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from bench import bulk_findings

ROOT = Path(__file__).resolve().parent.parent
START = "<!-- bulk findings table: python -m bench.bulk_findings --markdown -->\n"
END = "\n<!-- end of the bulk findings table -->"


@pytest.fixture(scope="module")
def data():
    return json.loads(bulk_findings.JSON.read_text())


def test_the_spec_table_is_the_json_rendered(data):
    text = (ROOT / "spec" / "14-findings.md").read_text()
    table = text.split(START, 1)[1].split(END, 1)[0]
    assert table == bulk_findings.markdown(data)


def test_the_json_holds_every_run_of_the_script(data):
    runs = [(r["family"], r["precision"], r["kernel"]) for r in data["runs"]]
    assert runs == list(bulk_findings.RUNS)
    for r in data["runs"]:
        assert r["cases"] + r["skipped"] == bulk_findings.cases_of(r["family"], r["count"])
        assert r["failures_per_million"] == 1e6 * r["failed"] / r["cases"]
        assert r["failed"] + r["acceptable"] <= r["cases"] and r["ulps"]["answers"] <= r["cases"]
        assert len(r["worst"]) == min(r["failed"], bulk_findings.REASONS)
        assert sum(r["failed_as"].values()) == r["failed"]
    # the rows of a family and precision were soaked together: on the same cases
    for (family, precision), kernels in bulk_findings.blocks(bulk_findings.RUNS).items():
        rows = [r for r in data["runs"] if (r["family"], r["precision"]) == (family, precision)]
        assert len({(r["count"], r["seed"], r["cases"]) for r in rows}) == 1, (family, precision)


def test_what_the_text_says_of_the_kernels_holds_in_the_json(data):
    """spec/14 "Fresh cases in bulk": the lab's quadratic fails sphere/random at both
    precisions; the stable formulation passes every case but some far-sphere ones at
    binary64, misses of a unit sphere about 2^52 away that the line, with the direction
    rounded as the kernel rounds it, passes well inside (the formulation's l, not the
    rounding, is the cause); the other kernels pass every case; the rounds-once kernels'
    errors are at most half an ulp at binary32 and none at binary64; Mitsuba fails only
    directions that are not unit, Embree through trimesh only rays within 1e-5 of parallel.
    A row that breaks one is a finding: the text is to say it, not the test to loosen."""
    from conformance.clients.python import adapter
    from conformance.generator import fresh
    kernels = bulk_findings.KERNELS
    passing = {kernels[k] for k in ("stable", "rounded", "plane", "scene")}
    far = ("sphere/far-sphere", "binary64", kernels["stable"])
    for r in data["runs"]:         # the project's own kernels (another's rows say their own)
        kind = bulk_findings.label(r["kernel"])
        if kind == kernels["lab"] and r["family"] == "sphere/random":
            assert r["failed"] > 0, r
        if (r["family"], r["precision"], kind) == far:
            assert r["failed"] > 0 and all(w["reason"] == "count 0 (no t), expected 2"
                                           for w in r["worst"]), r
            for w in r["worst"]:    # the sphere 2^52 or so away, the ray at its center
                case = fresh.regenerate(w["id"])
                ray, sphere = case.input["ray"], case.input["sphere"]
                assert ray["normalize"] and sphere["radius"] == 1, w
                assert 2 ** 51 < max(map(abs, sphere["center"])) < 2 ** 60, w
                assert adapter.answer(case.line).split()[1] == "0", w   # the reference's too
                assert _distance_to_line(ray, sphere) < sphere["radius"] / 4, w
        elif kind == kernels["mitsuba"]:
            for w in r["worst"]:    # the foot's distance taken as its parameter
                assert not fresh.regenerate(w["id"]).input["ray"]["normalize"], w
        elif kind == kernels["embree"]:
            for w in r["worst"]:    # trimesh's PARALLEL drop
                case = fresh.regenerate(w["id"])
                assert w["reason"].startswith("count 0") and _cosine(case) <= 1e-5, w
        elif kind in passing:
            assert r["failed"] == 0, r
        if kind == kernels["rounded"]:
            assert r["ulps"]["max"] <= (0.5 if r["precision"] == "binary32" else 0), r
    assert {bulk_findings.label(r["kernel"]) for r in data["runs"]} >= passing | {kernels["lab"]}


def test_a_subset_of_the_runs_is_named_and_replaces_its_rows(data, tmp_path, capsys):
    assert bulk_findings.selected(["plane/random"]) == [r for r in bulk_findings.RUNS
                                                        if r[0] == "plane/random"]
    assert bulk_findings.selected(kernels=["lab64"]) == [r for r in bulk_findings.RUNS
                                                         if r[2] == "lab64"]
    for option, argv in (("--only", ["--only", "sphere/nowhere"]),
                         ("--kernels", ["--kernels", "lab16"])):
        with pytest.raises(SystemExit):
            bulk_findings.main(argv + ["--json", str(tmp_path / "x.json")])
        assert f"{option}: " in capsys.readouterr().err
    out = tmp_path / "findings.json"
    kept = next(r for r in data["runs"] if r["kernel"] == "plane64")
    out.write_text(json.dumps({"runs": [kept]}))
    assert bulk_findings.main(["--count", "3000", "--workers", "0", "--only", "sphere/random",
                               "--kernels", "lab64", "stable64", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["runs"]
    assert [(r["family"], r["precision"], r["kernel"]) for r in rows] == [
        ("sphere/random", "binary64", "lab64"), ("sphere/random", "binary64", "stable64"),
        ("plane/random", "binary64", "plane64")]
    lab, stable = rows[:2]
    assert rows[2] == kept and lab["cases"] == stable["cases"] == 3000
    assert lab["failed"] > bulk_findings.KEEP and stable["failed"] == 0
    assert lab["worst"][0]["id"].startswith("sphere/random/p2026-")


@pytest.mark.parametrize("precision", ["binary32", "binary64"])
def test_the_scene_kernel_passes_the_room(precision):
    """bench.bulk_kernels' scene kernels (the closest hit, no normal) on scene/room: every
    case passes; one object moved far away is seen to fail."""
    from bench import bulk_kernels
    from conformance.bulk import api, grade
    columns = api.draw("scene/room", 40, 3, precision)
    kernel = getattr(bulk_kernels, f"scene{precision[-2:]}")
    answers = kernel(columns.inputs)
    assert set(grade.statuses(columns, answers)) == {"pass"}
    assert (answers["index"] >= 0).any() and not answers["normals"].any()
    wrong = dict(answers, t=np.where(answers["index"] >= 0, answers["t"] * 1.01, answers["t"]))
    assert "fail" in grade.statuses(columns, wrong)


def _unit(v):
    """The binary64 unit vector of v, as the kernels' normalization gives it."""
    length = math.sqrt(sum(x * x for x in v))
    return [x / length for x in v]


def _distance_to_line(ray, sphere):
    """The exact distance of the center from the ray's line, the direction as rounded."""
    d = [Fraction(x) for x in _unit(ray["direction"])]
    f = [Fraction(c) - Fraction(p) for c, p in zip(sphere["center"], ray["origin"])]
    fd, dd = sum(a * b for a, b in zip(f, d)), sum(x * x for x in d)
    return math.sqrt(sum(x * x for x in f) - fd * fd / dd)


def _cosine(case):
    """|D.N| / (|D| |N|) of a plane case, in binary64."""
    d, n = _unit(case.input["ray"]["direction"]), _unit(case.input["plane"]["normal"])
    return abs(sum(a * b for a, b in zip(d, n)))

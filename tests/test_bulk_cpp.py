"""The C++ batch client (conformance/clients/cpp/batch.cc) over bulk files: fresh binary32
exports answered by the lab's classes and graded with `scenery bulk grade`, with no failure
where the line-protocol driver passes, and answers bit for bit the line driver's.

Built once, into build/cpp-tests/ (cpp_builds.py; skipped, with the reason, where g++ or make
is missing).
"""
import json
import shutil
import subprocess

import numpy as np
import pytest

from conformance.bulk import files, npy
from conformance.generator import fresh
from conformance.precision import to_binary32
from conformance.runner import session
from conformance.runner.cli import main
from conformance.suite import Suite

import cpp_builds

COUNT = 2000
FAMILIES = ("sphere/random", "plane/random")


@pytest.fixture(scope="module")
def builds():
    """The folder of the stable and rounded builds' batch clients and the stable line driver."""
    return cpp_builds.build("batch", "stable/driver")


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    """{family: export directory} of COUNT fresh binary32 cases at seed 2026."""
    root = tmp_path_factory.mktemp("exports")
    out = {}
    for family in FAMILIES:
        out[family] = root / family.replace("/", "-")
        assert main(["bulk", "export", "--family", family, "--count", str(COUNT), "--seed", "2026",
                     "--precision", "binary32", "--out", str(out[family])], prog="scenery") == 0
    return out


def run_batch(builds, build, export, answers):
    return subprocess.run([str(builds / build / "batch"), str(export), str(answers)],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("build", ["stable", "rounded"])
@pytest.mark.parametrize("family", FAMILIES)
def test_the_batch_client_passes_every_fresh_case(builds, exports, tmp_path, capsys, build, family):
    done = run_batch(builds, build, exports[family], tmp_path / "answers")
    assert done.returncode == 0, done.stderr
    report = tmp_path / "report.json"
    status = main(["bulk", "grade", str(exports[family]), str(tmp_path / "answers"),
                   "--json", str(report)], prog="scenery")
    graded = json.loads(report.read_text())
    # A failure here is a finding about the formulas or the tolerances: never loosen to pass.
    assert status == 0 and graded["failed"] == 0 and graded["cases"] == COUNT, \
        (graded["failures"][:10], capsys.readouterr().out)


@pytest.mark.parametrize("family", FAMILIES)
def test_the_batch_answers_are_the_line_drivers(builds, exports, tmp_path, family):
    """The same classes through the line protocol: the line-protocol run passes the same cases,
    and its answers, read back as floats, are the batch client's bit for bit."""
    assert run_batch(builds, "stable", exports[family], tmp_path / "answers").returncode == 0
    columns = files.read(exports[family])
    answers = files.read_answers(tmp_path / "answers", columns)
    cases = [fresh.regenerate(case_id) for case_id in columns.ids()]
    suite = Suite("fresh")
    suite.cases = {c.id: c for c in cases}
    suite.generator_version, suite.suite_version, suite.digest = "", "", "(fresh cases)"
    command = [str(builds / "stable" / "driver")]
    report = session.grade_command(suite, cases, "binary32", command, timeout=300)
    assert not report.problems and not report.failed, (report.problems, report.failed[:5])
    text = "".join(c.line + "\n" for c in cases)
    done = subprocess.run(command, input=text, capture_output=True, text=True, timeout=300)
    lines = {w[0]: w[1:] for w in (line.split() for line in done.stdout.splitlines())}
    sphere = family.startswith("sphere/")
    for row, case in enumerate(cases):
        words = lines[case.id]
        if words == ["error"]:
            assert answers["kind"][row] == 4, case.id
            continue
        assert answers["kind"][row] == 0, case.id
        if sphere:
            assert int(words[0]) == answers["count"][row], (case.id, words)
        theirs = np.array([to_binary32(float(w)) for w in words[1 if sphere else 0:]])
        mine = np.array([answers[f"value{i}"][row] for i in range(len(theirs))])
        assert np.array_equal(theirs, mine, equal_nan=True), (case.id, words, mine)
        assert np.array_equal(np.signbit(theirs), np.signbit(mine)), (case.id, words, mine)


def test_the_client_reads_numpys_own_files_and_refuses_what_it_cannot_answer(builds, exports, tmp_path):
    export = tmp_path / "export"
    shutil.copytree(exports["sphere/random"], export)
    radius = export / "inputs" / "radius.npy"
    with open(radius, "wb") as f:     # numpy's version 2.0 header: parsed, not assumed
        np.lib.format.write_array(f, np.load(exports["sphere/random"] / "inputs" / "radius.npy"),
                                  version=(2, 0))
    assert run_batch(builds, "stable", export, tmp_path / "a").returncode == 0
    assert run_batch(builds, "stable", exports["sphere/random"], tmp_path / "b").returncode == 0
    (tmp_path / "b" / "stray.npy").write_bytes(b"")
    done = run_batch(builds, "stable", exports["sphere/random"], tmp_path / "b")     # replaced whole
    assert done.returncode == 0 and not (tmp_path / "b" / "stray.npy").exists(), done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "b", "export"]     # no temporary left
    for name in ("kind", "count", "value0", "value1"):
        assert (tmp_path / "a" / f"{name}.npy").read_bytes() == (tmp_path / "b" / f"{name}.npy").read_bytes()
        assert np.load(tmp_path / "a" / f"{name}.npy").shape == (COUNT,)
    np.save(radius, np.zeros(COUNT, dtype=np.float32))
    done = run_batch(builds, "stable", export, tmp_path / "c")
    assert done.returncode == 2 and "radius.npy holds '<f4' values, not '<f8'" in done.stderr
    npy.write(radius, np.full(COUNT, 0.1))           # 0.1 is no binary32 number
    done = run_batch(builds, "stable", export, tmp_path / "c")
    assert done.returncode == 2 and "not a binary32 number" in done.stderr
    radius.write_bytes(b"junk")
    done = run_batch(builds, "stable", export, tmp_path / "c")
    assert done.returncode == 2 and "is not a .npy file" in done.stderr
    assert not (tmp_path / "c").exists()
    wide = tmp_path / "wide"
    assert main(["bulk", "export", "--family", "plane/random", "--count", "3", "--out", str(wide)],
                prog="scenery") == 0
    done = run_batch(builds, "stable", wide, tmp_path / "c")
    assert done.returncode == 2 and "export with --precision binary32" in done.stderr
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    done = run_batch(builds, "stable", exports["plane/random"], mine)
    assert done.returncode == 2 and "give a new one" in done.stderr
    assert (mine / "notes.txt").read_text() == "keep"


def test_the_benchmark_runs_both_paths_and_says_met_or_missed(builds, tmp_path, capsys):
    """bench/bulk_files.py on a few cases: both paths pass, the goal is printed met or missed
    (the rate itself is not a test's business)."""
    from bench import bulk_files, goals
    out = tmp_path / "bench.json"
    assert bulk_files.main(["--count", "30", "--family", "plane/random", "--json", str(out),
                            "--build", str(builds)]) == 0
    result = json.loads(out.read_text())
    assert [r["failed"] for r in result["rows"]] == [0] and result["rows"][0]["line_status"] == 0
    decided = [g for g in result["goals"] if g["op"]]
    assert len(decided) == 1 and decided[0]["bound"] == goals.BULK_FILES_RATE
    assert goals.verdict(decided[0]) in capsys.readouterr().out

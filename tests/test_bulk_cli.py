"""scenery bulk export|grade (conformance/bulk/cli.py): an export graded with its own exact
answers passes, wrong answers fail by their ids, and bad usage says what to do."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conformance.bulk import files
from conformance.runner.cli import main

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("bulk") / "cases"
    assert main(["bulk", "export", "--family", "sphere/random", "--count", "60", "--seed", "9",
                 "--precision", "binary32", "--out", str(out)], prog="scenery") == 0
    return out


def answers_of(columns, change=None):
    answers = {name: values.copy() for name, values in columns.expected.items()}
    if change:
        change(answers)
    return answers


def test_the_export_is_the_bulk_cases(exported):
    """A bulk family exports its bulk cases (ids pSEED-SERIAL), the columns bulk.draw gives."""
    from conformance.bulk import api
    columns = files.read(exported)
    assert columns.ids()[:2] == ["sphere/random/p9-1", "sphere/random/p9-2"] and len(columns) == 60
    drawn = api.draw("sphere/random", 60, seed=9, precision=columns.precision, fast=False)
    for table in ("inputs", "expected", "outcomes"):
        mine, theirs = getattr(columns, table), getattr(drawn, table)
        assert mine.keys() == theirs.keys()
        for name in mine:
            assert np.array_equal(mine[name], theirs[name], equal_nan=True), (table, name)


def test_the_exact_answers_pass(exported, tmp_path, capsys):
    columns = files.read(exported)
    files.write_answers(answers_of(columns), columns, tmp_path / "answers")
    report, junit = tmp_path / "report.json", tmp_path / "report.xml"
    assert main(["bulk", "grade", str(exported), str(tmp_path / "answers"), "--json", str(report),
                 "--junit", str(junit)], prog="scenery") == 0
    out = capsys.readouterr().out
    assert "PASS: 60 passed, 0 acceptable, 0 failed." in out
    data = json.loads(report.read_text())
    assert data["failed"] == 0 and data["cases"] == 60 and data["report_format"] == 1
    assert 'failures="0"' in junit.read_text() and "sphere/random" in junit.read_text()


def test_wrong_answers_fail_by_their_ids(exported, tmp_path, capsys):
    columns = files.read(exported)
    hit = int(np.flatnonzero(columns.expected["count"] >= 1)[0])
    miss = int(np.flatnonzero(columns.expected["count"] == 0)[0])

    def wrong(answers):
        answers["value0"][hit] = 1e30                       # a t far off
        answers["kind"][miss] = 4                            # 'error' to a case with an answer
    files.write_answers(answers_of(columns, wrong), columns, tmp_path / "answers")
    report = tmp_path / "report.json"
    assert main(["bulk", "grade", str(exported), str(tmp_path / "answers"), "--json", str(report)],
                prog="scenery") == 1
    out = capsys.readouterr().out
    assert "2 failed" in out
    failures = json.loads(report.read_text())["failures"]
    assert sorted(f["id"] for f in failures) == sorted(columns.ids([hit, miss]))
    assert columns.ids([min(hit, miss)])[0] in out


def test_bad_usage_says_what_to_do(exported, tmp_path, capsys):
    assert main(["bulk", "export", "--family", "no-such", "--count", "3", "--out",
                 str(tmp_path / "x")], prog="scenery") == 2
    assert "no-such" in capsys.readouterr().err
    assert main(["bulk", "export", "--family", "sphere/range-binary64", "--count", "3",
                 "--precision", "binary32", "--out", str(tmp_path / "x")], prog="scenery") == 2
    assert "binary64 inputs only" in capsys.readouterr().err
    assert main(["bulk", "grade", str(exported), str(tmp_path)], prog="scenery") == 2
    assert "not a bulk answers directory" in capsys.readouterr().err
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("")
    assert main(["bulk", "export", "--family", "plane/random", "--count", "3", "--out",
                 str(tmp_path / "mine")], prog="scenery") == 2
    assert "give a new directory" in capsys.readouterr().err


def test_without_numpy_it_says_what_to_install(tmp_path):
    code = ("import sys; sys.modules['numpy'] = None\n"
            "from conformance.runner.cli import main\n"
            f"sys.exit(main(['bulk', 'export', '--family', 'sphere/random', '--count', '1', "
            f"'--out', {str(tmp_path / 'x')!r}], prog='scenery'))")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 2 and "pip install 'scenery[bulk]'" in done.stderr, done.stderr
    assert not (tmp_path / "x").exists()


def test_help_explains_the_layout():
    done = subprocess.run([sys.executable, "-m", "conformance", "bulk", "--help"], cwd=ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 0
    for words in ("manifest.json", "inputs/NAME.npy", "'<f8'", "scenery-bulk-answers", "spec/09"):
        assert words in done.stdout


def test_a_scene_export_graded_with_its_exact_answers_passes(tmp_path, capsys):
    out = tmp_path / "scenes"
    assert main(["bulk", "export", "--family", "scene/room", "--count", "20", "--out", str(out)],
                prog="scenery") == 0
    columns = files.read(out)
    files.write_answers(answers_of(columns), columns, tmp_path / "answers")
    assert main(["bulk", "grade", str(out), str(tmp_path / "answers")], prog="scenery") == 0
    assert "PASS: 20 passed, 0 acceptable, 0 failed." in capsys.readouterr().out


def test_every_operation_with_columns_exports(tmp_path, capsys):
    """point_at and normal_at have no bulk draw: their fresh cases, built exactly, export."""
    for family in ("point_at/random", "normal_at/random"):
        assert main(["bulk", "export", "--family", family, "--count", "2", "--out",
                     str(tmp_path / family.replace("/", "-"))], prog="scenery") == 0
        columns = files.read(tmp_path / family.replace("/", "-"))
        assert columns.ids() == [f"{family}/s0-1", f"{family}/s0-2"]

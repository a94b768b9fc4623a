"""conformance/bulk/files.py: a Columns exported as .npy files and a manifest and read back
whole, the answers directory read with errors naming the file or column, directories
written atomically."""
import json
import re
from pathlib import Path

import numpy as np
import pytest

from conformance import operations
from conformance.bulk import files, npy
from conformance.bulk.columns import fresh_columns
from conformance.generator import fresh

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def spheres():
    return fresh_columns("sphere/random", 7, range(5, 45), "binary32")


def same(a, b):
    assert a.keys() == b.keys()
    for name in a:
        assert a[name].dtype == b[name].dtype and np.array_equal(a[name], b[name], equal_nan=True), name


@pytest.mark.parametrize("family, precision", [("sphere/random", "binary32"),
                                               ("plane/random", "binary64"),
                                               ("scene/room", "binary64")])
def test_an_export_reads_back_as_the_same_columns(tmp_path, family, precision):
    columns = fresh_columns(family, 3, range(1, 31), precision)
    files.export(columns, tmp_path / "out")
    back = files.read(tmp_path / "out")
    assert (back.operation, back.family, back.precision, back.seed) == \
        (columns.operation, family, precision, 3)
    assert back.serials.tolist() == list(range(1, 31))
    assert back.ids() == columns.ids() == [fresh.fresh_id(family, 3, s) for s in range(1, 31)]
    same(back.inputs, columns.inputs)
    same(back.expected, columns.expected)
    same(back.outcomes, columns.outcomes)


def test_the_manifest_names_every_column_with_its_meaning(tmp_path, spheres):
    data = files.export(spheres, tmp_path / "out")
    assert json.loads((tmp_path / "out" / "manifest.json").read_text()) == data
    assert [data[f] for f in ("family", "seed", "precision", "count", "first_serial", "last_serial")] \
        == ["sphere/random", 7, "binary32", 40, 5, 44]
    assert data["id_prefix"] + "5" == spheres.ids([0])[0]
    records = {(r["role"], r["name"]): r for r in data["columns"]}
    meanings = {c.name: c.meaning for c in operations.OPERATIONS["sphere"].layout.input_columns()}
    for name in spheres.inputs:
        r = records["input", name]
        assert r["meaning"] == meanings[name] and r["file"] == f"inputs/{name}.npy"
        assert r["dtype"] == ("<i8" if name == "normalize" else "<f8") and r["shape"] == [40]
    assert records["outcome", "t_lo0"]["shape"] == [data["outcome_count"]]
    assert {r["role"] for r in data["columns"]} == {"input", "case", "expected", "outcome"}
    for r in data["columns"]:               # every file is what its record says
        values = np.load(tmp_path / "out" / r["file"])
        assert values.dtype.str == r["dtype"] and list(values.shape) == r["shape"]
    assert [a["name"] for a in data["answers"]] == ["kind", "count", "value0", "value1"]
    assert all(a["role"] == "answer" and a["shape"] == [40] for a in data["answers"])


def test_answers_round_trip(tmp_path, spheres):
    exact = operations.answer_columns("sphere", [operations.OPERATIONS["sphere"].layout.form.expected_answer({"count": 0})] * 40)
    files.write_answers(exact, spheres, tmp_path / "answers", implementation="no hits")
    back = files.read_answers(tmp_path / "answers", spheres)
    assert list(back) == ["kind", "count", "value0", "value1"]
    assert back["count"].tolist() == [0] * 40 and back["value0"].tolist() == [-1.0] * 40


def answers_dir(tmp_path, columns):
    answers = {k: v.copy() for k, v in columns.expected.items()}
    files.write_answers(answers, columns, tmp_path / "answers")
    return tmp_path / "answers"


def test_answers_with_a_missing_short_or_mistyped_column_are_named(tmp_path, spheres):
    where = answers_dir(tmp_path, spheres)
    (where / "value1.npy").unlink()
    with pytest.raises(files.BulkFileError, match="column value1: .*value1.npy is missing"):
        files.read_answers(where, spheres)
    npy.write(where / "value1.npy", np.zeros(39))
    with pytest.raises(files.BulkFileError, match="column value1: .*holds 39 values, not 40"):
        files.read_answers(where, spheres)
    np.save(where / "value1.npy", np.zeros(40, dtype=np.float32))
    with pytest.raises(files.BulkFileError, match="column value1: .*'<f4' values, not '<f8'"):
        files.read_answers(where, spheres)
    (where / "value1.npy").write_text("not numbers")
    with pytest.raises(files.BulkFileError, match="column value1: .*is not a .npy file"):
        files.read_answers(where, spheres)
    data = json.loads((where / "manifest.json").read_text())
    data["columns"] = [r for r in data["columns"] if r["name"] != "count"]
    (where / "manifest.json").write_text(json.dumps(data))
    with pytest.raises(files.BulkFileError, match="no record of the answer column 'count'"):
        files.read_answers(where, spheres)


def test_answers_to_other_cases_are_refused(tmp_path, spheres):
    where = answers_dir(tmp_path, spheres)
    other = fresh_columns("sphere/random", 8, range(5, 45), "binary32")
    with pytest.raises(files.BulkFileError, match="seed 7, but the export's is 8"):
        files.read_answers(where, other)
    with pytest.raises(files.BulkFileError, match="is missing: .* not a bulk answers directory"):
        files.read_answers(tmp_path, spheres)
    with pytest.raises(files.BulkFileError, match="format 'scenery-bulk-answers', not 'scenery-bulk'"):
        files.read(where)


def test_a_damaged_export_is_named(tmp_path, spheres):
    files.export(spheres, tmp_path / "out")
    (tmp_path / "out" / "outcomes" / "t_hi1.npy").unlink()
    with pytest.raises(files.BulkFileError, match="column t_hi1: .*outcomes/t_hi1.npy is missing"):
        files.read(tmp_path / "out")
    files.export(spheres, tmp_path / "out")
    data = json.loads((tmp_path / "out" / "manifest.json").read_text())
    data["columns"] = [r for r in data["columns"] if r["name"] != "radius"]
    (tmp_path / "out" / "manifest.json").write_text(json.dumps(data))
    with pytest.raises(files.BulkFileError, match="no record of the input column.s. radius"):
        files.read(tmp_path / "out")
    (tmp_path / "out" / "manifest.json").write_text("{")
    with pytest.raises(files.BulkFileError, match="cannot be read as JSON"):
        files.read(tmp_path / "out")


def test_an_export_replaces_an_export_but_nothing_else(tmp_path, spheres):
    out = tmp_path / "out"
    files.export(spheres, out)
    (out / "inputs" / "stray.npy").write_bytes(b"")
    files.export(fresh_columns("plane/random", 1, range(1, 4), "binary32"), out)
    assert files.read(out).family == "plane/random" and not (out / "inputs" / "stray.npy").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]        # no temporary left
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(FileExistsError, match="not a directory this command wrote"):
        files.export(spheres, mine)
    assert (mine / "notes.txt").read_text() == "keep"


def test_an_interrupted_export_leaves_the_old_one(tmp_path, spheres, monkeypatch):
    out = tmp_path / "out"
    files.export(spheres, out)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def broken(path, values, descr=None):
        raise KeyboardInterrupt
    monkeypatch.setattr(npy, "write", broken)
    with pytest.raises(KeyboardInterrupt):
        files.export(fresh_columns("plane/random", 1, range(1, 4), "binary32"), out)
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_serials_must_be_consecutive(tmp_path):
    columns = fresh_columns("plane/random", 1, [1, 3], "binary32")
    with pytest.raises(ValueError, match="consecutive"):
        files.export(columns, tmp_path / "out")


def test_spec_09_names_every_field_and_column_of_the_layout(tmp_path):
    """spec/09's "Bulk files" documents the layout files.py writes: every manifest field of
    both directories, and every column of a sphere's and a plane's export and answers."""
    from conformance.sections import section_text
    text = section_text((ROOT / "spec" / "09-conformance.md").read_text(), "Bulk files")
    for field in files.MANIFEST_FIELDS + files.ANSWERS_FIELDS:
        assert f"`{field}`" in text, field
    for family in ("sphere/random", "plane/random", "scene/room"):
        data = files.manifest(fresh_columns(family, 1, range(1, 3), "binary64"))
        for record in data["columns"] + data["answers"]:
            name = re.sub(r"^object\d+_", "objectK_", record["name"])
            ranged = re.sub(r"\d$", "", name)
            assert f"`{name}`" in text or f"`{ranged}0`..`{ranged}{2 if 'shape' not in name else 3}`" \
                in text, name
    for role, folder in files.ROLES.items():
        assert f"`{folder}/NAME.npy` | `{role}`" in text

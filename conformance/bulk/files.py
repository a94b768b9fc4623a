"""Bulk files: a Columns as a directory of .npy files and a manifest, and the answers to it
(spec/09, "Bulk files").

An export directory, what `scenery bulk export` writes:

    manifest.json          what the directory holds (MANIFEST_FIELDS), each column's record
    inputs/NAME.npy        one per input column, one row per case   (role "input")
    expected/NAME.npy      the exact answer, one row per case        (role "expected")
    outcomes/NAME.npy      one row per outcome (valid, acceptable)   (role "outcome")

A subdirectory per role, because the roles share names (`count` is an expected
and an outcome column).  Every column is a 1-D '<f8' or '<i8' array (npy.py);
its record in the manifest gives its file, role, meaning (operations.py's
Column text), dtype and shape.  The manifest's `answers` list is the columns
an implementation writes back, one row per case, into an answers directory:

    manifest.json          ANSWERS_FORMAT, the export's family, seed, precision,
                           count, first and last serial, and a record per column
    NAME.npy               one per answer column (kind, then the form's: count,
                           value0, value1 for a sphere's hits)

Case row i is serial first_serial + i; its id is id_prefix followed by that
serial, so the manifest alone regenerates every id.  Directories are written
whole (files.write_directory_atomically).
"""
import json
from pathlib import Path

import numpy as np

from .. import __version__, operations
from ..files import write_directory_atomically
from ..generator import GENERATOR_VERSION
from ..operations import CASE_COLUMNS, OPERATIONS, OUTCOME_COLUMNS
from . import npy
from .columns import Columns

MANIFEST = "manifest.json"
FORMAT = "scenery-bulk"
ANSWERS_FORMAT = "scenery-bulk-answers"
FORMAT_VERSION = 1
ROLES = {"input": "inputs", "case": "cases", "expected": "expected", "outcome": "outcomes"}
"""A column's role -> the subdirectory of an export its file is in."""
DESCR = {"d": "<f8", "q": "<i8"}
"""operations.Column's typecode -> the .npy descr its file holds."""
MANIFEST_FIELDS = ("format", "format_version", "suite_version", "generator_version", "operation",
                   "family", "seed", "precision", "count", "first_serial", "last_serial",
                   "id_prefix", "outcome_count", "columns", "answers")
ANSWERS_FIELDS = ("format", "format_version", "family", "seed", "precision", "count",
                  "first_serial", "last_serial", "implementation", "columns")
SAME_CASES = ("family", "seed", "precision", "count", "first_serial", "last_serial")
"""The fields an answers manifest must share with its export's: the same cases."""


class BulkFileError(ValueError):
    """A bulk directory that cannot be read as one; the message names the file or column."""


class PrefixedIds:
    """Columns.ids_of for a directory read back: the id of a serial is the manifest's
    id_prefix followed by the serial (sSEED- or pSEED- ids alike)."""

    def __init__(self, prefix):
        self.prefix = prefix

    def __call__(self, family, seed, serial):
        return f"{self.prefix}{serial}"


def answer_records(operation):
    """The answer columns of `operation` (operations.Column): its kind, then its form's."""
    return (operations.ANSWER_KIND_COLUMN, *OPERATIONS[operation].layout.form.answer)


def column_records(operation, role, names):
    """{name: operations.Column} of an export's `role` columns named `names` (the input
    columns' object slots, if any, read off their names)."""
    layout = OPERATIONS[operation].layout
    if role == "input":
        width = sum(1 for n in names if n.startswith("object") and n.endswith("_kind"))
        records = layout.input_columns(width)
    elif role == "case":
        records = CASE_COLUMNS
    elif role == "expected":
        records = answer_records(operation)
    else:
        records = OUTCOME_COLUMNS + layout.form.outcome
    return {c.name: c for c in records}


def _id_prefix(columns):
    first, last = (int(columns.serials[i]) for i in (0, -1))
    prefix = columns.ids_of(columns.family, columns.seed, first)[:-len(str(first))]
    if columns.ids_of(columns.family, columns.seed, last) != f"{prefix}{last}":
        raise ValueError(f"the ids of {columns.family} are not a prefix and the serial")
    return prefix


def _record(column, role, path, length):
    return {"name": column.name, "file": path, "role": role, "meaning": column.meaning,
            "dtype": DESCR[column.typecode], "shape": [length]}


def manifest(columns):
    """The manifest (a dict, MANIFEST_FIELDS) of an export of `columns`, whose serials must be
    consecutive."""
    n = len(columns)
    if n == 0:
        raise ValueError("an export holds at least one case")
    serials = np.asarray(columns.serials)
    if not np.array_equal(serials, np.arange(serials[0], serials[0] + n)):
        raise ValueError("an export's serials are consecutive (first_serial, first_serial + 1, ...)")
    records = []
    for role, arrays in (("input", columns.inputs), ("case", _case_arrays(columns)),
                         ("expected", columns.expected), ("outcome", columns.outcomes)):
        known = column_records(columns.operation, role, list(arrays))
        for name, values in arrays.items():
            records.append(_record(known[name], role, f"{ROLES[role]}/{name}.npy", len(values)))
    return {"format": FORMAT, "format_version": FORMAT_VERSION, "suite_version": __version__,
            "generator_version": GENERATOR_VERSION, "operation": columns.operation,
            "family": columns.family, "seed": int(columns.seed), "precision": columns.precision,
            "count": n, "first_serial": int(serials[0]), "last_serial": int(serials[-1]),
            "id_prefix": _id_prefix(columns), "outcome_count": len(columns.outcomes["case"]),
            "columns": records,
            "answers": [_record(c, "answer", f"{c.name}.npy", n)
                        for c in answer_records(columns.operation)]}


def _case_arrays(columns):
    if columns.flags is None:
        raise ValueError("columns.flags: an export carries the cases' own flags")
    return {"flags": columns.flags}


def _json(data):
    return json.dumps(data, indent=1) + "\n"


def _is_bulk(path, kind):
    try:
        return json.loads((path / MANIFEST).read_text()).get("format") == kind
    except (OSError, ValueError, AttributeError):
        return False


def export(columns, out_dir):
    """Write `columns` (a Columns) to the directory `out_dir` as .npy files and manifest.json,
    atomically; an existing export there is replaced.  Returns the manifest."""
    data = manifest(columns)
    arrays = {"input": columns.inputs, "case": _case_arrays(columns), "expected": columns.expected,
              "outcome": columns.outcomes}

    def fill(tmp):
        for role, folder in ROLES.items():
            (tmp / folder).mkdir()
        for record in data["columns"]:
            npy.write(tmp / record["file"], arrays[record["role"]][record["name"]], record["dtype"])
        (tmp / MANIFEST).write_text(_json(data))

    write_directory_atomically(out_dir, fill, lambda p: _is_bulk(p, FORMAT))
    return data


def read_manifest(directory, kind=FORMAT):
    """The manifest of the bulk directory `directory` (kind FORMAT: an export; ANSWERS_FORMAT:
    answers), checked for its fields."""
    path = Path(directory) / MANIFEST
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BulkFileError(f"{path} is missing: {directory} is not a bulk "
                            f"{'export' if kind == FORMAT else 'answers'} directory") from None
    except (OSError, ValueError) as exc:
        raise BulkFileError(f"{path} cannot be read as JSON: {exc}") from None
    if not isinstance(data, dict) or data.get("format") != kind:
        found = data.get("format") if isinstance(data, dict) else None
        raise BulkFileError(f"{path}: format {found!r}, not {kind!r}")
    if data.get("format_version") != FORMAT_VERSION:
        raise BulkFileError(f"{path}: format_version {data.get('format_version')!r}; this "
                            f"checker reads version {FORMAT_VERSION}")
    missing = [f for f in (MANIFEST_FIELDS if kind == FORMAT else ANSWERS_FIELDS) if f not in data]
    if missing:
        raise BulkFileError(f"{path} lacks the field(s) {', '.join(missing)}")
    return data


def _column(directory, record, length=None):
    """One column's values (numpy), as its manifest record says."""
    for key in ("name", "file", "dtype"):
        if key not in record:
            raise BulkFileError(f"{Path(directory) / MANIFEST}: a column record without {key!r}")
    path = Path(directory) / record["file"]
    if not path.is_file():
        raise BulkFileError(f"column {record['name']}: {path} is missing")
    want = length if length is not None else (record.get("shape") or [None])[0]
    try:
        return npy.read_numpy(path, descr=record["dtype"], length=want)
    except npy.NpyError as exc:
        raise BulkFileError(f"column {record['name']}: {exc}") from None


def read(directory):
    """The Columns an export directory holds (the ids regenerated from its manifest)."""
    data = read_manifest(directory)
    operation = data["operation"]
    if operation not in OPERATIONS or OPERATIONS[operation].layout is None:
        raise BulkFileError(f"{Path(directory) / MANIFEST}: no operation {operation!r} with columns")
    arrays = {role: {} for role in ROLES}
    for record in data["columns"]:
        role = record.get("role")
        if role not in arrays:
            raise BulkFileError(f"{Path(directory) / MANIFEST}: column {record.get('name')!r} "
                                f"has role {role!r}, not one of {', '.join(ROLES)}")
        length = data["outcome_count"] if role == "outcome" else data["count"]
        arrays[role][record["name"]] = _column(directory, record, length)
    for role, found in arrays.items():
        missing = [n for n in column_records(operation, role, list(found)) if n not in found]
        if missing:
            raise BulkFileError(f"{Path(directory) / MANIFEST} has no record of the {role} "
                                f"column(s) {', '.join(missing)}")
    serials = np.arange(data["first_serial"], data["last_serial"] + 1, dtype=np.int64)
    if len(serials) != data["count"]:
        raise BulkFileError(f"{Path(directory) / MANIFEST}: serials {data['first_serial']} to "
                            f"{data['last_serial']} are not {data['count']} cases")
    return Columns(operation, data["family"], data["precision"], data["seed"], serials,
                   arrays["input"], arrays["expected"], arrays["outcome"],
                   PrefixedIds(data["id_prefix"]), arrays["case"]["flags"])


def _same_cases(columns):
    return {"family": columns.family, "seed": int(columns.seed), "precision": columns.precision,
            "count": len(columns), "first_serial": int(columns.serials[0]),
            "last_serial": int(columns.serials[-1])}


def write_answers(answers, columns, out_dir, implementation=""):
    """Write `answers` ({name: array}, operations.answer_columns' names, one row per case of
    `columns`) as an answers directory at `out_dir`, atomically."""
    records = [_record(c, "answer", f"{c.name}.npy", len(columns))
               for c in answer_records(columns.operation)]
    data = {"format": ANSWERS_FORMAT, "format_version": FORMAT_VERSION, **_same_cases(columns),
            "implementation": implementation, "columns": records}

    def fill(tmp):
        for record in records:
            npy.write(tmp / record["file"], answers[record["name"]], record["dtype"])
        (tmp / MANIFEST).write_text(_json(data))

    write_directory_atomically(out_dir, fill, lambda p: _is_bulk(p, ANSWERS_FORMAT))
    return data


def read_answers(directory, columns):
    """{name: numpy array} of the answers directory `directory` to `columns`: every answer
    column of the operation, one row per case; BulkFileError names the file or column that is
    missing, of the wrong length or dtype, or a manifest about other cases."""
    data = read_manifest(directory, ANSWERS_FORMAT)
    path = Path(directory) / MANIFEST
    for field, want in _same_cases(columns).items():
        if data[field] != want:
            raise BulkFileError(f"{path}: {field} {data[field]!r}, but the export's is {want!r}: "
                                f"these answers are to other cases")
    given = {r.get("name"): r for r in data["columns"] if isinstance(r, dict)}
    answers = {}
    for column in answer_records(columns.operation):
        record = given.get(column.name)
        if record is None:
            raise BulkFileError(f"{path} has no record of the answer column {column.name!r} "
                                f"({column.meaning}; a {DESCR[column.typecode]} array of "
                                f"{len(columns)} values in {column.name}.npy)")
        if record.get("dtype") != DESCR[column.typecode]:
            raise BulkFileError(f"column {column.name}: dtype {record.get('dtype')!r}, not "
                                f"{DESCR[column.typecode]!r}")
        answers[column.name] = _column(directory, record, len(columns))
    return answers

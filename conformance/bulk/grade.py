"""Grading answer arrays against a Columns' outcome table, vectorized, and their report.

`statuses` gives what operations.batch_grade gives (suite.PASS, ACCEPTABLE or FAIL per case)
with numpy: every outcome row matched at once by its answer form's rule, then the best
rank matched per case.  `grade` gives the runner's Report (conformance/runner/report.py) on
the same cases and answers: the cases that pass or are acceptable are folded in by their
counts (the error as a multiple of the tolerance, the errors in ulps, the outcomes matched,
the flags that allowed them), computed on arrays to the bit what the runner computes one
answer at a time; each failure is graded by the runner itself (grading.grade on the case
the exact generator builds again from its id), so that its reason, tags, hints and the
command that runs it again are the runner's.  A `State` is mergeable: the states of
shards of a soak, merged, render as the one state of all their cases would.

Answers are a dict in operations.answer_columns' names (kind: the index in
operations.ANSWER_KINDS, then the form's columns: count, value0, value1 for hits; index,
t, normals, normal0..2 for a scene), each anything np.asarray takes — numpy arrays,
Dr.Jit arrays (through __array__), DLPack exporters — without a copy where the library
allows it.
"""
import copy
import math
from dataclasses import dataclass, field

import numpy as np

from .. import operations
from ..flags import FLAGS, UNCERTAIN
from ..operations import ANSWER_KINDS, NO_HIT, OPERATIONS, Answer
from ..precision import BY_NAME
from ..runner import diagnose, digits, problems, ulps
from ..runner.grading import grade as grade_one
from ..runner.report import Report
from ..suite import ACCEPTABLE, FAIL, PASS

FAILED, PASSED, ACCEPTED = 0, 1, 2
"""A case's status as a code (statuses' array), in the order of STATUS."""
STATUS = np.array([FAIL, PASS, ACCEPTABLE], dtype=object)

_UNCERTAIN_BITS = sum(1 << i for i, name in enumerate(FLAGS) if name in UNCERTAIN)
_FLAG_NAMES = list(FLAGS)


# -- the answer columns ----------------------------------------------------------

def answer_column_specs(operation):
    """The answer columns of `operation` (operations.Column: name, meaning, typecode)."""
    form = OPERATIONS[operation].layout.form
    return (operations.Column("kind", "the answer's kind: its index in ANSWER_KINDS", "q"),
            *form.answer)


def answer_arrays(columns, answers):
    """{name: 1-D numpy array} of `answers` for `columns`, each checked: present, one value per
    case, integers in an integer column and binary32 or binary64 numbers in a number column;
    a ValueError names the column that is not."""
    if not hasattr(answers, "keys"):
        raise ValueError(f"answers: expected a dict of answer columns, got {type(answers).__name__}")
    out = {}
    for column in answer_column_specs(columns.operation):
        if column.name not in answers:
            raise ValueError(f"answer column {column.name!r} is missing (a {columns.operation} "
                             f"answer has {', '.join(c.name for c in answer_column_specs(columns.operation))})")
        try:
            array = np.asarray(answers[column.name])
        except Exception as exc:
            raise ValueError(f"answer column {column.name!r}: numpy cannot take it as an array "
                             f"({exc})") from None
        if array.ndim != 1 or len(array) != len(columns):
            raise ValueError(f"answer column {column.name!r} has shape {array.shape}, expected "
                             f"({len(columns)},): one value per case")
        if column.typecode == "q" and not np.issubdtype(array.dtype, np.integer):
            raise ValueError(f"answer column {column.name!r} has dtype {array.dtype}, expected "
                             f"integers ({column.meaning})")
        if column.typecode == "d" and array.dtype not in (np.float32, np.float64):
            raise ValueError(f"answer column {column.name!r} has dtype {array.dtype}, expected "
                             f"float32 or float64 ({column.meaning})")
        out[column.name] = array
    return out


# -- matching -----------------------------------------------------------------

def _inside(x, lo, hi):
    return (lo <= x) & (x <= hi)        # NaN compares false: inside nothing


def _unit(n0, n1, n2, room):
    """| |n| - 1 | <= room, as operations.is_unit (math.hypot): numpy's length, and math.hypot
    itself on the rows whose verdict its last bits could change."""
    with np.errstate(over="ignore", invalid="ignore"):
        length = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        off = np.abs(length - 1)
        ok = np.isfinite(length) & (off <= room)
        doubt = ~np.isfinite(length) | (np.abs(off - room) <= 1e-12 + 4e-16 * length)
    doubt &= np.isfinite(n0) & np.isfinite(n1) & np.isfinite(n2)
    for i in np.flatnonzero(doubt):
        h = math.hypot(float(n0[i]), float(n1[i]), float(n2[i]))
        ok[i] = math.isfinite(h) and abs(h - 1) <= room[i]
    return ok


def _hits_match(slots, o, a):
    count = a["count"]
    ok = count == o["count"]
    for i in range(slots):
        v = a[f"value{i}"]
        ok &= np.where(i < count, _inside(v, o[f"t_lo{i}"], o[f"t_hi{i}"]), v == NO_HIT)
    if slots == 2:      # two hits increasing; two equal t are one hit (decision 1)
        ok &= (count != 2) | (a["value0"] < a["value1"])
    return ok


def _scene_match(o, a):
    same = a["index"] == o["index"]
    t = _inside(a["t"], o["t_lo0"], o["t_hi0"])
    given = a["normals"] != 0
    normal = np.zeros(len(same), dtype=bool)
    need = same & (a["index"] != -1) & t & given & (o["normals"] != 0)
    if need.any():
        rows = np.flatnonzero(need)
        n = [a[f"normal{j}"][rows] for j in range(3)]
        inside = np.ones(len(rows), dtype=bool)
        for j in range(3):
            inside &= _inside(n[j], o[f"normal_lo{j}"][rows], o[f"normal_hi{j}"][rows])
        normal[rows] = inside & _unit(*(x.astype(np.float64) for x in n), o["unit_room"][rows])
    return same & ((a["index"] == -1) | (t & (~given | normal)))


def _form_match(form, o, a):
    if form.kind == "hits":
        return _hits_match(form.slots, o, a)
    if form.kind == "scene":
        return _scene_match(o, a)
    raise ValueError(f"the {form.kind} form has no bulk grading")


def graded(columns, answers):
    """(status code per case: FAILED, PASSED or ACCEPTED; the index in the case's outcomes of
    the one matched, -1 for a failure) of `answers` (answer_arrays') — batch_grade's rule:
    the valid outcome matched passes, else another matched is acceptable, the first of them."""
    o, form = columns.outcomes, OPERATIONS[columns.operation].layout.form
    case, rank = o["case"], o["rank"]
    a = {name: column[case] for name, column in answers.items()}
    is_error = o["error"] != 0
    kind = a["kind"]
    matched = np.where(is_error, kind == ANSWER_KINDS.index("error"),
                       (kind == ANSWER_KINDS.index(form.kind)) & _form_match(form, o, a))
    n, none = len(columns), np.iinfo(np.int64).max
    first = np.full(n, none, dtype=np.int64)
    other = matched & (rank > 0)
    np.minimum.at(first, case[other], rank[other])      # the acceptable ones: few
    first[case[matched & (rank == 0)]] = 0
    status = np.where(first == 0, PASSED, np.where(first < none, ACCEPTED, FAILED)).astype(np.int8)
    return status, np.where(status == FAILED, -1, first)


def statuses(columns, answers):
    """The status (suite.PASS, ACCEPTABLE or FAIL) of each case of `columns` given `answers`
    (a dict of answer columns, module docstring): what operations.batch_grade gives."""
    status, _ = graded(columns, answer_arrays(columns, answers))
    return list(STATUS[status])

"""Cases as columns: the bulk checker's one form of a batch of cases (spec/09, "Bulk columns").

A Columns holds one family's cases at one precision as numpy arrays, in the
operations table's fixed-width layout (operations.Layout): the inputs one row
per case, the exact answer one row per case in the answer form's columns (the
form's expected_answer), and
the outcomes one row per outcome (`case` its case's row, `rank` 0 the valid
outcome, then the acceptable ones).  The names and meanings are those of
operations.py's Column records; nothing here restates a rule of the table.

`from_cases` lays out cases the exact generator built (suite.Case records);
the bulk draws and the fast path produce the same arrays directly.
"""
from dataclasses import dataclass, field

import numpy as np

from .. import operations
from ..flags import FLAGS
from ..generator import fresh
from ..operations import OPERATIONS

_DTYPES = {"d": np.float64, "q": np.int64}


@dataclass
class Columns:
    """One family's cases at one precision, as arrays (name -> 1-D array, all of one length
    per table)."""
    operation: str          # the operations table's name: sphere, plane, scene, ...
    family: str             # 'operation/family'
    precision: str          # binary32 or binary64
    seed: int
    serials: np.ndarray     # int64, one per case: the case's id is fresh_id(family, seed, serial)
    inputs: dict            # operations.Layout.input_columns -> arrays, one row per case
    expected: dict          # the exact answer in the answer form's columns (kind, count, value0, ...)
    outcomes: dict          # operations.OUTCOME_COLUMNS + the form's outcome columns, one row per outcome
    ids_of: object = field(default=fresh.fresh_id, repr=False)   # (family, seed, serial) -> id
    flags: np.ndarray = None    # int64, one per case: the case's own flags (suite.Case.flags), bit i
    #                             for the i-th of flags.FLAGS as in the outcomes' `flags` column (a
    #                             case's other tags have none); the strict grade's `unflagged`
    #                             needs them: a case's flags are not all on its outcomes

    def __len__(self):
        return len(self.serials)

    def ids(self, rows=None):
        """The ids of the cases at `rows` (all of them by default)."""
        serials = self.serials if rows is None else self.serials[rows]
        return [self.ids_of(self.family, self.seed, int(s)) for s in serials]


def _numpy(columns):
    return {name: np.frombuffer(column, dtype=_DTYPES[column.typecode]).copy()
            for name, column in columns.items()}


def from_cases(family, seed, serials, cases, precision, ids_of=fresh.fresh_id):
    """The Columns of `cases` (suite.Case, each with its flat line), case i being serial
    serials[i] of `family` ('operation/family') at `seed`."""
    operation = family.split("/")[0]
    batch = operations.lay_out(operation, cases, precision)
    form = OPERATIONS[operation].layout.form
    expected = operations.answer_columns(
        operation, [form.expected_answer(c.expected) for c in cases])
    names = list(FLAGS)
    flags = np.array([sum(1 << names.index(f) for f in c.flags if f in FLAGS) for c in cases],
                     dtype=np.int64)
    return Columns(operation, family, precision, seed, np.asarray(serials, dtype=np.int64),
                   _numpy(batch.inputs), _numpy(expected), _numpy(batch.outcomes), ids_of, flags)


def fresh_columns(family, seed, serials, precision):
    """The Columns of fresh cases `serials` of `family` at `seed`, each built by the exact
    generator (fresh.case_object): the definition every faster path is held to."""
    drawn = fresh.FRESH[family]
    cases = [fresh.case_object(drawn, seed, int(s)) for s in serials]
    return from_cases(family, seed, serials, cases, precision)


def rows_of(columns, rows):
    """The Columns of the cases at `rows` (row indices, increasing) of `columns`: their
    outcomes with them, each outcome's `case` its case's new row."""
    rows = np.asarray(rows, dtype=np.int64)
    new = np.full(len(columns), -1, dtype=np.int64)
    new[rows] = np.arange(len(rows))
    case = columns.outcomes["case"]
    kept = new[case] >= 0
    outcomes = {name: values[kept] for name, values in columns.outcomes.items()}
    outcomes["case"] = new[case[kept]]
    return Columns(columns.operation, columns.family, columns.precision, columns.seed,
                   columns.serials[rows], {n: v[rows] for n, v in columns.inputs.items()},
                   {n: v[rows] for n, v in columns.expected.items()}, outcomes, columns.ids_of,
                   None if columns.flags is None else columns.flags[rows])


def binary32_rows(values):
    """Per row, whether every one of `values` (arrays of binary64 numbers) is a binary32
    number: finite and unchanged by rounding to binary32 (precision.is_binary32)."""
    narrow = np.ones(len(values[0]), bool)
    with np.errstate(over="ignore"):
        for x in values:
            narrow &= np.isfinite(x) & (x.astype(np.float32).astype(np.float64) == x)
    return narrow

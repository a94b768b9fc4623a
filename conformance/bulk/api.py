"""The bulk checker's entry point for drawing: `draw(family, count, ...)` -> Columns.

    import scenery.bulk
    columns = scenery.bulk.draw("sphere/random", 10**6, seed=42, precision="binary32")

`count` bulk cases (ids OPERATION/FAMILY/pSEED-SERIAL, serials start ...
start + count - 1) as numpy arrays: inputs, the exact answer, every
outcome's intervals, classes and flags (columns.Columns).  Their definition
is the exact generator, case by case (draws.exact_columns).  A family whose
operation has a fast path (FAST_PATHS) gets the same arrays computed over
arrays instead, with the rows the fast path cannot settle with proof rebuilt
by the exact generator (`settled_columns`); tests/test_bulk_identity.py
requires the two to be identical, array for array.
"""
import importlib

import numpy as np

from ..flags import FLAGS
from ..generator import fresh
from ..generator.counter import SEEDS, SERIALS
from ..operations import OPERATIONS
from . import draws
from .columns import Columns
from .draws import BulkError
from .columns import binary32_rows

FAST_PATHS = {"sphere": "fast_sphere", "plane": "fast_plane"}
"""Operation -> the module of conformance/bulk whose `of_inputs(inputs, precision)` returns
the FastColumns of cases given their input columns: their expected and outcome columns
computed over arrays, and the mask of the rows it settled with proof (the others are
rebuilt exactly: settled_columns).  The hook a fast path plugs into: a module not present
means no fast path."""


def fast_path(family):
    """The fast path's `columns` function for `family` ('operation/family'), or None."""
    module = FAST_PATHS.get(family.split("/")[0])
    if module is None:
        return None
    name = f"{__package__}.{module}"
    try:
        return importlib.import_module(name).of_inputs
    except ModuleNotFoundError as exc:
        if exc.name != name:        # the module is there, something it imports is not
            raise
        return None


def draw(family, count, seed=0, precision="binary64", start=1, fast=None):
    """The Columns of bulk cases start ... start + count - 1 of `family` ('operation/family',
    one of fresh.BULK) at `seed` (0 ... 2^64 - 1) and `precision` ('binary32' or
    'binary64').

    fast: None, the fast path where the family's operation has one; True, the fast path (a
    BulkError if it has none); False, the exact generator alone.  Either way the same arrays."""
    draws.bulk_family(family, precision)
    count = _whole("count", count, 1, SERIALS, "a whole number of cases, 1 or more")
    seed = _whole("seed", seed, 0, SEEDS, "a whole number, 0 ... 2^64 - 1")
    start = _whole("start", start, 1, SERIALS, "the first serial, a whole number 1 or more")
    if start + count > SERIALS:
        raise BulkError(f"start {start}, count {count}: the last serial passes 2^63 - 1")
    if fast not in (None, True, False):
        raise BulkError(f"fast {fast!r}: None (the fast path where there is one), True or "
                        f"False")
    serials = np.arange(start, start + count, dtype=np.int64)
    columns_of = fast_path(family) if fast is not False else None
    if columns_of is None:
        if fast:
            raise BulkError(f"fast=True: family {family!r} has no fast path (FAST_PATHS: "
                            f"none present for its operation)")
        return draws.exact_columns(family, seed, serials, precision)
    computed, settled = fast_columns(columns_of, family, seed, serials, precision)
    return settled_columns(computed, settled, precision)


def fast_columns(of_inputs, family, seed, serials, precision):
    """(Columns, settled) of bulk cases `serials` by a fast path's `of_inputs`.  A case's
    own flags are its outcomes' at both precisions (generator/sphere.py, plane.py), and a
    settled row's outcome has none: so a row counts as settled where the fast path settles
    it at `precision` and, if its inputs are binary32 numbers (the case has outcomes at
    binary32 too), at the other precision; its flags are then the draw's, and
    binary64-range where an input is no binary32 number."""
    inputs, drawn_flags = draws.drawn(family, seed, serials, precision)
    graded = of_inputs(inputs, precision)
    numbers = [c.name for c in OPERATIONS[family.split("/")[0]].layout.inputs
               if c.typecode == "d"]
    narrow = binary32_rows([inputs[name] for name in numbers])
    settled = graded.settled.copy()
    other = "binary32" if precision == "binary64" else "binary64"
    if narrow.any():
        rows = np.flatnonzero(narrow)
        settled[rows] &= of_inputs({k: v[rows] for k, v in inputs.items()}, other).settled
    names = list(FLAGS)
    flags = np.full(len(serials), sum(1 << names.index(f) for f in drawn_flags if f in FLAGS),
                    dtype=np.int64)
    flags[~narrow] |= 1 << names.index("binary64-range")
    computed = Columns(family.split("/")[0], family, precision, seed, serials, inputs,
                       graded.expected, graded.outcomes, fresh.bulk_id, flags)
    return computed, settled


def _whole(name, value, lo, end, what):
    """`value` as an int if it is a whole number in lo ... end - 1, else BulkError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or \
            not lo <= value < end:
        raise BulkError(f"{name} {value!r}: {what}")
    return int(value)


def settled_columns(computed, settled, precision):
    """`computed` (Columns) with every row `settled` does not mark replaced by the exact
    generator's: the same arrays, the unsettled cases' outcomes laid out in their rows."""
    settled = np.asarray(settled, dtype=bool)
    if settled.shape != computed.serials.shape:
        raise ValueError(f"settled: one truth value per case ({len(computed)}), got shape "
                         f"{settled.shape}")
    rows = np.flatnonzero(~settled)
    if not len(rows):
        return computed
    exact = draws.exact_columns(computed.family, computed.seed, computed.serials[rows],
                                precision)
    inputs = {name: _replaced(column, rows, exact.inputs[name])
              for name, column in computed.inputs.items()}
    expected = {name: _replaced(column, rows, exact.expected[name])
                for name, column in computed.expected.items()}
    kept = settled[computed.outcomes["case"]]
    moved = {**exact.outcomes, "case": rows[exact.outcomes["case"]]}
    joined = {name: np.concatenate([column[kept], moved[name]])
              for name, column in computed.outcomes.items()}
    order = np.lexsort((joined["rank"], joined["case"]))
    outcomes = {name: column[order] for name, column in joined.items()}
    flags = None if computed.flags is None else _replaced(computed.flags, rows, exact.flags)
    return Columns(computed.operation, computed.family, computed.precision, computed.seed,
                   computed.serials, inputs, expected, outcomes, computed.ids_of, flags)


def _replaced(column, rows, values):
    out = column.copy()
    out[rows] = values
    return out

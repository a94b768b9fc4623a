"""Bulk cases' inputs as arrays, and the exact columns that define them (spec/09, "Bulk cases").

A bulk case OPERATION/FAMILY/pSEED-SERIAL is its family's bulk draw
(family.BulkDraw, in the family's generator module) on the Philox4x32-10
words of (SEED, SERIAL).  `inputs` runs that very draw once over arrays of
serials (philox.ArrayBits): the input columns of a million cases in a few
numpy passes.  `exact_columns` builds the same cases one by one through the
exact generator (fresh.case_object of each p-id) — the definition every
faster path is held to, inputs, expected values, intervals, outcomes and
flags alike.  tests/test_bulk_draws.py requires the two inputs to agree bit
for bit.
"""
import numpy as np

from ..generator import fresh
from ..operations import OBJECT_COLUMNS, OBJECT_KINDS, OPERATIONS
from ..precision import BY_NAME
from . import columns
from .philox import ArrayBits, serial_array


PASS = 1 << 18
"""Serials drawn per pass: the draw's temporaries stay bounded (some 100 bytes a case), whatever
the count."""


class BulkError(ValueError):
    """A bulk draw asked of a family, count, seed or precision that has none."""


def bulk_family(name, precision):
    """The fresh.Bulk of family `name` ('operation/family') at `precision`, or BulkError naming
    the argument: a family without a bulk draw (listing those with one), a precision that is
    none, a binary64-only family at binary32."""
    if precision not in BY_NAME:
        raise BulkError(f"precision {precision!r}: one of {', '.join(BY_NAME)}")
    if name not in fresh.BULK:
        raise BulkError(f"family {name!r} has no bulk draw; the families that have: "
                        f"{', '.join(fresh.BULK)}")
    bulk = fresh.BULK[name]
    if bulk.wide and precision == "binary32":
        raise BulkError(f"family {name!r} draws binary64 inputs only: no case applies at "
                        f"binary32")
    return bulk


def inputs(family, seed, serials, precision):
    """{column: array} of bulk cases `serials` of `family` at `seed`: the input columns in
    operations.Layout's names and order (float64 numbers, int64 flags and kinds), drawn over
    arrays by the family's bulk draw."""
    return drawn(family, seed, serials, precision)[0]


def drawn(family, seed, serials, precision):
    """(the input columns, as `inputs` gives them; the flags the draw gives its cases, a
    tuple of names — one for every case: a bulk draw's Spec holds arrays of inputs and one
    tuple of flags)."""
    bulk = bulk_family(family, precision)
    serials = serial_array(serials)
    parts, flags = [], set()
    for at in range(0, len(serials), PASS) or [0]:
        chunk = serials[at:at + PASS]
        spec = bulk.record.bulk(ArrayBits(seed, chunk))
        flags.add(tuple(spec.flags))
        parts.append(input_columns(bulk.operation, spec.inputs, len(chunk)))
    [flags] = flags
    return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}, flags


def input_columns(operation, drawn, count):
    """The input columns of `count` cases of `operation` whose Spec inputs `drawn` hold arrays
    (or numbers, the same in every case): the case's input tree (its generator module's
    input_tree), in the flat line's order (the operation's flat_items), as
    operations.lay_out lays out one case's."""
    op = OPERATIONS[operation]
    tree = op.generator_module().input_tree(drawn)
    ray = tree["ray"]
    values = [np.asarray(ray["normalize"]).astype(np.int64), *ray["origin"], *ray["direction"],
              *(OBJECT_KINDS.index(x) if isinstance(x, str) else x for x in op.flat_items(tree))]
    width = (len(values) - len(op.layout.inputs)) // len(OBJECT_COLUMNS) if op.layout.objects \
        else 0
    dtypes = {"d": np.float64, "q": np.int64}
    return {c.name: np.broadcast_to(np.asarray(v, dtype=dtypes[c.typecode]), (count,)).copy()
            for c, v in zip(op.layout.input_columns(width), values, strict=True)}


def exact_columns(family, seed, serials, precision):
    """The Columns of bulk cases `serials` of `family` at `seed`, each built by the exact
    generator from its id (fresh.case_object): the definition."""
    bulk = bulk_family(family, precision)
    serials = serial_array(serials)
    cases = [fresh.case_object(bulk, seed, int(s)) for s in serials]
    return columns.from_cases(family, seed, serials, cases, precision, ids_of=fresh.bulk_id)

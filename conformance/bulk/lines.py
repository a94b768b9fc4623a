"""Columns as the line protocol: each case's flat line, written from its columns.

The soak that feeds an implementation's standard input (spec/09, "The flat
form") reads the bulk checker's columns (columns.Columns) as the committed
suite's lines: the operation, the id, then the input columns in the
operations table's order — a count in decimal, a number as a hex float
(float.hex: exact, and what generator/trees.hex_word writes for a finite
number), an object slot as its kind's name and its shape, an empty slot left
out.  tests/test_bulk_lines.py checks the lines against the exact
generator's own (generator/flat.line) for every bulk family.
"""
import math

from ..operations import OBJECT_COLUMNS, OBJECT_KINDS, OPERATIONS


def _number(x):
    return x.hex() if math.isfinite(x) else ("nan" if x != x else ("inf" if x > 0 else "-inf"))


def case_lines(columns):
    """The flat line of every case of `columns`, in row order (without newlines)."""
    layout = OPERATIONS[columns.operation].layout
    base = [(c.typecode, columns.inputs[c.name].tolist()) for c in layout.inputs]
    slots = []
    for k in range(_width(columns.inputs)):
        names = [f"object{k}_{c.name}" for c in OBJECT_COLUMNS]
        slots.append([columns.inputs[n].tolist() for n in names])
    lines = []
    for row, case_id in enumerate(columns.ids()):
        words = [columns.operation, case_id]
        for code, values in base:
            x = values[row]
            words.append(str(int(x)) if code == "q" else _number(x))
        for kind, *shape in slots:
            if kind[row] < 0:
                continue
            words.append(OBJECT_KINDS[kind[row]])
            words.extend(_number(v[row]) for v in shape)
        lines.append(" ".join(words))
    return lines


def _width(inputs):
    """How many object slots the input columns have."""
    k = 0
    while f"object{k}_{OBJECT_COLUMNS[0].name}" in inputs:
        k += 1
    return k

"""The table of operations (conformance/operations.py): reading a flat line back.

The flat line is written from a case's input tree by each record's
`flat_items` (conformance/generator/flat.py); `read_flat` is its inverse.
Both directions are tied on every committed case: the line read and written
again is the committed line, and the tree read is the JSON file's own input
(its hex form, word for word) less the two things the flat form leaves out.
"""
import json
from collections import Counter
from pathlib import Path

import pytest

import answer_variants

from conformance.generator import flat
from conformance.generator.trees import hex_word
from conformance.operations import OPERATIONS, FlatLineError, read_flat

VECTORS = Path(__file__).resolve().parent.parent / "conformance" / "vectors"
NOT_ON_THE_FLAT_LINE = ("color", "lights")
"""What the flat form leaves out of an input tree (spec/09, "The flat form"): the scene's
colors and lights, which no checked operation reads."""


@pytest.fixture(scope="module")
def json_inputs():
    """{case id: the case's input tree as the JSON file writes it in hex}."""
    return {case["id"]: case["input_hex"] for name in OPERATIONS
            for case in json.loads((VECTORS / f"{name}.json").read_text())["cases"]}


def _hex(tree):
    """`tree` with every float as the flat form's word, and without what the flat form leaves out."""
    if isinstance(tree, dict):
        return {k: _hex(v) for k, v in tree.items() if k not in NOT_ON_THE_FLAT_LINE}
    if isinstance(tree, list):
        return [_hex(v) for v in tree]
    return hex_word(tree) if isinstance(tree, float) else tree


def test_every_committed_line_reads_back_to_itself_and_to_its_json_input(committed_suite, json_inputs):
    assert len(committed_suite.cases) == len(json_inputs)
    operations = set()
    for case in committed_suite.cases.values():
        read = read_flat(case.line)
        assert (read.operation.name, read.id) == (case.operation, case.id)
        assert flat.line(read.operation.name, {"id": read.id, "input": read.input}) == case.line
        assert _hex(read.input) == _hex(json_inputs[case.id]), case.id
        operations.add(read.operation.name)
    # every operation with a flat line was read (the errors file's lines are the others')
    assert operations == {op.name for op in OPERATIONS.values() if op.flat_read}


def test_the_ray_and_the_numbers_come_back_typed():
    read = read_flat("sphere x/1 1 0x0.0p+0 -0x1.8p+1 nan 0x1.0p+0 inf -inf 0x1.0p+1 0x0.0p+0 "
                     "0x0.0p+0 0x1.0p-1074")
    ray = read.input["ray"]
    assert ray["normalize"] is True and ray["origin"][:2] == [0.0, -3.0]
    assert ray["origin"][2] != ray["origin"][2] and ray["direction"][1:] == [float("inf"), float("-inf")]
    assert read.input["sphere"] == {"center": [2.0, 0.0, 0.0], "radius": 5e-324}
    scene = read_flat("scene x/2 0 0x0p+0 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x0p+0 2 "
                      "plane 0x0p+0 0x1p+0 0x0p+0 0x1p+0 sphere 0x1p+0 0x0p+0 0x0p+0 0x1p-1")
    assert scene.input["ray"]["normalize"] is False
    assert scene.input["scene"]["objects"] == [{"plane": {"normal": [0.0, 1.0, 0.0], "distance": 1.0}},
                                               {"sphere": {"center": [1.0, 0.0, 0.0], "radius": 0.5}}]
    normal = read_flat("normal_at x/3 plane 0x0p+0 0x0p+0 0x1p+0 0x1p+1 0x1p+0 0x1p+0 0x0p+0")
    assert "ray" not in normal.input and normal.input["point"] == [1.0, 1.0, 0.0]


@pytest.mark.parametrize("line, says", [
    ("", "operation"),
    ("errors x/1", "'errors' is not an operation with a flat line"),
    ("cube x/1 1", "'cube' is not an operation"),
    ("plane x/1 2 0x0p+0", "NORMALIZE '2' is not one of 0, 1"),
    ("point_at x/1 1 0x0p+0 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x0p+0", "before its t"),
    ("point_at x/1 1 0x0p+0 0x0p+0 zero 0x1p+0 0x0p+0 0x0p+0 0x1p+0", "origin 2 'zero' is not a hex float"),
    ("point_at x/1 1 0x0p+0 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x0p+0 0x1p+0 0x1p+0", "1 words after"),
    ("scene x/1 1 0x0p+0 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x0p+0 -1", "object count '-1' is not a count"),
    ("normal_at x/1 cube 0x0p+0", "object kind 'cube' is not one of sphere, plane"),
])
def test_a_line_not_in_the_flat_form_is_refused_naming_the_field(line, says):
    with pytest.raises(FlatLineError, match=says):
        read_flat(line)


# ---- the columns and the batch match ---------------------------------------------------

PRECISIONS = ("binary32", "binary64")


def _variants(line, outcomes):
    """Answer lines about `line` (a right answer): answer_variants.variants, with -1 one to
    five times (some answer of every form, or a malformed one)."""
    return answer_variants.variants(line, outcomes, malformed=5)


@pytest.mark.parametrize("stride", [pytest.param(1, marks=pytest.mark.slow, id="every"), 6])
@pytest.mark.parametrize("precision", PRECISIONS)
def test_the_batch_match_grades_as_the_scalar_match_on_every_committed_case(committed_suite, precision,
                                                                           stride):
    """make test takes every sixth case of each operation (every family, in file order);
    `make check-slow` every case."""
    from conformance.clients.python import adapter, rounds_once
    from conformance.operations import answer_columns, batch_grade, lay_out
    from conformance.runner.answers import parse
    from conformance.suite import grade
    statuses = {}
    for name, op in OPERATIONS.items():
        cases = [c for c in committed_suite.cases.values()
                 if c.operation == name and precision in c.results][::stride]
        if op.layout is None:
            assert not cases       # the errors file's lines are the other operations'
            continue
        lines = [rounds_once.answer(c.line, precision) if precision == "binary32" else adapter.answer(c.line)
                 for c in cases]
        answers = [[parse(name, v.split()[1:], 0, v) for v in _variants(line, c.results[precision])]
                   for c, line in zip(cases, lines)]
        # one batch per variant: the n-th variant of every case (cases with fewer reuse their last)
        batch = lay_out(name, cases, precision)
        for n in range(max(map(len, answers))):
            chosen = [a[min(n, len(a) - 1)] for a in answers]
            got = batch_grade(batch, answer_columns(name, chosen))
            want = [grade(a, c.results[precision], c)[0] for a, c in zip(chosen, cases)]
            assert got == want, (name, n, [c.id for c, g, w in zip(cases, got, want) if g != w][:5])
            for status, a in zip(got, chosen):
                statuses.setdefault(name, Counter())[status, a.kind] += 1
    # not vacuous: every operation's batch saw answers passing, acceptable (where it has
    # acceptable outcomes), failing, and of every kind its parse gives
    for name, seen in statuses.items():
        assert {s for s, _ in seen} >= {"pass", "fail"}, (name, seen)
        assert {k for _, k in seen} >= {OPERATIONS[name].kind, "error", "malformed"}, (name, seen)
    assert sum(n for seen in statuses.values() for (s, _), n in seen.items() if s == "acceptable") > 0


def test_the_input_columns_are_the_flat_line_column_by_column(committed_suite):
    """Each case's row of input columns, written out word by word (a kind by its name, an
    empty object slot left out), is the case's flat line."""
    from conformance.operations import OBJECT_COLUMNS, OBJECT_KINDS, lay_out
    for name, op in OPERATIONS.items():
        if op.layout is None:
            continue
        for precision in PRECISIONS:
            cases = [c for c in committed_suite.cases.values()
                     if c.operation == name and precision in c.results]
            batch = lay_out(name, cases, precision)
            slots = (len(batch.inputs) - len(op.layout.inputs)) // len(OBJECT_COLUMNS)
            columns = op.layout.input_columns(slots)
            assert [c.name for c in columns] == list(batch.inputs)
            assert len(batch.outcomes["case"]) == sum(len(c.results[precision]) for c in cases)
            for row, case in enumerate(cases):
                words = []
                for column in columns:
                    value = batch.inputs[column.name][row]
                    if column.name.endswith("kind") and value == -1:
                        break           # the scene's empty slots
                    words.append(OBJECT_KINDS[value] if column.name.endswith("kind")
                                 else str(value) if column.typecode == "q" else hex_word(value))
                assert " ".join([name, case.id, *words]) == case.line


def test_each_client_and_the_cross_validation_cover_the_operations_the_table_lists():
    """The Python clients answer every operation with a flat line, and each operation an oracle
    witnesses names a witness that does what its oracles need (conformance/crossval/run.py)."""
    from conformance.clients.python import adapter, rounds_once
    from conformance.operations import oracle_adapter
    with_lines = {op.name for op in OPERATIONS.values() if op.flat_read}
    assert set(adapter.SOLVERS) == set(rounds_once.SOLVERS) == with_lines
    for op in OPERATIONS.values():
        if "*" in op.unwitnessed:
            assert not op.witness, op.name
            continue
        witness = oracle_adapter(op.witness)
        assert hasattr(witness, "run_mitsuba") == ("mitsuba" in op.oracles), op.name
        assert hasattr(witness, "grade_trimesh") == ("trimesh" in op.oracles), op.name

"""Nothing outside the table of operations tests an operation's name or an answer's kind
(conformance/operations.py, lines 1-13): the rest look the operation up.

The test reads every Python file of conformance/ and bench/ as a syntax tree
and flags each comparison (==, !=, in, not in) of an operation's name
(sphere, plane, point_at, scene, normal_at, errors) or an answer's kind
(hits, scene, point, normal, error, malformed) with anything.  Exempt: the
table itself and the generator's per-operation modules (the modules its
records name: each builds its own operation's cases); a comparison of an
object's kind — `obj.kind == "sphere"`, `kind == "plane"` — which asks about
the geometry (a scene holds both), not about the operation; and a key looked
up in a tree or a collection (`"normal" in outcome`), which asks what it holds.
"""
import ast
from pathlib import Path

from conformance.operations import ANSWER_KINDS, OBJECT_KINDS, OPERATIONS

ROOT = Path(__file__).resolve().parent.parent
WORDS = set(OPERATIONS) | set(ANSWER_KINDS)
HOMES = {ROOT / "conformance" / "operations.py"} | {
    ROOT / (op.generator.replace(".", "/") + ".py") for op in OPERATIONS.values()}
"""The operations' own homes: the table, and each operation's generator module."""


def _words(node):
    """The operation names and answer kinds a comparison's operand spells, if it is a string
    or a tuple, list or set of strings."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return {node.value}
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return {e.value for e in node.elts if isinstance(e, ast.Constant) and isinstance(e.value, str)}
    return set()


def _is_object_kind(node):
    """An object's kind: `<anything>.kind` or a bare `kind`."""
    return (isinstance(node, ast.Attribute) and node.attr == "kind") or \
        (isinstance(node, ast.Name) and node.id == "kind")


def name_tests(path):
    """[(line, source)] of the comparisons of `path` that test an operation's name or an
    answer's kind."""
    source = path.read_text()
    found = []
    for node in ast.walk(ast.parse(source, str(path))):
        if not isinstance(node, ast.Compare):
            continue
        operands = [node.left, *node.comparators]
        for op, left, right in zip(node.ops, operands, operands[1:]):
            if not isinstance(op, (ast.Eq, ast.NotEq, ast.In, ast.NotIn)):
                continue
            # `"normal" in outcome` asks what a tree or a collection holds: not a name test
            sides = [(_words(right), left)] if isinstance(op, (ast.In, ast.NotIn)) else \
                [(_words(left), right), (_words(right), left)]
            for spelled, other in sides:
                named = spelled & WORDS
                if not named:
                    continue
                if named <= set(OBJECT_KINDS) and _is_object_kind(other):
                    continue
                found.append((node.lineno, ast.get_source_segment(source, node)))
    return found


def _files():
    for folder in ("conformance", "bench"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path not in HOMES:
                yield path


def test_nothing_outside_the_table_tests_an_operations_name():
    found = {}
    for path in _files():
        tests = name_tests(path)
        if tests:
            found[path.relative_to(ROOT).as_posix()] = tests
    assert not found, "\n".join(f"{f}:{line}: {text}" for f, tests in found.items()
                                for line, text in tests)


def test_the_check_finds_what_it_is_for(tmp_path):
    """The patterns the table replaced are found; an object's kind and a table lookup are not."""
    path = tmp_path / "example.py"
    path.write_text('''
if case.operation == "sphere": pass
if OPERATIONS[name].kind == "hits": pass
if case.file != "errors": pass
if answer.kind in ("point", "normal"): pass
if name not in ["scene"]: pass
if name == "plane": pass
if obj.kind == "sphere": pass
if kind == "plane": pass
if "normal" in outcome: pass
solve = SOLVERS["sphere"]
if x == "radius": pass
''')
    assert [line for line, _ in name_tests(path)] == [2, 3, 4, 5, 6, 7]

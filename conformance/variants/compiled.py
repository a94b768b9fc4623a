"""The reference's own source compiled for a precision, optionally with one change: one source,
several targets.

`build(precision, change)` reads every module of the tangled reference/ and
the Python client's adapter (conformance/clients/python/adapter.py, which
turns a case line into calls), applies `change` to the source — a Change
(one line of one function: a mutant) or a Replacement (a whole function:
a correct formulation) — and compiles the result into a fresh package:

* at binary64, as written — Python's floats are binary64;
* at binary32, with the syntax tree rewritten so that every arithmetic
  result is rounded to binary32: each +, -, *, / (and op=) and unary -, each call of
  a `math` function (sqrt, hypot, ldexp, ...) and each `float(...)` (so the
  inputs are rounded where the reference validates them).  The operands
  are then binary32 numbers, and an operation computed in binary64 and
  rounded to binary32 gives the correctly rounded binary32 result for
  +, -, *, / and sqrt, since 53 >= 2*24 + 2 (double rounding is innocuous;
  Figueroa, "When is double rounding innocuous?", 1995).  math.hypot is
  within an ulp of binary64 before its rounding, as its binary32 value in a
  C build is within an ulp of binary32.  The rounding gives +-inf past the
  largest binary32 and lands on binary32's subnormal grid below its
  smallest normal, so overflow and underflow happen where a `float` build's
  do.  Comparisons, integers (exponents, counts) and constants are
  untouched.

The package is the reference in every other respect (its checks, its
error messages); the adapter's `answer` answers a flat case line with it.
"""
import ast
import itertools
import math
import sys
import textwrap
import types
from fractions import Fraction
from pathlib import Path
from typing import NamedTuple

import reference
from ..clients.python import adapter
from ..precision import to_binary32

REFERENCE_DIR = Path(reference.__file__).resolve().parent
ADAPTER = "adapter"
"""The name a change uses for the Python client's adapter (the rest are reference/'s modules)."""
_SERIAL = itertools.count()


class VariantError(Exception):
    """A change that no longer fits the reference (or the adapter): its line or its function is gone."""


class Change(NamedTuple):
    """Replace `old` by `new` in the function `function` of `module` (one line of it)."""
    module: str        # a module of reference/ ("sphere") or ADAPTER
    function: str      # its qualified name in the module ("Plane.intersection"), "" for the module
    old: str
    new: str


class Replacement(NamedTuple):
    """Replace the whole function `function` of `module` by `source`: its new definition, which may
    be preceded by helper functions of its own (module level, for a top-level `function`)."""
    module: str        # a module of reference/ ("sphere") or ADAPTER
    function: str      # its qualified name in the module ("intersections_stable")
    source: str


def round32(x):
    """x rounded to the nearest binary32, +-inf past its range; anything not a float as it is."""
    if type(x) is not float:
        return x
    try:
        return to_binary32(x)
    except OverflowError:       # struct refuses to round a finite x to inf; IEEE rounds it to inf
        return math.copysign(math.inf, x)


_ROUNDED_OPS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
ROUND = "_round_binary32"
"""The name round32 has in a module compiled for binary32."""


class _RoundEveryResult(ast.NodeTransformer):
    """Wraps every arithmetic result in a call of round32."""

    @staticmethod
    def _rounded(node):
        return ast.copy_location(ast.Call(ast.Name(ROUND, ast.Load()), [node], []), node)

    def visit_BinOp(self, node):
        self.generic_visit(node)
        return self._rounded(node) if isinstance(node.op, _ROUNDED_OPS) else node

    def visit_UnaryOp(self, node):
        self.generic_visit(node)
        return self._rounded(node) if isinstance(node.op, ast.USub) else node

    def visit_Call(self, node):
        self.generic_visit(node)
        f = node.func
        if (isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name) and f.value.id == "math") \
                or (isinstance(f, ast.Name) and f.id == "float"):
            return self._rounded(node)
        return node

    def visit_ImportFrom(self, node):
        # A math function called by its bare name would escape the rounding: refuse it.
        if node.module == "math":
            raise VariantError(f"line {node.lineno}: from math import ... is not compiled for binary32")
        return node

    def visit_AugAssign(self, node):
        # x op= y is x = x op y, rounded; only a name as x, which is all the reference writes.
        self.generic_visit(node)
        if not isinstance(node.op, _ROUNDED_OPS):
            return node
        if not isinstance(node.target, ast.Name):
            raise VariantError(f"line {node.lineno}: {ast.unparse(node)}: only a name is compiled "
                              f"with op= for binary32")
        value = ast.BinOp(ast.Name(node.target.id, ast.Load()), node.op, node.value)
        return ast.copy_location(ast.Assign([node.target], self._rounded(ast.copy_location(value, node))),
                                 node)


def rounded(tree):
    """The module `tree` with every arithmetic result rounded to binary32 (by ROUND)."""
    return ast.fix_missing_locations(_RoundEveryResult().visit(tree))


FUSE = "_fused_multiply_add"
"""The name of the fused multiply-add in a module compiled with contraction (build(fused=True))."""
_BITS = {"binary64": (53, 1074), "binary32": (24, 149)}   # significand bits, -(smallest exponent)


def fused_multiply_add(precision):
    """fma(x, y, z) at `precision`: x*y + z rounded once to nearest-even, as a hardware fused
    multiply-add (subnormals and overflow included); anything but real numbers (vectors) as
    x*y + z unfused, and non-finite operands too (their product and sum round nothing)."""
    bits, lowest = _BITS[precision]

    def fma(x, y, z):
        if not all(type(v) in (int, float) for v in (x, y, z)) \
                or not all(math.isfinite(v) for v in (x, y, z)):
            return x * y + z
        v = Fraction(x) * Fraction(y) + Fraction(z)
        if v == 0:
            return x * y + z            # -z is fl(x*y) exactly: the signed zero IEEE's sum gives
        n, d = abs(v.numerator), v.denominator

        def quotient(shift):
            return divmod(n << shift, d) if shift >= 0 else divmod(n, d << -shift)
        shift = bits - 1 - (n.bit_length() - d.bit_length())
        q, rest = quotient(shift)
        while q >= 1 << bits:
            shift -= 1
            q, rest = quotient(shift)
        while q < 1 << (bits - 1):
            shift += 1
            q, rest = quotient(shift)
        if shift > lowest:                       # below the normal range: the subnormal grid
            shift = lowest
            q, rest = quotient(shift)
        denominator = d if shift >= 0 else d << -shift
        if 2 * rest > denominator or (2 * rest == denominator and q % 2 == 1):
            q += 1
        try:
            result = math.ldexp(q, -shift)
        except OverflowError:
            result = math.inf
        result = round32(result) if bits == 24 else result
        return result if v > 0 else -result
    return fma


class _Contract(ast.NodeTransformer):
    """Rewrites x*y + z, z + x*y, x*y - z and z - x*y as one fused multiply-add (FUSE), as a
    C compiler contracting floating-point expressions does (-ffp-contract=fast)."""

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if not isinstance(node.op, (ast.Add, ast.Sub)):
            return node
        left, right = node.left, node.right
        product = lambda e: isinstance(e, ast.BinOp) and isinstance(e.op, ast.Mult)
        neg = lambda e: ast.UnaryOp(ast.USub(), e)
        if product(left):
            x, y, z = left.left, left.right, right if isinstance(node.op, ast.Add) else neg(right)
        elif product(right):
            x = right.left if isinstance(node.op, ast.Add) else neg(right.left)
            y, z = right.right, left
        else:
            return node
        return ast.copy_location(ast.Call(ast.Name(FUSE, ast.Load()), [x, y, z], []), node)


def contracted(tree):
    """The module `tree` with every a*b + c contracted to a fused multiply-add (FUSE)."""
    return ast.fix_missing_locations(_Contract().visit(tree))


def _apply(source, module, change):
    """`source` with `change` made; an error unless its `old` occurs once in its function."""
    lines = source.splitlines(keepends=True)
    first, last = 1, len(lines)
    if change.function:
        scope = _find(ast.parse(source), change.function.split("."))
        if scope is None:
            raise VariantError(f"{module}: no function {change.function}")
        first, last = scope.lineno, scope.end_lineno
    body = lines[first - 1: last]
    hits = [i for i, line in enumerate(body) for _ in range(line.count(change.old))]
    if "\n" in change.old + change.new or len(hits) != 1:
        raise VariantError(f"{module}.{change.function}: {change.old!r} occurs {len(hits)} times, "
                          f"not once on one line")
    i = first - 1 + hits[0]
    lines[i] = lines[i].replace(change.old, change.new)
    return "".join(lines)


def _replace(source, module, replacement):
    """`source` with `replacement.function`'s definition replaced by `replacement.source`; an error
    unless the function exists and the new source defines it."""
    path = replacement.function.split(".")
    scope = _find(ast.parse(source), path) if replacement.function else None
    if scope is None:
        raise VariantError(f"{module}: no function {replacement.function!r} to replace")
    new = textwrap.indent(textwrap.dedent(replacement.source).strip("\n") + "\n", " " * scope.col_offset)
    if _find(ast.parse(textwrap.dedent(new)), path[-1:]) is None:
        raise VariantError(f"{module}.{replacement.function}: the replacement does not define "
                           f"{path[-1]!r}")
    lines = source.splitlines(keepends=True)
    first = min([scope.lineno] + [d.lineno for d in scope.decorator_list])
    return "".join(lines[: first - 1]) + new + "".join(lines[scope.end_lineno:])


def _find(tree, path):
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name == path[0]:
            return node if len(path) == 1 else _find(node, path[1:])
    return None


def _sources():
    """{module name: source} of reference/ (its __main__ aside), and the adapter's."""
    sources = {p.stem: p.read_text() for p in REFERENCE_DIR.glob("*.py") if p.stem != "__main__"}
    sources[ADAPTER] = Path(adapter.__file__).read_text()
    return sources


def _dependencies(tree, modules):
    """The sibling modules `tree` imports (from .x import ..., from . import x)."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            found |= {node.module} if node.module else {a.name for a in node.names}
    return found & modules


class Build(NamedTuple):
    """A compiled copy of the reference: its package, and the adapter's answer for one case line."""
    package: types.ModuleType
    answer: object      # line -> answer line (or None for a comment), with this copy's classes


def build(precision="binary64", change=None, fused=False):
    """The reference compiled for `precision` ("binary64" or "binary32"), with `change` (a Change, a
    Replacement, or a list of them) made; `fused`: every a*b + c contracted to one fused multiply-add."""
    if precision not in ("binary64", "binary32"):
        raise ValueError(f"precision must be binary64 or binary32, not {precision!r}")
    sources = _sources()
    # a list of changes is made in order (a formulation combining two replacements)
    for one in change if isinstance(change, list) else [] if change is None else [change]:
        if one.module not in sources:
            raise VariantError(f"no module {one.module!r} to change")
        make = _replace if isinstance(one, Replacement) else _apply
        sources[one.module] = make(sources[one.module], one.module, one)
    name = f"_scenery_{precision}_{next(_SERIAL)}"
    package = types.ModuleType(name)
    package.__path__ = []
    package.__package__ = name
    trees = {m: ast.parse(s, f"{m}.py") for m, s in sources.items()}
    for tree in trees.values():   # the adapter imports the reference: this copy of it
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name == "reference":
                        a.name, a.asname = name, "reference"
    if fused:
        trees = {m: contracted(t) for m, t in trees.items()}
    if precision == "binary32":
        trees = {m: rounded(t) for m, t in trees.items()}
    modules = set(sources) - {"__init__", ADAPTER}
    fma = fused_multiply_add(precision)
    pending = sorted(modules)
    done = {}
    sys.modules[name] = package
    try:
        while pending:   # each module after the ones it imports
            ready = sorted(m for m in pending if _dependencies(trees[m], modules) <= set(done))
            if not ready:
                raise VariantError(f"circular imports among {sorted(pending)}")
            for m in ready:
                done[m] = _execute(trees[m], f"{name}.{m}", name, fma=fma)
                setattr(package, m, done[m])
                pending.remove(m)
        init = _execute(trees["__init__"], name, name, package, fma=fma)
        client = _execute(trees[ADAPTER], f"{name}.{ADAPTER}", name, fma=fma)
    finally:
        for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
            del sys.modules[key]
    return Build(init, client.answer)


def _execute(tree, fullname, package_name, module=None, fma=None):
    module = module or types.ModuleType(fullname)
    module.__package__ = package_name
    module.__dict__[ROUND] = round32
    module.__dict__[FUSE] = fma
    sys.modules[fullname] = module
    exec(compile(tree, f"<{fullname}>", "exec"), module.__dict__)
    return module

"""The sphere's fast path (conformance/bulk/fast_sphere.py) is the exact generator, row for row.

Every row that fast_sphere.columns settles must hold exactly the arrays that
columns.from_cases lays out from the exact generator's record of the same
inputs (THE DEFINITION: conformance/generator/sphere.py), bit for bit, and
that record must have one outcome (the valid one); rows not settled are the
generator's to build.  Checked on fresh draws of every sphere family at both
precisions (binary32 where the inputs are binary32 numbers), and on
adversarial rows: near tangency, a root at or near 0, exact cases, huge and
tiny scales, directions along an axis or with a tiny component.  The array
versions of the generator's scalar rules (ulp, ulp32, math.hypot,
tolerance.unit_direction) are tied to them.
"""
import json
import math
import random

import numpy as np
import pytest

from conformance.bulk import columns, fast_sphere
from conformance.bulk.kernels.vector import python_hypot3
from conformance.generator import catalog, fresh
from conformance.generator.flat import line
from conformance.generator.sphere import sphere_case
from conformance.generator.trees import decimal_tree
from conformance.generator.tolerance import unit_direction
from conformance.precision import BINARY32, is_binary32, to_binary32, ulp32
from conformance.suite import Case

from fresh_draws import fresh_draws

SEED = 20261224
PER_FAMILY = 600           # 11 families: 6,600 fresh inputs, each at both precisions
SLOW_PER_FAMILY = 2000     # -m slow (make's check-slow): 22,000
SPHERE_FAMILIES = [name for name in fresh.ORDER if name.startswith("sphere/")]


def _arrays(inputs):
    P = np.array([i["P"] for i in inputs], float)
    D = np.array([i["D"] for i in inputs], float)
    C = np.array([i["C"] for i in inputs], float)
    r = np.array([float(i["r"]) for i in inputs])
    normalize = np.array([bool(i["normalize"]) for i in inputs])
    return P, D, C, r, normalize


def _same(x, y):
    """Bit for bit, NaN-aware (any NaN is a filler: equal to any NaN)."""
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind != "f":
        return x == y
    both_nan = np.isnan(x) & np.isnan(y)
    return both_nan | (x.view(np.int64) == y.view(np.int64))


def _mismatches(fast, definition, rows):
    """The settled rows (indices into `rows`) where fast and the definition differ; the
    definition's rows are the cases `rows` in order."""
    case = definition.outcomes["case"]
    first = np.searchsorted(case, np.arange(len(rows)))
    single = np.bincount(case, minlength=len(rows)) == 1
    bad = ~single
    for name, column in definition.expected.items():
        bad |= ~_same(fast.expected[name][rows], column)
    for name, column in definition.outcomes.items():
        if name != "case":
            bad |= ~_same(fast.outcomes[name][rows], column[first])
    return np.flatnonzero(bad & fast.settled[rows]), single


def _check(family, inputs, cases, precision):
    """(settled fraction, fraction with one outcome) after checking every settled row."""
    rows = np.arange(len(inputs))
    if precision == "binary32":
        rows = np.array([i for i, x in enumerate(inputs)
                         if all(is_binary32(v) for v in (*x["P"], *x["D"], *x["C"], x["r"]))],
                        dtype=int)
        if not len(rows):
            return None
    chosen = [inputs[i] for i in rows]
    fast = fast_sphere.columns(*_arrays(chosen), precision)
    definition = columns.from_cases(family, SEED, rows + 1, [cases[i] for i in rows], precision)
    bad, single = _mismatches(fast, definition, np.arange(len(rows)))
    assert not len(bad), (family, precision, [chosen[i] for i in bad[:3]])
    # a row settles only with one outcome, the valid one, without a flag
    assert not (fast.settled & ~single).any()
    assert (fast.outcomes["flags"][fast.settled] == 0).all()
    return fast.settled.mean(), single.mean()


def draws(count):
    """{family: (inputs, cases)}: `count` fresh draws of each sphere family and the exact
    generator's record of each, drawn once for every test that asks."""
    return fresh_draws(tuple(SPHERE_FAMILIES), SEED, count)


@pytest.fixture(scope="module")
def drawn():
    """draws(PER_FAMILY)."""
    return draws(PER_FAMILY)


@pytest.mark.parametrize("count", [PER_FAMILY, pytest.param(SLOW_PER_FAMILY, marks=pytest.mark.slow)])
@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_fresh_draws_settled_rows_are_the_generators(precision, count, capsys):
    drawn = draws(count)
    fractions = {}
    for family in SPHERE_FAMILIES:
        checked = _check(family, *drawn[family], precision)
        if checked is not None:
            fractions[family] = checked
    with capsys.disabled():
        print(f"\nsettled at {precision} (of {count} fresh draws; with one outcome):")
        for family, (settled, single) in fractions.items():
            print(f"  {family:24} {settled:8.2%}  {single:8.2%}")
    assert fractions["sphere/random"][0] > 0.99


def _case(P, D, C, r, normalize):
    """The exact generator's record of one input, as from_cases reads it."""
    made = sphere_case("adversarial", "", P, D, normalize, C, r)
    made = {"id": "sphere/adversarial/s0-1", **made}
    document = {**made, "input": decimal_tree(made["input"]),
                "expected": decimal_tree(made["expected"]),
                "results": json.loads(json.dumps(made["results"], allow_nan=False))}
    loaded = Case.from_document(document, "sphere", catalog.TOLERANCE_MODEL)
    loaded.line = line("sphere", made)
    return loaded


def _adversarial(rand):
    """Inputs where a rule is at its edge, or the arithmetic at the edge of its range."""
    rows = []
    for _ in range(60):
        # near tangency: the line at h = r (1 + eps) from the centre
        C = [rand.uniform(-4, 4) for _ in range(3)]
        r = rand.uniform(0.5, 2)
        eps = rand.choice([0.0, 2.0 ** -60, -2.0 ** -60, 2.0 ** -30, -2.0 ** -30, 2.0 ** -22,
                           -2.0 ** -22, 2.0 ** -12])
        D = [1.0, 0.0, 0.0] if rand.random() < 0.3 else [rand.uniform(-1, 1) for _ in range(3)]
        side = [0.0, 1.0, 0.0] if D == [1.0, 0.0, 0.0] else \
            list(np.cross(D, [rand.uniform(-1, 1) for _ in range(3)]))
        length = math.hypot(*side)
        P = [C[i] + side[i] / length * r * (1 + eps) - 3 * D[i] for i in range(3)]
        rows.append((P, D, C, r, rand.random() < 0.5))
        # a root at or near t = 0: the origin on the sphere, or just off it
        u = [rand.uniform(-1, 1) for _ in range(3)]
        n = math.hypot(*u)
        off = rand.choice([0.0, 2.0 ** -50, -2.0 ** -50, 2.0 ** -20])
        P = [C[i] + u[i] / n * r * (1 + off) for i in range(3)]
        rows.append((P, [rand.uniform(-1, 1) for _ in range(3)], C, r, rand.random() < 0.5))
        # huge and tiny scales, to past the fast path's range
        k = rand.choice([-1000, -600, -310, -290, -150, 150, 290, 310, 600, 1000])
        scale = 2.0 ** k
        P0 = [rand.uniform(-3, 3) for _ in range(3)]
        C0 = [rand.uniform(-1, 1) for _ in range(3)]
        D0 = [rand.uniform(-1, 1) for _ in range(3)]
        rows.append(([x * scale for x in P0], D0, [x * scale for x in C0], scale, rand.random() < 0.5))
        rows.append((P0, [x * scale for x in D0], C0, 1.0, rand.random() < 0.5))
        # a direction with one tiny component, or along an axis
        D = [1.0, rand.choice([0.0, 2.0 ** -500, 2.0 ** -300, 1e-9]), rand.uniform(-1, 1)]
        rows.append((P0, D, C0, 1.5, rand.random() < 0.5))
    # small integers: exact cases (roots 4 and 12, a root at 0), a tangent ray, the origin
    # at the centre, and cases that are not exact (o = P / 3)
    rows += [([0.0, 0.0, -8.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 4.0, True),
             ([0.0, 0.0, -8.0], [0.0, 0.0, 2.0], [0.0, 0.0, 0.0], 4.0, False),
             ([0.0, -4.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], 4.0, True),
             ([4.0, 0.0, -8.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 4.0, True),
             ([1.0, 2.0, 3.0], [0.0, 1.0, 0.0], [1.0, 2.0, 3.0], 0.5, False),
             ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [4.0, 4.0, 4.0], 1.0, True),
             ([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 3.0, True)]
    return rows


@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_adversarial_rows_are_unsettled_or_the_generators(precision):
    rand = random.Random(f"adversarial/{precision}")
    rows = []
    for P, D, C, r, normalize in _adversarial(rand):
        if precision == "binary32":
            P, D, C = ([_binary32(x) for x in v] for v in (P, D, C))
            r = _binary32(r)
            if not all(math.isfinite(x) and x == x for x in (*P, *D, *C, r)) or r <= 0 \
                    or not any(D):
                continue
        if r <= 0 or not any(D) or not all(math.isfinite(x) for x in (*P, *D, *C, r)):
            continue
        rows.append(([float(x) for x in P], [float(x) for x in D], [float(x) for x in C],
                     float(r), normalize))
    inputs = [{"P": P, "D": D, "C": C, "r": r, "normalize": z} for P, D, C, r, z in rows]
    cases = [_case(*row) for row in rows]
    fast = fast_sphere.columns(*_arrays(inputs), precision)
    definition = columns.from_cases("sphere/adversarial", 0, np.arange(len(rows)) + 1, cases,
                                    precision)
    bad, single = _mismatches(fast, definition, np.arange(len(rows)))
    assert not len(bad), [rows[i] for i in bad[:3]]
    assert not (fast.settled & ~single).any()
    # the edges are left to the generator: exact cases (the generator's `exact`), a tangent
    # ray, the ranges past the fast path
    exact = np.array(["exact" in case.flags for case in cases])
    assert exact.any() and not fast.settled[exact].any()
    assert not fast.settled[-4]                  # tangent: one root, -b/a
    big = np.abs(np.array([[*P, *D, *C, r] for P, D, C, r, _ in rows]))
    beyond = ((big != 0) & ((big < 2.0 ** -300) | (big > 2.0 ** 300))).any(axis=1)
    assert not fast.settled[beyond].any()
    assert beyond.any() or precision == "binary32"   # (binary32 stops short of those ranges)
    assert fast.settled.any() and not fast.settled.all()


def _binary32(x):
    """x rounded to binary32, inf past its range."""
    try:
        return to_binary32(x)
    except OverflowError:
        return math.inf


def test_the_array_rules_are_the_scalar_ones():
    """ulp, ulp32, math.hypot (three arguments and two) and tolerance.unit_direction on
    arrays give the generator's scalars, bit for bit, on random and edge values."""
    rand = random.Random("ties")
    values = [rand.uniform(-1, 1) * 2.0 ** rand.randint(-200, 200) for _ in range(3000)]
    values += [2.0 ** -125, -2.0 ** -125, 2.0 ** -126, 2.0 ** -149, 1.5 * 2.0 ** -140, 1.0,
               float.fromhex("0x1.fffffep+127"), 3e38, 1e-300]
    x = np.array(values)
    assert (fast_sphere.ulp(x) == np.array([math.ulp(v) for v in values])).all()
    assert (fast_sphere.ulp32(x) == np.array([ulp32(v) for v in values])).all()
    assert fast_sphere.ulp32(np.array([0.0]))[0] == ulp32(0.0) == BINARY32.ulp(0.0)
    vectors = [[rand.uniform(-1, 1) * 2.0 ** rand.randint(-30, 30) for _ in range(3)]
               for _ in range(20000)]
    vectors += [[1.0, 0.0, 0.0], [0.0, -2.0, 0.0], [3.0, 4.0, 12.0], [1.0, 1.0, 1.0],
                [1.0, 2.0 ** -400, 0.5], [1e-9, 1.0, -1e-9], [0.6, 0.8, 0.0]]
    V = np.array(vectors)
    got = python_hypot3(V[:, 0], V[:, 1], V[:, 2])
    assert (got == np.array([math.hypot(*v) for v in vectors])).all()
    two = python_hypot3(V[:, 0], V[:, 1], np.zeros(len(V)))
    assert (two == np.array([math.hypot(v[0], v[1]) for v in vectors])).all()
    length, *unit = fast_sphere.unit_direction(V[:, 0], V[:, 1], V[:, 2])
    expected = np.array([unit_direction(*v) for v in vectors])
    assert (length == expected[:, 0]).all()
    for i in range(3):
        assert (unit[i] == expected[:, i + 1]).all()


def test_bad_input_names_the_argument():
    P = np.zeros((2, 3))
    D = np.ones((2, 3))
    r = np.ones(2)
    normalize = np.array([True, False])
    with pytest.raises(ValueError, match="precision"):
        fast_sphere.columns(P, D, P, r, normalize, "binary16")
    with pytest.raises(ValueError, match="C must have shape"):
        fast_sphere.columns(P, D, np.zeros((3, 3)), r, normalize, "binary64")
    with pytest.raises(ValueError, match="normalize"):
        fast_sphere.columns(P, D, P, r, np.array([1, 0]), "binary64")
    with pytest.raises(ValueError, match="binary32 numbers"):
        fast_sphere.columns(P + 0.1, D, P, r, normalize, "binary32")


def test_the_exact_rung_is_the_generators_and_the_references():
    """rounds_once's exact rung (the generator's exact arithmetic, which the engine may
    import) gives reference.rounded.exact_roots's roots at both precisions, and rounds
    once to binary32 where the binary64 rounding lands on a binary32 midpoint."""
    from reference import rounded as reference
    from reference.vector import Vec3
    from conformance.bulk.kernels import rounds_once
    from conformance.generator.exact import Value
    rand = random.Random("exact rung")
    checked = 0
    for _ in range(1500):
        k = rand.choice([0, 0, -60, 60, -130, 120])
        P = [rand.uniform(-5, 5) * 2.0 ** k for _ in range(3)]
        D = [rand.uniform(-1, 1) for _ in range(3)]
        C = [rand.uniform(-2, 2) * 2.0 ** k for _ in range(3)]
        r = rand.uniform(0.1, 4) * 2.0 ** k
        if rand.random() < 0.2:       # small integers: exact roots, tangents, a root at 0
            P, D, C = [-4.0, 0.0, float(rand.choice([3, 4, 5]))], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]
            r = rand.choice([3.0, 4.0, 5.0])
        normalize = rand.random() < 0.5
        for precision in ("binary64", "binary32"):
            if precision == "binary32":
                try:
                    P, D, C, r = ([to_binary32(x) for x in P], [to_binary32(x) for x in D],
                                  [to_binary32(x) for x in C], to_binary32(r))
                except OverflowError:
                    continue
            got = rounds_once.exact_roots(tuple(P), tuple(D), tuple(C), r, normalize, precision)
            assert got == list(reference.exact_roots(Vec3(*P), Vec3(*D), Vec3(*C), r, normalize,
                                                     precision)), (P, D, C, r, normalize, precision)
            checked += 1
    assert checked > 2500
    # 1 + 2**-24 is the midpoint of binary32's 1 and 1 + 2**-23: a value just above it
    # rounds to binary64's midpoint, which a cast would take down to 1 (to even)
    above = Value([((1 << 80) + (1 << 56) + 1, 1)], 1, -80)
    assert above.to_float() == 1 + 2.0 ** -24
    assert rounds_once.binary32_of(above, 1 + 2.0 ** -24) == 1 + 2.0 ** -23
    below = Value([((1 << 80) + (1 << 56) - 1, 1)], 1, -80)
    assert rounds_once.binary32_of(below, below.to_float()) == 1.0
    tie = Value([((1 << 24) + 1, 1)], 1, -24)
    assert rounds_once.binary32_of(tie, tie.to_float()) == 1.0           # to even


def test_slices_change_nothing(drawn):
    """Over kernels/chunks.py's slices (on every core) the arrays are those of each row's
    own call: every operation is per row; and a bad row is named by its place in the whole."""
    from conformance.bulk.kernels import chunks
    inputs = [x for family in SPHERE_FAMILIES for x in drawn[family][0][:200]]
    inputs = (inputs * (2 * chunks.CHUNK // len(inputs) + 1))[:2 * chunks.CHUNK + 5]
    arrays = _arrays(inputs)
    whole = fast_sphere.columns(*arrays, "binary64")
    for lo in (0, chunks.CHUNK - 3, 2 * chunks.CHUNK):
        part = fast_sphere.columns(*(a[lo:lo + 50] for a in arrays), "binary64")
        assert _same(whole.settled[lo:lo + 50], part.settled).all()
        for table, mine in ((whole.expected, part.expected), (whole.outcomes, part.outcomes)):
            for name in mine:
                if name != "case":
                    assert _same(table[name][lo:lo + 50], mine[name]).all(), name
    assert (whole.outcomes["case"] == np.arange(len(inputs))).all()
    narrow = [x for x in inputs if all(is_binary32(v) for v in (*x["P"], *x["D"], *x["C"], x["r"]))]
    P, *rest = _arrays(narrow[:chunks.CHUNK + 100])
    fast_sphere.columns(P, *rest, "binary32")
    P[chunks.CHUNK + 7, 0] = 0.1                         # no binary32 number
    with pytest.raises(ValueError, match=f"row {chunks.CHUNK + 7} is not"):
        fast_sphere.columns(P, *rest, "binary32")


def _vector_norm_312(values):
    """CPython 3.12's vector_norm (Modules/mathmodule.c) transcribed, for positive finite
    values with the largest normal: dl_mul's fma as an exact product rounded once
    (Fraction's float() is correctly rounded)."""
    from fractions import Fraction

    def dl_mul(x, y):
        z = x * y
        return z, float(Fraction(x) * Fraction(y) - Fraction(z))

    big = max(values)
    if big == 0:
        return big
    scale = math.ldexp(1.0, -math.frexp(big)[1])
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for x in values:
        hi, lo = dl_mul(x * scale, x * scale)
        total = csum + hi
        frac2 += (csum - total) + hi
        csum = total
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = dl_mul(-h, h)
    total = csum + hi
    frac2 += (csum - total) + hi
    csum = total
    frac1 += lo
    x = csum - 1.0 + (frac1 + frac2)
    h += x / (2.0 * h)
    return h / scale


def test_the_hypot_of_python_3_12_is_its_transcription(monkeypatch):
    """vector.python_hypot3's branch for Python 3.12 and later (fma squares, two
    accumulators) gives the transcription of CPython 3.12's C code, on any Python; on
    3.10 and 3.11 the running math.hypot is the other branch's (tested above)."""
    import types
    from conformance.bulk.kernels import vector
    rand = random.Random("hypot 3.12")
    vectors = [[abs(rand.uniform(-1, 1)) * 2.0 ** rand.randint(-40, 40) for _ in range(3)]
               for _ in range(3000)] + [[1.0, 0.0, 0.0], [3.0, 4.0, 12.0], [1e-9, 1.0, 1e-9]]
    V = np.array(vectors)
    monkeypatch.setattr(vector, "sys", types.SimpleNamespace(version_info=(3, 12)))
    got = vector.python_hypot3(V[:, 0], V[:, 1], V[:, 2])
    assert (got == np.array([_vector_norm_312(v) for v in vectors])).all()


@pytest.mark.parametrize("family", ["sphere/grazing", "sphere/far-sphere"])
def test_settled_rows_and_the_generators_rebuilds_are_the_whole(drawn, family):
    """The fast columns with the exact generator's columns of the rows they leave are
    columns.from_cases of every case, bit for bit (fast_sphere.with_exact)."""
    inputs, cases = drawn[family]
    inputs, cases = inputs[:600], cases[:600]
    for precision in ("binary64", "binary32"):
        keep = np.arange(len(inputs)) if precision == "binary64" else np.array(
            [i for i, x in enumerate(inputs)
             if all(is_binary32(v) for v in (*x["P"], *x["D"], *x["C"], x["r"]))])
        chosen, made = [inputs[i] for i in keep], [cases[i] for i in keep]
        fast = fast_sphere.columns(*_arrays(chosen), precision)
        rows = np.flatnonzero(~fast.settled)
        assert 0 < len(rows) < len(chosen)
        exact = columns.from_cases(family, SEED, keep[rows] + 1, [made[i] for i in rows],
                                   precision)
        expected, outcomes = fast_sphere.with_exact(fast, exact, rows)
        whole = columns.from_cases(family, SEED, keep + 1, made, precision)
        for mine, theirs in ((expected, whole.expected), (outcomes, whole.outcomes)):
            assert set(mine) == set(theirs)
            for name in theirs:
                assert len(mine[name]) == len(theirs[name]) and _same(mine[name], theirs[name]).all(), name
    with pytest.raises(ValueError, match="unsettled rows"):
        fast_sphere.with_exact(fast, exact, rows[1:])


def test_exactness_is_ruled_out_only_where_the_generator_finds_none():
    """fast_sphere.exact_ruled_out is a necessary condition of exactness.sphere_exact: on
    small integers and halves (where exact cases are common) and random values, no row it
    rules out is exact, and exact rows exist among those it keeps."""
    from conformance.generator.exactness import sphere_exact
    from conformance.precision import BY_NAME
    rand = random.Random("exactness")
    rows = []
    for _ in range(1500):
        pick = (lambda: rand.choice([-4, -3, -2, -1, -0.5, 0, 0.5, 1, 2, 3, 4])) \
            if rand.random() < 0.8 else (lambda: to_binary32(rand.uniform(-4, 4)))
        D = [float(pick()) for _ in range(3)]
        if not any(D):
            D[0] = 1.0
        rows.append(([float(pick()) for _ in range(3)], D, [float(pick()) for _ in range(3)],
                     float(rand.choice([0.5, 1, 2, 3, 4, 5])), rand.random() < 0.5))
    P, D, C = (tuple(np.array([row[k][i] for row in rows]) for i in range(3)) for k in range(3))
    r = np.array([row[3] for row in rows])
    for precision in ("binary64", "binary32"):
        out = fast_sphere.exact_ruled_out(P, D, C, r, BY_NAME[precision], np.ones(len(rows), bool))
        exact = np.array([sphere_exact(*row[:2], row[2], row[3], row[4], BY_NAME[precision])
                          for row in rows])
        assert not (out & exact).any()
        assert exact.any() and out.any()

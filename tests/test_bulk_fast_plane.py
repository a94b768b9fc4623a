"""The plane's fast path (conformance/bulk/fast_plane.py) is the exact generator, row for row.

Every row fast_plane.columns settles holds exactly what columns.from_cases
lays out from the exact generator's record of the same inputs
(conformance/generator/plane.py), bit for bit, with one outcome; checked on
fresh draws of every plane family at both precisions (binary32 where the
inputs are binary32 numbers) and on adversarial rows: near parallel, D.N = 0,
the origin on the plane, exact cases, huge and tiny scales.
"""
import json
import math
import random

import numpy as np
import pytest

from conformance.bulk import columns, fast_plane
from conformance.generator import catalog, fresh
from conformance.generator.flat import line
from conformance.generator.plane import plane_case
from conformance.generator.trees import decimal_tree
from conformance.precision import is_binary32, to_binary32
from conformance.suite import Case

from fresh_draws import fresh_draws

SEED = 20261224
PER_FAMILY = 600           # 6 families: 3,600 fresh inputs, each at both precisions (make test)
SLOW_PER_FAMILY = 2000     # -m slow (make's check-slow): 12,000
PLANE_FAMILIES = [name for name in fresh.ORDER if name.startswith("plane/")]


def _arrays(inputs):
    return (np.array([i["P"] for i in inputs], float), np.array([i["D"] for i in inputs], float),
            np.array([i["N"] for i in inputs], float), np.array([float(i["d"]) for i in inputs]),
            np.array([bool(i["normalize"]) for i in inputs]))


def _same(x, y):
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind != "f":
        return x == y
    return (np.isnan(x) & np.isnan(y)) | (x.view(np.int64) == y.view(np.int64))


def _check(family, inputs, cases, precision):
    """(settled fraction, fraction with one outcome), every settled row checked."""
    fast = fast_plane.columns(*_arrays(inputs), precision)
    definition = columns.from_cases(family, SEED, np.arange(len(cases)) + 1, cases, precision)
    case = definition.outcomes["case"]
    first = np.searchsorted(case, np.arange(len(cases)))
    single = np.bincount(case, minlength=len(cases)) == 1
    bad = ~single
    for name, column in definition.expected.items():
        bad |= ~_same(fast.expected[name], column)
    for name, column in definition.outcomes.items():
        if name != "case":
            bad |= ~_same(fast.outcomes[name], column[first])
    wrong = np.flatnonzero(bad & fast.settled)
    assert not len(wrong), (family, precision, [inputs[i] for i in wrong[:3]])
    assert (fast.outcomes["flags"][fast.settled] == 0).all()
    return fast.settled.mean(), single.mean()


def _narrow(x):
    return all(is_binary32(float(v)) for v in (*x["P"], *x["D"], *x["N"], x["d"]))


def draws(count):
    """{family: (inputs, cases)}: `count` fresh draws of each plane family and the exact
    generator's record of each, drawn once for every test that asks."""
    return fresh_draws(tuple(PLANE_FAMILIES), SEED, count)


@pytest.mark.parametrize("count", [PER_FAMILY, pytest.param(SLOW_PER_FAMILY, marks=pytest.mark.slow)])
@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_fresh_draws_settled_rows_are_the_generators(precision, count, capsys):
    drawn = draws(count)
    fractions = {}
    for family in PLANE_FAMILIES:
        inputs, cases = drawn[family]
        if precision == "binary32":
            keep = [i for i, x in enumerate(inputs) if _narrow(x)]
            inputs, cases = [inputs[i] for i in keep], [cases[i] for i in keep]
        if inputs:
            fractions[family] = _check(family, inputs, cases, precision)
    with capsys.disabled():
        print(f"\nplanes settled at {precision} (of {count} fresh draws; with one outcome):")
        for family, (settled, single) in fractions.items():
            print(f"  {family:24} {settled:8.2%}  {single:8.2%}")
    assert fractions["plane/random"][0] > 0.99


def _case(P, D, N, d, normalize):
    made = {"id": "plane/adversarial/s0-1", **plane_case("adversarial", "", P, D, normalize, N, d)}
    document = {**made, "input": decimal_tree(made["input"]),
                "expected": decimal_tree(made["expected"]),
                "results": json.loads(json.dumps(made["results"], allow_nan=False))}
    loaded = Case.from_document(document, "plane", catalog.TOLERANCE_MODEL)
    loaded.line = line("plane", made)
    return loaded


@pytest.mark.parametrize("precision", ["binary64", "binary32"])
def test_adversarial_rows_are_unsettled_or_the_generators(precision):
    rand = random.Random(f"planes/{precision}")
    rows = []
    for _ in range(80):
        N = [rand.uniform(-1, 1) for _ in range(3)]
        d = rand.uniform(-5, 5)
        P = [rand.uniform(-5, 5) for _ in range(3)]
        D = [rand.uniform(-1, 1) for _ in range(3)]
        # near parallel: D.N = 0 up to a small multiple
        k = rand.choice([0.0, 1e-30, 1e-17, 1e-9, 1e-4])
        across = list(np.cross(N, D))
        rows.append((P, [across[i] + k * N[i] for i in range(3)], N, d, rand.random() < 0.5))
        # the origin on the plane or just off it: P.N + d = 0 up to a little
        off = rand.choice([0.0, 1e-300, 1e-16, 1e-8])
        rows.append((P, D, N, -sum(p * n for p, n in zip(P, N)) + off, rand.random() < 0.5))
        # huge and tiny scales
        s = 2.0 ** rand.choice([-1000, -400, -290, -120, 120, 290, 400, 1000])
        rows.append(([x * s for x in P], D, N, d * s, rand.random() < 0.5))
        rows.append((P, [x * s for x in D], N, d, rand.random() < 0.5))
    rows += [((0.0, 2.0, 0.0), (0.0, -1.0, 0.0), (0.0, 1.0, 0.0), 0.0, True),     # exact: t = 2
             ((0.0, 2.0, 0.0), (1.0, -1.0, 0.0), (0.0, 1.0, 0.0), 0.0, False),
             ((0.0, 2.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.0, True),      # parallel
             ((0.0, 2.0, 0.0), (0.0, -4.0, 0.0), (0.0, 1.0, 0.0), 0.0, False)]
    inputs = []
    for P, D, N, d, normalize in rows:
        if precision == "binary32":
            try:
                P, D, N = (tuple(map(to_binary32, v)) for v in (P, D, N))
                d = to_binary32(d)
            except OverflowError:
                continue
        P, D, N, d = tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, N)), float(d)
        if not any(N) or not any(D) or not all(map(math.isfinite, (*P, *D, *N, d))):
            continue
        inputs.append({"P": P, "D": D, "N": N, "d": d, "normalize": normalize})
    cases = [_case(x["P"], x["D"], x["N"], x["d"], x["normalize"]) for x in inputs]
    fast = fast_plane.columns(*_arrays(inputs), precision)
    settled, single = _check("plane/adversarial", inputs, cases, precision)
    exact = np.array(["exact" in case.flags for case in cases])
    assert exact.any() and not fast.settled[exact].any()
    assert 0 < settled < 1


def test_settled_rows_and_the_generators_rebuilds_are_the_whole():
    """The fast columns with the exact generator's columns of the rows they leave (the
    origin on the plane: t = 0) are columns.from_cases of every case, bit for bit."""
    from conformance.bulk.fast_sphere import with_exact
    inputs, cases = [], []
    for family in ("plane/random", "plane/origin-on-plane"):
        record = fresh.FRESH[family]
        inputs += [fresh.spec(record, SEED, s).inputs for s in range(1, 201)]
        cases += [fresh.case_object(record, SEED, s) for s in range(1, 201)]
    order = random.Random("mixed").sample(range(len(inputs)), len(inputs))
    inputs, cases = [inputs[i] for i in order], [cases[i] for i in order]
    fast = fast_plane.columns(*_arrays(inputs), "binary64")
    rows = np.flatnonzero(~fast.settled)
    assert 0 < len(rows) < len(inputs)
    serials = np.arange(len(cases)) + 1
    exact = columns.from_cases("plane/mixed", SEED, serials[rows], [cases[i] for i in rows],
                               "binary64")
    expected, outcomes = with_exact(fast, exact, rows)
    whole = columns.from_cases("plane/mixed", SEED, serials, cases, "binary64")
    for mine, theirs in ((expected, whole.expected), (outcomes, whole.outcomes)):
        assert set(mine) == set(theirs)
        for name in theirs:
            assert len(mine[name]) == len(theirs[name]) and _same(mine[name], theirs[name]).all()

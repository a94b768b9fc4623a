"""The bulk draw's identity with its definition: scenery.bulk.draw's columns are the exact
generator's (bulk/draws.exact_columns), array for array, bit for bit (NaN-aware).

For every bulk family and precision, `draw(fast=True)` — a family's columns
computed over arrays, its unsettled rows rebuilt exactly — equals the exact
generator's columns of the same p ids: 2,000 cases in `make test`, 10^5 in
the `slow` run (`make check-schema`, pytest -m slow).  A family whose
operation has no fast path yet (api.FAST_PATHS) is skipped, saying so.  The
rebuilding of unsettled rows (api.settled_columns) is checked here on its
own, with a stand-in fast path that gets every unsettled row wrong.
"""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from conformance.bulk import api, draws
from conformance.generator import fresh
from conformance.generator.family import BulkDraw

ROOT = Path(__file__).resolve().parent.parent
README, MAKEFILE = ROOT / "README.md", ROOT / "Makefile"
BOTH = ("binary32", "binary64")
SEED = 2 ** 40 + 3
COUNT, SLOW_COUNT = 2000, 10 ** 5     # make test's, and make check-bulk's (the README says so)


def identical(a, b):
    """Two Columns hold the same arrays: names, dtypes and bits (NaN payloads too)."""
    assert (a.operation, a.family, a.precision, a.seed) == (b.operation, b.family,
                                                            b.precision, b.seed)
    assert np.array_equal(a.serials, b.serials) and a.ids() == b.ids()
    for part in ("inputs", "expected", "outcomes"):
        x, y = getattr(a, part), getattr(b, part)
        assert list(x) == list(y), part
        for name in x:
            assert x[name].dtype == y[name].dtype, (part, name)
            assert np.array_equal(x[name].view(np.int64), y[name].view(np.int64)), (part, name)


def fast_or_skip(family, precision, count):
    if api.fast_path(family) is None:
        pytest.skip(f"{family}: its operation has no fast path yet (api.FAST_PATHS)")
    return api.draw(family, count, seed=SEED, precision=precision, fast=True)


@pytest.mark.parametrize("precision", BOTH)
@pytest.mark.parametrize("family", list(fresh.BULK))
def test_the_fast_draw_is_the_exact_generator(family, precision):
    fast = fast_or_skip(family, precision, COUNT)
    identical(fast, draws.exact_columns(family, SEED, np.arange(1, COUNT + 1), precision))


@pytest.mark.slow
@pytest.mark.parametrize("precision", BOTH)
@pytest.mark.parametrize("family", list(fresh.BULK))
def test_the_fast_draw_is_the_exact_generator_on_a_hundred_thousand(family, precision):
    fast = fast_or_skip(family, precision, SLOW_COUNT)
    identical(fast, draws.exact_columns(family, SEED, np.arange(1, SLOW_COUNT + 1), precision))


def test_the_readme_and_makefile_say_how_many_cases_each_run_checks():
    row = next(line for line in README.read_text().splitlines()
               if line.startswith("| `check-bulk`"))
    target = MAKEFILE.read_text().split("\ncheck-bulk:", 1)[1].split("\n\n", 1)[0]
    for text in (row, target):
        assert f"{SLOW_COUNT:,} cases" in text and "-m slow tests/test_bulk_identity.py" in text
    assert f"`make test` checks {COUNT:,})" in row
    spec = (ROOT / "spec" / "09-conformance.md").read_text().split("\n## Bulk cases\n")[1]
    assert (f"`make test` checks {COUNT:,} cases per\nfamily and precision, `make check-bulk` "
            f"{SLOW_COUNT:,}.") in spec


@pytest.mark.parametrize("family", ["sphere/random", "scene/room"])
def test_unsettled_rows_are_rebuilt_exactly(family, monkeypatch):
    """A stand-in fast path: the exact columns with every unsettled row's values spoiled and
    its outcomes dropped (a row with flags of its own is never settled: a settled row's
    outcome has none); settled_columns must give back the exact columns."""
    from conformance.bulk.fast_sphere import FastColumns
    serials = np.arange(5, 45)
    exact = draws.exact_columns(family, SEED, serials, "binary64")
    settled = (np.arange(len(serials)) % 3 != 1) & (exact.flags == 0)
    assert settled.any() and not settled.all()

    def spoiled(inputs, precision):
        assert all(np.array_equal(inputs[n], exact.inputs[n]) for n in inputs)
        if precision == "binary32":         # the other precision: settled, there is no flag
            return FastColumns({}, {}, np.ones(len(serials), dtype=bool))
        keep = settled[exact.outcomes["case"]]
        return FastColumns({n: np.where(settled, c, -c - 1) for n, c in exact.expected.items()},
                           {n: c[keep] for n, c in exact.outcomes.items()}, settled)

    monkeypatch.setattr(api, "fast_path", lambda name: spoiled)
    identical(api.draw(family, len(serials), seed=SEED, start=5, fast=True), exact)
    identical(api.draw(family, len(serials), seed=SEED, start=5, fast=False), exact)


def test_the_exact_draw_is_exact_columns():
    identical(api.draw("plane/random", 30, seed=7, precision="binary32", start=11, fast=False),
              draws.exact_columns("plane/random", 7, np.arange(11, 41), "binary32"))
    last = api.draw("scene/room", np.int64(2), seed=np.uint64(2 ** 64 - 1),
                    start=np.int64(2 ** 63 - 2), fast=False)
    assert last.ids() == [f"scene/room/p{2 ** 64 - 1}-{2 ** 63 - 2}",
                          f"scene/room/p{2 ** 64 - 1}-{2 ** 63 - 1}"]


@pytest.mark.parametrize("arguments, message", [
    (("sphere/origin-inside", 5), "family 'sphere/origin-inside' has no bulk draw; the "
                                  "families that have: sphere/random, sphere/far-sphere"),
    (("random", 5), "family 'random' has no bulk draw"),
    (("sphere/random", 0), "count 0: a whole number of cases, 1 or more"),
    (("sphere/random", 2.0), "count 2.0"),
    (("sphere/random", 5, 2 ** 64), "seed 18446744073709551616: a whole number, 0 ... "),
    (("sphere/random", 5, 1, "binary16"), "precision 'binary16': one of binary32, binary64"),
    (("sphere/random", 5, 1, "binary64", 0), "start 0: the first serial"),
    (("sphere/random", 5, 1, "binary64", 2 ** 63 - 4), "the last serial passes 2"),
    (("sphere/random", 5, 1, "binary64", 1, "yes"), "fast 'yes'"),
])
def test_a_bad_argument_is_named(arguments, message):
    with pytest.raises(draws.BulkError, match=message.replace("(", r"\(").replace(")", r"\)")
                       .replace("^", r"\^")):
        api.draw(*arguments)


def test_fast_true_without_a_fast_path_says_so(monkeypatch):
    monkeypatch.setattr(api, "fast_path", lambda name: None)
    with pytest.raises(draws.BulkError, match="fast=True: family 'plane/random' has no fast path"):
        api.draw("plane/random", 3, fast=True)
    assert len(api.draw("plane/random", 3)) == 3


def test_a_binary64_only_family_is_refused_at_binary32(monkeypatch):
    record = fresh.BULK["sphere/random"].record
    wide = dataclasses.replace(record, bulk=BulkDraw("binary64 inputs", record.bulk.function,
                                                     wide=True))
    monkeypatch.setitem(fresh.BULK, "sphere/random", fresh.Bulk("sphere", wide))
    with pytest.raises(draws.BulkError, match="'sphere/random' draws binary64 inputs only"):
        api.draw("sphere/random", 3, precision="binary32")

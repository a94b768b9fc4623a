"""Bulk cases (spec/09, "Bulk cases"): Philox4x32-10, the p ids, and the draws over arrays.

Both Philox implementations give Random123's known answers and agree on
random counters and keys; every bulk family's draw over arrays
(bulk/draws.inputs) gives bit for bit the inputs its draw gives one case at
a time (counter.Bits) and the exact generator's columns hold (the
definition), at seeds below and above 2^32; a p id regenerates its case
alone, through `scenery run --case` too, and names its family, seed and
serial back.
"""
import dataclasses
import json
import random
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conformance import suite as vectors
from conformance.bulk import draws, philox
from conformance.generator import counter, fresh
from conformance.generator.writer import case_document
from conformance.runner import cli, session

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = [sys.executable, "-m", "conformance.clients.python"]


@pytest.mark.parametrize("counter_words, key, expected", counter.KNOWN_ANSWERS)
def test_both_philox_give_random123s_known_answers(counter_words, key, expected):
    assert counter.block(*key, *counter_words) == expected
    words = philox.block(*key, *(np.array([c]) for c in counter_words))
    assert tuple(int(w[0]) for w in words) == expected
    assert all(w.dtype == np.uint32 for w in words)


def test_the_array_philox_is_the_scalar_one():
    rand = random.Random("scenery/tests/philox")
    for _ in range(20):
        key = (rand.getrandbits(32), rand.getrandbits(32))
        c = [np.array([rand.getrandbits(32) for _ in range(200)], dtype=np.uint64)
             for _ in range(4)]
        words = philox.block(*key, *c)
        for i in range(200):
            assert tuple(int(w[i]) for w in words) == counter.block(*key, *(int(x[i]) for x in c))


def test_the_array_philox_across_its_chunks():
    n = philox.CHUNK + 3
    serials = np.arange(n, dtype=np.uint64) + 2 ** 32 - 7
    words = philox.block(5, 2 ** 32 - 1, serials & 0xFFFFFFFF, serials >> 32, 1, 0)
    for i in (0, 6, 7, philox.CHUNK - 1, philox.CHUNK, n - 1):
        s = int(serials[i])
        assert tuple(int(w[i]) for w in words) == counter.block(5, 2 ** 32 - 1, s & 0xFFFFFFFF,
                                                                s >> 32, 1, 0)


def scalar_inputs(bulk, seed, serials):
    """The input columns of `serials` drawn one case at a time (counter.Bits), laid out."""
    specs = [bulk.record.bulk(counter.Bits(seed, int(s))).inputs for s in serials]
    drawn = {}
    for name, value in specs[0].items():
        if name in ("objects", "lights"):
            assert all(s[name] == value for s in specs)
            drawn[name] = value
        elif isinstance(value, tuple):
            drawn[name] = tuple(np.array([s[name][k] for s in specs]) for k in range(len(value)))
        else:
            drawn[name] = np.array([s[name] for s in specs])
    return draws.input_columns(bulk.operation, drawn, len(serials))


def same_bits(a, b):
    return a.dtype == b.dtype and np.array_equal(a.view(np.int64), b.view(np.int64))


@pytest.mark.parametrize("family", list(fresh.BULK))
def test_the_draw_over_arrays_is_the_draw_of_one_case(family):
    """10^4 serials at seed 0, and ranges at seeds past 2^32, one crossing serial 2^32 (the
    counter's second word) and one at the last serials."""
    for seed, start, count in ((0, 1, 10_000), (2 ** 32 + 7, 1, 2000),
                               (2 ** 64 - 1, 2 ** 32 - 1000, 2000),
                               (42, 2 ** 63 - 1000, 999)):
        serials = np.arange(start, start + count)
        arrays = draws.inputs(family, seed, serials, "binary64")
        one_by_one = scalar_inputs(fresh.BULK[family], seed, serials)
        assert list(arrays) == list(one_by_one)
        for name in arrays:
            assert same_bits(arrays[name], one_by_one[name]), (family, seed, name)


@pytest.mark.parametrize("family", list(fresh.BULK))
def test_the_draw_over_arrays_is_the_exact_generators_inputs(family):
    for seed in (3, 2 ** 40 + 1):
        for precision in ("binary32", "binary64"):
            serials = np.arange(1, 61) * 7919
            exact = draws.exact_columns(family, seed, serials, precision)
            arrays = draws.inputs(family, seed, serials, precision)
            assert list(arrays) == list(exact.inputs)
            for name in arrays:
                assert same_bits(arrays[name], exact.inputs[name]), (family, seed, name)
            for case_id, serial in zip(exact.ids(), serials):
                parsed = fresh.parse_id(case_id)
                assert parsed == (fresh.BULK[family], seed, serial)
                assert fresh.bulk_id(family, seed, serial) == case_id


@pytest.mark.parametrize("family", list(fresh.BULK))
def test_a_bulk_case_is_the_one_its_document_would_hold(family):
    bulk = fresh.BULK[family]
    for serial in (1, 2, 2 ** 63 - 1):
        made = fresh.case(bulk, 2 ** 64 - 1, serial)
        assert made["id"] == f"{family}/p{2 ** 64 - 1}-{serial}"
        document = json.loads(json.dumps(case_document(made), allow_nan=False))
        written = vectors.Case.from_document(document, bulk.operation)
        again = fresh.regenerate(made["id"])
        assert dataclasses.replace(again, line="") == written
        assert again.line.split()[1] == made["id"]


def test_p_ids_parse_beside_s_ids():
    assert fresh.parse_id("sphere/random/s42-17")[0] is fresh.FRESH["sphere/random"]
    assert fresh.parse_id("sphere/random/p42-17")[0] is fresh.BULK["sphere/random"]
    assert fresh.parse_id("sphere/random/p042-17") is None              # not canonical
    assert fresh.parse_id("sphere/random/p42-0") is None
    for bad, message in (("sphere/origin-inside/p1-1", "has no bulk draw .pSEED-SERIAL ids.; "
                                                       "the families that have: sphere/random"),
                         (f"sphere/random/p{2 ** 64}-1", "seed is 0 ... 2^64 - 1"),
                         (f"sphere/random/p1-{2 ** 63}", "serial 1 ... 2^63 - 1"),
                         ("sphere/lab-examples/p1-1", "has no bulk draw")):
        with pytest.raises(fresh.FreshError, match=message.replace("^", r"\^")):
            fresh.parse_id(bad)
    with pytest.raises(fresh.FreshError, match="pSEED-SERIAL"):
        fresh.regenerate("sphere/random/x1-1")


def test_run_case_regenerates_bulk_cases_and_again_lines_name_them(capsys):
    ids = ["sphere/random/p42-17", f"plane/random/p{2 ** 64 - 1}-3", "scene/room/p7-1",
           "sphere/far-sphere/p0-9"]
    args = ["run", "--precision", "binary32", *(a for i in ids for a in ("--case", i)), "--",
            *REFERENCE]
    assert cli.main(args) == 0
    assert f"{len(ids)} cases" in capsys.readouterr().out
    again = session.reproduce(ids[0], "binary64", ["./mine"], vectors="elsewhere")
    assert "--vectors" not in again and f"--case {ids[0]}" in again


def test_a_soak_does_not_claim_a_bulk_answer_as_its_own():
    """A p id and the s id of the same family, seed and serial are different cases."""
    cases = session.FreshCases(5, 42, [fresh.FRESH["sphere/random"]], "binary64")
    list(cases.chunks())
    assert cases.claim("sphere/random/p42-1")[0] == session.NOT_ASKED
    assert cases.claim("sphere/random/s42-1")[0] == session.ANSWER


def test_bad_bulk_draws_name_their_argument():
    with pytest.raises(draws.BulkError, match="family 'sphere/origin-inside' has no bulk draw; the "
                                              "families that have: sphere/random"):
        draws.inputs("sphere/origin-inside", 1, [1], "binary64")
    with pytest.raises(draws.BulkError, match="precision 'binary16'"):
        draws.inputs("sphere/random", 1, [1], "binary16")
    with pytest.raises(ValueError, match="seed -1"):
        draws.inputs("sphere/random", -1, [1], "binary64")
    with pytest.raises(ValueError, match="serials: a bulk serial is 1"):
        draws.inputs("sphere/random", 1, [0, 1], "binary64")
    with pytest.raises(TypeError, match="serials: integers expected"):
        draws.inputs("sphere/random", 1, [1.5], "binary64")


def run_without_numpy(code):
    """`code` run by a Python in which `import numpy` fails, from the repository."""
    blocked = "import sys; sys.modules['numpy'] = None\n"
    return subprocess.run([sys.executable, "-c", blocked + code], cwd=ROOT, capture_output=True,
                          text=True)


def test_the_checker_regenerates_bulk_cases_without_numpy():
    done = run_without_numpy("from conformance.generator import fresh\n"
                             "from conformance.runner import cli\n"
                             "print(fresh.regenerate('scene/room/p18446744073709551615-5').id)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "scene/room/p18446744073709551615-5"


def test_without_numpy_the_bulk_checker_says_what_to_install():
    done = run_without_numpy("import conformance.bulk")
    assert done.returncode == 1
    assert "needs numpy: pip install 'scenery[bulk]'" in done.stderr.splitlines()[-1]


def bulk_section():
    text = (ROOT / "spec" / "09-conformance.md").read_text()
    return text.split("\n## Bulk cases\n", 1)[1].split("\n## ", 1)[0]


def test_spec_09_lists_every_bulk_draw_as_its_record_describes_it():
    rows = re.findall(r"^\| `([a-z_]+/[a-z0-9-]+)` \| (.*) \|$", bulk_section(), re.M)
    assert rows == [(b.name, b.description) for b in fresh.BULK.values()]


def test_spec_09_states_the_id_ranges_the_code_enforces():
    section = bulk_section()
    assert counter.SEEDS == 2 ** 64 and counter.SERIALS == 2 ** 63
    assert "`SEED` is $`0 \\ldots 2^{64}-1`$ and `SERIAL` $`1 \\ldots 2^{63}-1`$" in section
    assert "chance below $`2^{-60}`$" in section and counter.UNIT == 2.0 ** -24


def test_the_draw_in_passes_is_the_draw_in_one(monkeypatch):
    serials = np.arange(3, 2503)
    whole = draws.inputs("sphere/grazing", 9, serials, "binary32")
    monkeypatch.setattr(draws, "PASS", 1000)
    passes = draws.inputs("sphere/grazing", 9, serials, "binary32")
    assert list(passes) == list(whole)
    assert all(same_bits(passes[n], whole[n]) for n in whole)
    empty = draws.inputs("scene/room", 9, np.arange(0), "binary32")
    assert list(empty) == list(draws.inputs("scene/room", 9, [1], "binary32"))
    assert all(len(column) == 0 for column in empty.values())

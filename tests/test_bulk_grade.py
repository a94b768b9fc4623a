"""The bulk grader (conformance/bulk/grade.py) against the runner: the same statuses as
operations.batch_grade, case by case, and the same report as the runner's."""
import math

import numpy as np
import pytest

import answer_variants
from conformance.bulk import api
from conformance.bulk import columns as bulk_columns
from conformance.bulk import grade as bulk
from conformance.operations import answer_columns, batch_grade, lay_out
from conformance.runner.answers import parse

PRECISIONS = ("binary32", "binary64")
OPERATIONS = ("sphere", "plane", "scene")


def reference_lines(cases, precision):
    """A correct implementation's answer lines: the reference (binary64) or its rounds-once
    client at binary32."""
    from conformance.clients.python import adapter, rounds_once
    return [rounds_once.answer(c.line, precision) if precision == "binary32" else adapter.answer(c.line)
            for c in cases]


def variants(line, outcomes):
    """Answer lines near `line`: itself, 'error', and each number moved: to its neighbours, NaN,
    -1, infinity and the interval ends nearest it (and theirs); each count one up and one down."""
    return answer_variants.variants(line, outcomes, numbers=(math.nan, -1.0, math.inf))


def as_arrays(columns_of_answers, precision):
    """answer_columns' array.arrays as numpy arrays, the numbers at the graded precision (a
    binary32 kernel's answers are float32 arrays)."""
    dtype = np.float32 if precision == "binary32" else np.float64
    return {name: (np.frombuffer(c, dtype=np.int64) if c.typecode == "q"
                   else np.frombuffer(c, dtype=np.float64).astype(dtype, copy=False))
            for name, c in columns_of_answers.items()}


def committed(suite, operation, precision):
    return [c for c in suite.cases.values() if c.operation == operation and precision in c.results
            and "error" not in c.expected]


@pytest.mark.parametrize("every", [pytest.param(4, id="every-4th"),
                                   pytest.param(1, id="all", marks=pytest.mark.slow)])   # make's check-slow
@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("operation", OPERATIONS)
def test_statuses_are_batch_grade_on_every_committed_case_and_its_variants(committed_suite, operation,
                                                                           precision, every):
    """make test: every 4th committed case (in the suite's order, so every family is in it) and
    every case with more than one outcome (where an acceptable answer can be); -m slow: every
    case; each with all its variants."""
    cases = [c for i, c in enumerate(committed(committed_suite, operation, precision))
             if i % every == 0 or len(c.results[precision]) > 1]
    columns = bulk_columns.from_cases(f"{operation}/committed", 0, range(1, len(cases) + 1), cases,
                                      precision)
    batch = lay_out(operation, cases, precision)
    answers = [[parse(operation, v.split()[1:], 0, v) for v in variants(line, c.results[precision])]
               for c, line in zip(cases, reference_lines(cases, precision))]
    seen = set()
    for n in range(max(map(len, answers))):
        chosen = [a[min(n, len(a) - 1)] for a in answers]
        laid = answer_columns(operation, chosen)
        want = batch_grade(batch, laid)
        # binary32 answers as float32 arrays lose nothing: every binary32 answer is one, and a
        # variant that is no binary32 number is graded as a float64 array
        with np.errstate(over="ignore"):
            exact32 = all(np.array_equal(np.frombuffer(c, np.float64).astype(np.float32).astype(np.float64),
                                         np.frombuffer(c, np.float64), equal_nan=True)
                          for c in laid.values() if c.typecode == "d")
        got = bulk.statuses(columns, as_arrays(laid, precision if exact32 else "binary64"))
        assert got == want, (operation, n, [c.id for c, g, w in zip(cases, got, want) if g != w][:5])
        seen.update(want)
    # not vacuous: passes and failures, and acceptable answers where the committed cases
    # have them in reach of these variants (binary64)
    assert seen >= {"pass", "fail"} | ({"acceptable"} if precision == "binary64" else set()), seen


def test_a_missing_short_or_mistyped_answer_column_is_named(committed_suite):
    cases = committed(committed_suite, "sphere", "binary64")[:10]
    columns = bulk_columns.from_cases("sphere/committed", 0, range(1, 11), cases, "binary64")
    good = {"kind": np.zeros(10, np.int64), "count": np.zeros(10, np.int64),
            "value0": np.full(10, -1.0), "value1": np.full(10, -1.0)}
    with pytest.raises(ValueError, match="'value1' is missing"):
        bulk.statuses(columns, {k: v for k, v in good.items() if k != "value1"})
    with pytest.raises(ValueError, match=r"'count' has shape \(9,\)"):
        bulk.statuses(columns, {**good, "count": good["count"][:9]})
    with pytest.raises(ValueError, match="'kind' has dtype float64, expected integers"):
        bulk.statuses(columns, {**good, "kind": good["kind"].astype(float)})
    with pytest.raises(ValueError, match="'value0' has dtype int64, expected float32 or float64"):
        bulk.statuses(columns, {**good, "value0": good["count"]})


FRESH = ("sphere/random", "sphere/grazing", "plane/random", "scene/room", "scene/coincident-spheres")


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("family", FRESH)
def test_statuses_are_batch_grade_on_fresh_columns(family, precision):
    from conformance.generator import fresh
    drawn = {s: fresh.case_object(fresh.FRESH[family], 5, s) for s in range(1, 41)}
    serials = [s for s, c in drawn.items() if precision in c.results]      # binary64-only cases aside
    cases = [drawn[s] for s in serials]
    assert len(cases) >= 5, len(cases)
    columns = bulk_columns.fresh_columns(family, 5, serials, precision)
    operation = family.split("/")[0]
    batch = lay_out(operation, cases, precision)
    lines = reference_lines(cases, precision)
    for n in range(6):      # the answer itself, 'error', and moved counts and numbers
        chosen = [parse(operation, v.split()[1:], 0, v)
                  for v in (variants(line, c.results[precision])[n] for c, line in zip(cases, lines))]
        laid = answer_columns(operation, chosen)
        assert bulk.statuses(columns, as_arrays(laid, "binary64")) == batch_grade(batch, laid)


def test_dr_jit_arrays_are_graded_as_numpy_arrays(committed_suite):
    """Answers as Dr.Jit LLVM arrays, read through DLPack without a copy."""
    dr = pytest.importorskip("drjit")
    from drjit.llvm import Float64, Int64
    cases = committed(committed_suite, "sphere", "binary64")
    columns = bulk_columns.from_cases("sphere/committed", 0, range(1, len(cases) + 1), cases, "binary64")
    chosen = [parse("sphere", v.split()[1:], 0, v) for v in reference_lines(cases, "binary64")]
    laid = as_arrays(answer_columns("sphere", chosen), "binary64")
    jit = {name: (Int64 if c.dtype == np.int64 else Float64)(c) for name, c in laid.items()}
    assert bulk.statuses(columns, jit) == bulk.statuses(columns, laid)
    assert set(bulk.statuses(columns, jit)) >= {"pass"}
    taken = bulk.answer_array(jit["value0"], "value0")      # through DLPack: Dr.Jit's memory
    assert not taken.flags.owndata and np.array_equal(taken, laid["value0"], equal_nan=True)


# -- the report ---------------------------------------------------------------

import json  # noqa: E402

from conformance import suite as vectors  # noqa: E402
from conformance.runner import cli, junit, session, ulps  # noqa: E402

SAME = ("families", "ulps", "ulps_unflagged", "output_problems", "digits", "failed", "failures",
        "ok", "cases", "max_ulps", "report_format", "run_problems", "diagnoses")
"""What the JSON of the runner's report and of the bulk one must agree on: what the answers decide."""


def report_from_table_on(text):
    lines = text.splitlines()
    return lines[lines.index(""):]


def generated(tmp_path, family, count, seed):
    """The suite of `count` fresh cases of `family` at `seed`, written by `generate`."""
    out = tmp_path / "fresh"
    assert cli.main(["generate", "--family", family, "--count", str(count), "--seed", str(seed),
                     "--out", str(out)]) == 0
    loaded = vectors.load(out)
    return loaded, sorted(loaded.cases.values(), key=lambda c: int(c.id.rsplit("-", 1)[1]))


def wrong_answers(columns, seed, plane_counts=False):
    """A kernel that is mostly right (the exact answer rounded once) and wrong in many ways: the
    far root 0.1 % off, a root one ulp out, a refusal, a NaN, a root dropped, two roots swapped."""
    rng = np.random.default_rng(seed)
    a = {name: np.array(c) for name, c in columns.expected.items()}
    n = len(columns)
    pick = lambda share: rng.random(n) < share
    hits = a["kind"] == 0
    a["value0"] = np.where(hits & (a["count"] >= 1) & pick(0.05), np.nextafter(a["value0"], np.inf),
                           a["value0"])
    a["value0"] = np.where(hits & (a["count"] >= 1) & pick(0.02), np.nan, a["value0"])
    if "value1" in a:
        two = hits & (a["count"] == 2)
        a["value1"] = np.where(two & pick(0.1), a["value1"] * 1.001, a["value1"])
        swap = two & pick(0.03)
        a["value0"], a["value1"] = (np.where(swap, a["value1"], a["value0"]),
                                    np.where(swap, a["value0"], a["value1"]))
        drop = two & pick(0.03)
        a["count"] = np.where(drop, 1, a["count"])
        a["value1"] = np.where(drop, -1.0, a["value1"])
    else:
        a["value0"] = np.where(hits & (a["count"] == 1) & pick(0.05), a["value0"] * 1.001, a["value0"])
        if plane_counts:    # a count its value contradicts: a plane line the runner calls malformed
            a["count"] = np.where(hits & pick(0.03), 1 - a["count"], a["count"])
    a["kind"] = np.where(pick(0.02), 4, a["kind"])      # 'error'
    return a


def wrong_scene_answers(columns, seed):
    """A scene kernel mostly right and wrong in many ways: t 0.1 % off or an ulp out, another
    object, no hit, a normal left out, flipped or a little long, a refusal, a NaN."""
    rng = np.random.default_rng(seed)
    a = {name: np.array(c) for name, c in columns.expected.items()}
    n = len(columns)
    pick = lambda share: rng.random(n) < share
    hit = (a["kind"] == 1) & (a["index"] >= 0)
    a["t"] = np.where(hit & pick(0.05), a["t"] * 1.001, a["t"])
    a["t"] = np.where(hit & pick(0.05), np.nextafter(a["t"], np.inf), a["t"])
    a["t"] = np.where(hit & pick(0.02), np.nan, a["t"])
    a["index"] = np.where(hit & pick(0.03), a["index"] + 1, a["index"])
    miss = hit & pick(0.03)
    a["index"], a["t"] = np.where(miss, -1, a["index"]), np.where(miss, -1.0, a["t"])
    a["normals"] = np.where(pick(0.2), 0, a["normals"])
    flip = pick(0.03)
    long_ = pick(0.05)
    for j in range(3):
        a[f"normal{j}"] = np.where(flip, -a[f"normal{j}"], a[f"normal{j}"])
        a[f"normal{j}"] = np.where(long_, a[f"normal{j}"] * (1 + 1e-6), a[f"normal{j}"])
    a["kind"] = np.where(pick(0.02), 4, a["kind"])
    return a


def scene_lines(columns, a):
    lines = []
    for i, case_id in enumerate(columns.ids()):
        if a["kind"][i] == 4:
            lines.append(f"{case_id} error")
        elif a["index"][i] == -1:
            lines.append(f"{case_id} -1 -1")
        else:
            normal = "".join(f" {float(a[f'normal{j}'][i]).hex()}" for j in range(3)) if a["normals"][i] else ""
            lines.append(f"{case_id} {a['index'][i]} {float(a['t'][i]).hex()}{normal}")
    return "\n".join(lines) + "\n"


def hex_lines(columns, a):
    """The answers as the line protocol writes them, numbers as hex floats (written here, apart
    from the grader's own answer_text)."""
    lines = []
    for i, case_id in enumerate(columns.ids()):
        if a["kind"][i] == 4:
            lines.append(f"{case_id} error")
        elif "value1" in a:
            values = " ".join(float(a[f"value{k}"][i]).hex() for k in range(2))
            lines.append(f"{case_id} {a['count'][i]} {values}")
        else:
            lines.append(f"{case_id} {float(a['value0'][i]).hex()}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("family, max_ulps, in_binary32", [
    ("sphere/random", None, False), ("sphere/grazing", None, False), ("plane/random", None, False),
    ("sphere/random", 0.5, False), ("sphere/random", None, True), ("scene/room", None, False),
    ("scene/nested-spheres", 0.5, False), ("scene/coincident-spheres", None, False)])
def test_the_bulk_report_is_the_runners_on_the_same_answers(tmp_path, family, max_ulps, in_binary32,
                                                            precision):
    """`in_binary32`: the answers rounded to binary32 (at binary64 the report's diagnosis)."""
    count, seed = 300, 13
    loaded, cases = generated(tmp_path, family, count, seed)
    serials = [int(c.id.rsplit("-", 1)[1]) for c in cases if precision in c.results]
    cases = [c for c in cases if precision in c.results]
    columns = bulk_columns.fresh_columns(family, seed, serials, precision)
    assert columns.ids() == [c.id for c in cases]
    scene = family.startswith("scene/")
    a = (wrong_scene_answers if scene else wrong_answers)(columns, seed)
    if in_binary32:
        a = {k: v.astype(np.float32) if v.dtype == np.float64 else v for k, v in a.items()}
    by_id = {c.id: c for c in cases}
    again = lambda case_id: session.reproduce(case_id, precision, ["./kernel"])
    bulk_report = bulk.grade(columns, a, case_of=lambda s: by_id[columns.ids_of(family, seed, s)],
                             reproduce=again, max_ulps=max_ulps)
    runner = session.grade_text(loaded, cases, precision, (scene_lines if scene else hex_lines)(columns, a),
                                "answers",
                                keep_verdicts=False, max_ulps=max_ulps)
    runner.reproduce = again
    got, want = bulk_report.render(worst=5), runner.render(worst=5)
    assert "      again:    " in want and "failed" in want      # something to compare
    assert report_from_table_on(got) == report_from_table_on(want)
    got_json, want_json = bulk_report.as_dict(), runner.as_dict()
    assert {k: got_json[k] for k in SAME} == {k: want_json[k] for k in SAME}
    for title in ("source", "suite_version", "vectors_digest", "generator_version"):
        setattr(bulk_report, title, getattr(runner, title))     # what was graded differs by design
    assert junit.junit_xml(bulk_report) == junit.junit_xml(runner)
    assert runner.failures > 5 and runner.rows()[family]["pass"] > 100
    assert [d.tag for d in runner.diagnoses] == (["binary32-answers"] if in_binary32 and precision == "binary64"
                                                 else [])


def test_a_spread_counted_on_arrays_is_the_spread_of_its_errors_one_by_one():
    rng = np.random.default_rng(3)
    edges = 2.0 ** (np.arange(-640, 640) / 64)          # every bin's edge, and its neighbours
    errors = np.concatenate([rng.exponential(2.0, 70_000), edges, np.nextafter(edges, 0),
                             np.nextafter(edges, np.inf), [0.0, 0.0, np.inf, 5e-324],
                             rng.permutation(np.repeat(edges[::7], 3))])     # values repeated
    for some in (errors[:1000], errors):
        want = ulps.Spread.of(some.tolist())
        got = bulk.spread(some)
        assert (got.answers, got.max, got.values, got.bins) == (want.answers, want.max, want.values,
                                                                 want.bins)
        assert got.summary() == want.summary()
    assert not want.exact                                # past EXACT_UP_TO: binned


def test_merged_spreads_are_the_spread_of_all_their_errors():
    rng = np.random.default_rng(4)
    errors = rng.exponential(1.0, 3 * ulps.EXACT_UP_TO // 2)
    want = ulps.Spread.of(errors.tolist()).summary()
    for parts in (1, 2, 8):
        merged, folded = ulps.Spread(), ulps.Spread()
        for chunk in np.array_split(errors, parts):
            merged.merge(bulk.spread(chunk))
            bulk.add_errors(folded, chunk)      # a chunk at a time, past EXACT_UP_TO midway
        assert merged.summary() == folded.summary() == want
        assert (folded.bins, folded.values) == (ulps.Spread.of(errors.tolist()).bins, [])


def test_binary32_numbers_on_arrays_are_diagnose_binary32_number():
    from conformance.runner import diagnose
    rng = np.random.default_rng(1)
    x32 = (rng.standard_normal(5000).astype(np.float32)
           * np.float32(10.0) ** rng.integers(-30, 30, 5000).astype(np.float32))
    printed = np.array([float(f"{float(v):.9g}") for v in x32])      # what %.9g reads back
    tens = 10.0 ** np.arange(-37, 38)
    x = np.concatenate([printed, np.nextafter(printed, np.inf), x32.astype(np.float64),
                        rng.standard_normal(5000) * 10.0 ** rng.integers(-300, 300, 5000),
                        tens, np.nextafter(tens, 0), np.nextafter(tens, np.inf),
                        [np.inf, -np.inf, np.nan, 0.0, -0.0, 1e300, 1e39, 3.4028235677973366e38]])
    want = [diagnose.binary32_number(float(v)) for v in x]
    assert bulk.binary32_numbers(x).tolist() == want
    assert 0.3 < sum(want) / len(want) < 0.7


def test_errors_in_ulps_on_arrays_are_ulps_error():
    rng = np.random.default_rng(2)
    exact = np.concatenate([rng.standard_normal(3000) * 10.0 ** rng.integers(-300, 300, 3000),
                            [0.0, 1e-310, 3.4e38, 3.5e38, 1.7976931348623157e308]])
    with np.errstate(over="ignore"):
        moves = [exact, np.nextafter(exact, np.inf), exact * (1 + 1e-9), -exact, exact + 1.0,
                 np.full(len(exact), np.inf), np.full(len(exact), np.nan), np.zeros(len(exact))]
    for precision in PRECISIONS:
        for x in moves:
            want = [ulps.error(float(v), float(e), precision) for v, e in zip(x, exact)]
            got = bulk.ulps_errors(x, exact, precision)
            assert [None if np.isnan(g) else g for g in got.tolist()] == want


@pytest.mark.parametrize("keep", [None, 3])
def test_merged_states_render_as_one_whatever_the_split(keep):
    family, seed, precision = "sphere/grazing", 21, "binary64"
    serials = np.arange(1, 241)

    def state(part):
        columns = bulk_columns.fresh_columns(family, seed, part, precision)
        return bulk.fold(columns, wrong_answers(columns, int(part[0])), keep=keep, max_ulps=0.5)

    whole = bulk_columns.fresh_columns(family, seed, serials, precision)
    answers = {}
    for part in np.array_split(serials, 8):     # each part's answers as the splits draw them
        for name, c in wrong_answers(bulk_columns.fresh_columns(family, seed, part, precision),
                                     int(part[0])).items():
            answers.setdefault(name, []).append(c)
    one = bulk.fold(whole, {k: np.concatenate(v) for k, v in answers.items()}, keep=keep,
                    max_ulps=0.5)
    again = lambda case_id: session.reproduce(case_id, precision, ["./kernel"])
    rendered = lambda s: (json.dumps(s.render("soak", again).as_dict(), sort_keys=True),
                          s.render("soak", again).render(worst=4))
    want = rendered(one)
    assert one.report.failures > 10 and one.report.families[family].failed_max_ulps
    for parts in (1, 2, 8):
        states = [state(p) for p in np.array_split(serials, 8)]
        groups = [bulk.merge(g) for g in np.array_split(np.array(states, dtype=object), parts)]
        assert rendered(bulk.merge(groups[::-1])) == want, parts     # merged in any order


def test_the_grading_benchmark_runs_on_small_sizes(capsys):
    """bench/bulk_grade.py on small N (its rates are for a person to read: none is asserted)."""
    from bench import bulk_grade
    bulk_grade.main(["--sizes", "2500", "--rounds", "1", "--soak", "30", "--core-hour-cost", "1"])
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("sphere/random: N = 2500: ") and "10^9 cases: " in out[0]
    assert out[1].startswith("soak shard (exact-generator draw, stable kernel, grading): N = 30: ")
    columns = bulk_grade.synthetic("sphere/random", 2500)       # repeated cases, renumbered
    assert len(columns) == 2500 and set(np.unique(columns.outcomes["case"])) == set(range(2500))


def test_unit_normals_on_arrays_are_math_hypots():
    """grade.is_unit: | |n| - 1 | <= room as operations.is_unit computes it (math.hypot), on
    normals whose length is at the room's edge, past it, huge and tiny."""
    rng = np.random.default_rng(5)
    room = 4 * 2.0 ** -53
    v = rng.standard_normal((20000, 3))
    v /= np.sqrt((v * v).sum(axis=1))[:, None]
    scale = 1 + rng.integers(-8, 9, 20000) * 2.0 ** -53
    n = np.concatenate([v * scale[:, None], v * 1e200, v * 1e-200, [[np.nan, 0, 0], [np.inf, 0, 0]]])
    want = [math.isfinite(math.hypot(*row)) and abs(math.hypot(*row) - 1) <= room for row in n.tolist()]
    got = bulk.is_unit(n[:, 0], n[:, 1], n[:, 2], np.full(len(n), room))
    assert got.tolist() == want
    assert 0.2 < sum(want[:20000]) / 20000 < 0.8        # the edge: both sides met


def test_a_plane_answer_whose_count_its_value_contradicts_fails_in_the_report_too():
    """statuses fails (count 1, t = -1) and (count 0, t > 0); the report's line for them, which
    has no count for a plane, must not read as a right answer."""
    serials = list(range(1, 31))
    columns = bulk_columns.fresh_columns("plane/random", 3, serials, "binary64")
    a = {name: np.array(c) for name, c in columns.expected.items()}
    hit = a["count"] == 1
    assert hit.any() and (~hit).any()
    a["count"] = np.where(hit, 0, 1)                # every count contradicts its value
    assert set(bulk.statuses(columns, a)) == {"fail"}
    report = bulk.grade(columns, a)
    assert report.failures == 30 and "malformed answer: 2 fields after the id" in report.render()


@pytest.mark.parametrize("precision", PRECISIONS)
def test_counting_the_failures_on_arrays_gives_folds_counts_and_worst(precision):
    """fold(counted=True): the failures counted on arrays, the `keep` worst graded by the runner
    when the state is rendered — the same counts, failures by --max-ulps, errors in ulps and
    failures kept as grading every one, whatever the split."""
    family, seed, keep = "sphere/random", 5, 4
    serials = np.arange(1, 4001)
    blocks = np.array_split(serials, 5)
    columns = [bulk_columns.fresh_columns(family, seed, part, precision) for part in blocks]
    answers = [wrong_answers(c, int(c.serials[0])) for c in columns]
    every = bulk.merge([bulk.fold(c, a, keep=keep, max_ulps=0.25) for c, a in zip(columns, answers)])
    states = [bulk.fold(c, a, keep=keep, max_ulps=0.25, counted=True) for c, a in zip(columns, answers)]
    counted = bulk.merge(states)
    want, got = every.render().as_dict(), counted.render().as_dict()
    row = every.report.families[family]
    assert row.failed > 20 * keep and row.failed_max_ulps and not every.counted
    assert counted.counted == row.failed and len(counted.candidates) == keep
    for name in ("cases", "pass", "acceptable", "fail", "failed_max_ulps", "worst", "ulps",
                 "ulps_unflagged", "matched_outcomes"):
        assert got["families"][family][name] == want["families"][family][name], name
    assert (got["ulps"], got["ulps_unflagged"], got["failed"]) == \
        (want["ulps"], want["ulps_unflagged"], want["failed"])
    assert got["failures"] == want["failures"]
    regrouped = bulk.merge([bulk.merge(states[3:]), bulk.merge(states[:3])])
    assert json.dumps(regrouped.render().as_dict(), sort_keys=True) == json.dumps(got, sort_keys=True)
    with pytest.raises(ValueError, match="keep"):
        bulk.fold(columns[0], answers[0], counted=True)
    with pytest.raises(ValueError, match="answer_of, explain"):
        bulk.fold(columns[0], answers[0], keep=keep, counted=True, explain=print)
    other = api.draw("plane/random", 40, seed=9, precision=columns[0].precision)
    with pytest.raises(ValueError, match="one family per counted State"):
        bulk.fold(other, other.expected, states[0], counted=True)
    with pytest.raises(ValueError, match="different families"):
        bulk.merge([states[0], bulk.fold(other, other.expected, keep=keep, max_ulps=0.25,
                                         counted=True)])


@pytest.mark.parametrize("family, precision", [("sphere/random", "binary32"),
                                               ("sphere/grazing", "binary64"),
                                               ("plane/random", "binary32"),
                                               ("scene/room", "binary64")])
def test_the_kinds_of_counted_failures_are_what_the_runners_verdicts_say(family, precision):
    """fold(counted=True)'s failures by kind (failure_kinds) against the runner grading each:
    a count kind where the answer's count is not the valid outcome's (that count), 'a t' where
    it is, a refusal, an error owed, a malformed answer and --max-ulps by their tags."""
    columns = bulk_columns.fresh_columns(family, 9, np.arange(1, 801), precision)
    answers = (wrong_scene_answers(columns, 9) if family.startswith("scene") else
               wrong_answers(columns, 9, plane_counts=family.startswith("plane")))
    state = bulk.fold(columns, answers, keep=3, max_ulps=0.25, counted=True)
    every = bulk.fold(columns, answers, max_ulps=0.25)
    want = {}
    for v in every.report.failed:
        valid = v.case.results[precision][0]
        if "ulps" in v.tags:
            kind = "ulps"
        elif "malformed" in v.tags:
            kind = "malformed"
        elif "refused-valid-input" in v.tags:
            kind = "refused valid input"
        elif v.tags & {"accepted-bad-input", "past-range-not-error"}:
            kind = "expected error"
        elif family.startswith("scene"):
            kind = "t or normal" if v.answer.index == valid.get("index") else "object"
        else:
            kind = "a t" if v.answer.count == valid["count"] else \
                f"count {v.answer.count}, expected {valid['count']}"
        want[kind] = want.get(kind, 0) + 1
    assert state.failed_as == want and sum(want.values()) == every.report.failures > 10
    assert len(want) >= 3

"""Fresh cases (conformance/generator/fresh.py) and the soak (conformance/runner/session.py).

A fresh suite is written in the committed form, valid against the schema,
its ids say their seed and regenerate their cases alone, and the runner
grades it with --vectors; `run --soak` passes a correct implementation and
fails a wrong one, each failure's printed command reproduces it, and the soak's report is
`run`'s for the same answers.  The
C++ client's builds are used where g++ is (the session's cpp_drivers);
elsewhere the reference's client and a deliberately wrong Python driver.
"""
import dataclasses
import json
import random
import shlex
import subprocess
import sys
import textwrap
from pathlib import Path

import jsonschema
import pytest

from conformance import suite as vectors
from conformance.operations import OPERATIONS
from conformance.generator import fresh
from conformance.generator.build import families as committed_families
from conformance.generator.family import (Choice, Coin, Draw, Exponent, Exponents, FreshDraw,
                                          rng)
from conformance.generator.writer import case_document
from conformance.runner import cli, session
from conformance.runner.session import FreshCases, Serials

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable
REFERENCE = [PY, "-m", "conformance.clients.python"]
SCHEMA = ROOT / "conformance" / "schema" / "vectors.schema.json"
FAMILIES = ["far-sphere", "sphere/grazing", "plane/random", "point_at/far", "normal_at/magnitude",
            "room"]
COUNT, SEED = 20, 42


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    out = tmp_path_factory.mktemp("fresh")
    args = ["generate", "--count", str(COUNT), "--seed", str(SEED), "--out", str(out)]
    for family in FAMILIES:
        args += ["--family", family]
    assert cli.main(args) == 0
    return out


def test_the_suite_has_the_committed_form_and_the_schema_accepts_it(generated):
    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA.read_text()))
    documents = {path.stem: json.loads(path.read_text()) for path in generated.glob("*.json")}
    assert sorted(documents) == sorted(p.stem for p in vectors.DEFAULT_DIR.glob("*.json"))
    for name, document in documents.items():
        errors = list(validator.iter_errors(document))
        assert not errors, f"{name}: {errors[0].message}"
    assert documents["sphere"]["number_of_cases"] == 2 * COUNT
    assert sorted(documents["sphere"]["families"]) == ["far-sphere", "grazing"]
    assert documents["errors"]["number_of_cases"] == 0
    suite = vectors.load(generated)
    assert len(suite.cases) == COUNT * len(FAMILIES)
    flat = (generated / "cases.txt").read_text()
    assert flat.startswith(vectors.FLAT_HEADER) and vectors.BINARY64_ONLY in flat


def test_ids_say_family_seed_and_serial(generated):
    suite = vectors.load(generated)
    serials = {}
    for case_id, case in suite.cases.items():
        family, seed, serial = fresh.parse_id(case_id)
        assert (family.operation, family.family, seed) == (case.file, case.family, SEED)
        assert fresh.fresh_id(family.name, seed, serial) == case_id
        serials.setdefault(family.name, []).append(serial)
    assert all(sorted(s) == list(range(1, COUNT + 1)) for s in serials.values())
    assert fresh.parse_id("sphere/far-sphere/0042") is None            # a committed id
    assert fresh.parse_id("sphere/far-sphere/s042-1") is None          # not canonical
    with pytest.raises(fresh.FreshError, match="lab-examples.*cannot be drawn fresh"):
        fresh.parse_id("sphere/lab-examples/s1-1")


def test_a_case_regenerated_from_its_id_alone_is_the_one_in_the_file(generated):
    suite = vectors.load(generated)
    documents = {path.stem: json.loads(path.read_text()) for path in generated.glob("*.json")}
    written = {c["id"]: c for d in documents.values() for c in d["cases"]}
    for case_id in suite.cases:
        again = fresh.regenerate(case_id)
        assert again == suite.cases[case_id]                  # every field and the flat line
        family, seed, serial = fresh.parse_id(case_id)
        assert case_document(fresh.case(family, seed, serial)) == written[case_id]


@pytest.mark.parametrize("name", fresh.FRESH)
def test_every_family_grades_what_its_file_would_hold(name):
    """The soak grades a Case made without writing a file: it equals the one read back from
    the written document, for every fresh family."""
    for serial in (1, 2, 3):
        made = fresh.case(fresh.FRESH[name], 9, serial)
        document = json.loads(json.dumps(case_document(made), allow_nan=False))
        written = vectors.Case.from_document(document, fresh.FRESH[name].operation)
        in_memory = fresh.case_object(fresh.FRESH[name], 9, serial)
        assert dataclasses.replace(in_memory, line="") == written


def test_the_runner_grades_the_generated_suite(generated, tmp_path, capsys):
    answers = tmp_path / "answers.txt"
    assert cli.main(["run", "--vectors", str(generated), "--precision", "binary64",
                     "--save-answers", str(answers), "--", *REFERENCE]) == 0
    assert f"{COUNT * len(FAMILIES)} cases" in capsys.readouterr().out
    assert cli.main(["grade", "--vectors", str(generated), "--precision", "binary64",
                     str(answers)]) == 0
    assert cli.main(["list", "--vectors", str(generated)]) == 0
    assert "sphere/far-sphere" in capsys.readouterr().out


# -- one record per family: the committed schedule and the fresh draw share its draws ------

def drawn_families():
    """(operation, Family) of every family with draws, in the operations' registration order."""
    return [(op, fam) for op in OPERATIONS for fam in committed_families(op).values()
            if fam.fresh is not None]


def test_the_fresh_order_names_every_family_with_a_draw_once():
    names = [f"{op}/{fam.name}" for op, fam in drawn_families()]
    assert len(fresh.ORDER) == len(set(fresh.ORDER)) == len(names) == 27
    assert set(fresh.ORDER) == set(names)
    assert [f.record for f in fresh.FRESH.values()] == [
        committed_families(name.split("/")[0])[name.split("/")[1]] for name in fresh.ORDER]


class Recording:
    """A family.Draw that records the parameters the committed schedule calls it with."""

    def __init__(self, draw):
        self.draw, self.ranges, self.calls = draw, draw.ranges, []

    def __call__(self, rand, *parameters):
        self.calls.append(parameters)
        return self.draw(rand, *parameters)


@pytest.mark.parametrize("operation, record", drawn_families(),
                         ids=[f"{op}/{fam.name}" for op, fam in drawn_families()])
def test_the_committed_schedule_samples_the_fresh_ranges_to_their_ends(operation, record):
    """Every committed call of a draw has its parameters in the draw's ranges (fresh cases
    are drawn from those ranges), and the committed values reach both ends of every
    exponent range and both sides of every coin: the fresh range is the committed
    schedule's hull, not a second statement of it.  A draw the schedule never calls has
    only Choice ranges, whose every value the schedule takes in turn (the scenes' views,
    the planes of origin-on-plane)."""
    recorders = [Recording(d) for d in record.fresh.draws]
    specs = list(record.schedule(rng(f"{operation}/{record.name}"), *recorders))
    assert specs == list(record.build())
    for recorder in recorders:
        if not recorder.calls:
            assert recorder.ranges and all(isinstance(r, Choice) for r in recorder.ranges)
            continue
        for i, allowed in enumerate(recorder.ranges):
            values = [call[i] for call in recorder.calls]
            assert all(v in allowed for v in values), (allowed, values)
            parts = ([Exponent(*allowed.first), Exponent(*allowed.second)]
                     if isinstance(allowed, Exponents) else [allowed])
            for part in parts:
                if isinstance(part, Exponent):
                    inside = [v for v in values if v in part]
                    assert (min(inside), max(inside)) == (part.lo, part.hi), part
            if isinstance(allowed, Coin):
                assert set(values) == {True, False}


def test_a_fresh_draw_samples_its_ranges_in_order_then_draws():
    """The stream a fresh case is drawn from: the choice of draw (shares: one random(),
    else random.choice), each parameter in order, then the draw itself."""
    seen = []
    one = Draw(lambda rand, k, flag: seen.append(("one", k, flag)) or "one",
                      Exponent(-3, 3), Coin())
    two = Draw(lambda rand: seen.append(("two",)) or "two")
    chosen_seen = set()
    for seed in range(20):
        rand, again = random.Random(seed), random.Random(seed)
        for shares in ((0.75, 0.25), None):
            got = FreshDraw("d", (one, two), shares)(rand)
            x = again.random() if shares else None
            chosen = (one if x < 0.75 else two) if shares else again.choice((one, two))
            chosen_seen.add((shares, got))
            if chosen is one:
                k, flag = round(again.uniform(-3, 3), 2), again.random() < 0.5
                assert (got, seen[-1]) == ("one", ("one", k, flag))
            else:
                assert (got, seen[-1]) == ("two", ("two",))
        assert rand.random() == again.random()
    assert len(chosen_seen) == 4          # each draw chosen, with shares and without


# -- usage errors --------------------------------------------------------------------------

@pytest.mark.parametrize("args", [
    ["run", "--soak", "0"], ["run", "--soak", "-5"], ["run", "--soak", "many"],
    ["generate", "--count", "0", "--out", "x"], ["run", "--soak", "10", "--seed", "-1"]])
def test_a_bad_count_or_seed_is_a_usage_error(args, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main([*args, "--precision", "binary64", "--", "true"] if args[0] == "run" else args)
    assert exit_.value.code == 2
    assert "number" in capsys.readouterr().err


@pytest.mark.parametrize("family, message", [
    ("lab-examples", "'lab-examples' is a fixed list of cases.*sphere/far-sphere"),
    ("no-such", "'no-such' is no family.*sphere/far-sphere"),
    ("sphere/range-binary64", "binary64 inputs only")])
def test_a_family_that_cannot_be_drawn_is_named(family, message, capsys):
    assert cli.main(["run", "--soak", "5", "--family", family, "--precision", "binary32",
                     "--", "true"]) == 2
    assert __import__("re").search(message, capsys.readouterr().err)


def test_usage_errors_of_soak_case_and_generate(tmp_path, capsys):
    assert cli.main(["run", "--soak", "5", "--case", "sphere/random/s1-1", "--precision",
                     "binary64", "--", "true"]) == 2
    assert cli.main(["run", "--seed", "3", "--precision", "binary64", "--", "true"]) == 2
    assert cli.main(["run", "--case", "sphere/grazing/s1-8", "--precision", "binary32",
                     "--", "true"]) == 2           # k > 7: binary64 inputs
    assert cli.main(["run", "--case", "sphere/nothing/0001", "--vectors", str(tmp_path / "none"),
                     "--precision", "binary64", "--", "true"]) == 2
    assert cli.main(["generate", "--family", "lab-examples", "--out", str(tmp_path)]) == 2
    assert cli.main(["generate", "--out", str(vectors.DEFAULT_DIR)]) == 2
    err = capsys.readouterr().err
    assert "binary64 only" in err and "committed vectors" in err and "no vector" in err


# -- the soak ------------------------------------------------------------------------------

def script(directory, name, body):
    """A Python program running `body`, with the repository importable wherever it runs."""
    path = directory / name
    path.write_text(f"import sys\nsys.path.insert(0, {str(ROOT)!r})\n" + textwrap.dedent(body))
    return [PY, str(path)]


WRONG = """\
    import sys
    from conformance.clients.python.adapter import answer
    for line in sys.stdin:
        reply = answer(line)
        if reply is None:
            continue
        words = reply.split()
        if line.startswith("sphere ") and words[1] == "2":       # the far root 0.1 % off
            words[3] = repr(float(words[3]) * 1.001)
        print(" ".join(words), flush=True)
"""


@pytest.fixture(scope="module")
def implementations(request, tmp_path_factory):
    """(precision, correct command, wrong command): the C++ stable and lab builds at binary32,
    or else the reference's client and a Python driver with a wrong far root at binary64."""
    try:
        drivers = request.getfixturevalue("cpp_drivers")
        return "binary32", drivers["stable"], drivers["lab"]
    except pytest.skip.Exception:
        return "binary64", REFERENCE, script(tmp_path_factory.mktemp("wrong"), "wrong.py", WRONG)


@pytest.fixture(scope="module")
def soaks(implementations, tmp_path_factory):
    """{'correct', 'wrong': (exit status, stdout, stderr, the --json file)} of
    `run --soak 2000 --seed 1` on each, the two run side by side (one core each)."""
    precision, correct, wrong = implementations
    out = tmp_path_factory.mktemp("soaks")
    running = {}
    for name, command in (("correct", correct), ("wrong", wrong)):
        args = [PY, "-m", "conformance", "run", "--soak", "2000", "--seed", "1", "--precision",
                precision, "--json", str(out / f"{name}.json"), "--", *command]
        running[name] = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE,
                                         stderr=subprocess.PIPE, text=True)
    return {name: (*proc.communicate(timeout=300)[:2], proc.returncode, out / f"{name}.json")
            for name, proc in running.items()}


def test_a_soak_passes_a_correct_implementation(soaks):
    out, err, status, report = soaks["correct"]
    assert status == 0, out + err
    assert "PASS: " in out and "total" in out
    summary = json.loads(report.read_text())
    assert summary["ok"] and summary["cases"] + summary["skipped"] == 2000
    assert summary["report_format"] == 1 and summary["fresh"]["cases"] == 2000


def test_a_soak_fails_a_wrong_implementation_and_each_command_reproduces(implementations, soaks):
    precision, _, wrong = implementations
    out, err, status, report = soaks["wrong"]
    assert status == 1, out + err
    summary = json.loads(report.read_text())
    assert summary["failed"] > 20 and not summary["ok"]
    assert summary["families"]["sphere/far-sphere"]["fail"] > 0
    shown = [line.split("again:", 1)[1].strip() for line in out.splitlines()
             if line.startswith("      again:    python -m conformance")]
    # the worst --worst (3) of each failing family, each with the command that runs it again
    failing = {group: row["fail"] - row["unanswered"] for group, row in summary["families"].items()
               if row["fail"] > row["unanswered"]}
    assert len(shown) == sum(min(3, n) for n in failing.values()) > 0
    for group, n in failing.items():
        assert f"\n{group}: {n} failed" in out
        assert n <= 3 or f"  ... and {n - 3} more (--worst N shows more; --json FILE " in out
    assert len(summary["failures"]) == sum(min(session.KEPT, n) for n in failing.values())
    first = summary["failures"][0]
    assert shown[0] == first["reproduce"] == shlex.join(
        ["python", "-m", "conformance", "run", "--case", first["id"], "--precision", precision,
         "--", *wrong])
    command = shlex.split(shown[0])
    again = subprocess.run([PY, *command[1:]], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert again.returncode == 1, again.stdout + again.stderr
    assert f"  {first['id']}: {first['reason']}" in again.stdout
    # and the same case passes the correct implementation
    assert cli.main(["run", "--case", first["id"], "--precision", precision, "--",
                     *implementations[1]]) == 0


READ_ALL = """\
    import sys
    from conformance.clients.python.adapter import answer
    lines = sys.stdin.read().splitlines()          # everything first
    for line in reversed(lines):                    # and answered last case first
        reply = answer(line)
        if reply is not None:
            print(reply)
"""


def test_a_program_that_reads_everything_first_is_graded_case_by_case(tmp_path):
    """With a window of 8 cases, 150 of 160 are drawn again from their ids when their answers
    come; the serials answered in reverse still end as one run."""
    mix = fresh.select(["point_at/random", "normal_at/random"])
    source = FreshCases(160, 3, mix, "binary64", window=8)
    report = session.soak(160, 3, mix, "binary64", script(tmp_path, "read_all.py", READ_ALL),
                          timeout=60, source=source)
    assert report.ok, report.render()
    assert report.cases == 160 and source.regenerated == 152 == report.fresh["regenerated"]
    assert source.done.lo == [1] and source.done.hi == [160]


MISBEHAVES = """\
    import sys
    from conformance.clients.python.adapter import answer
    for number, line in enumerate(sys.stdin):
        reply = answer(line)
        if reply is None or number == 5:
            continue                                # case 5 unanswered
        print(reply)
        if number == 7:
            print(reply)                            # case 7 answered twice
    print("sphere/random/s3-9999 0 -1 -1")          # a case never asked
    print("garbage")
"""


def test_a_soak_sees_missing_duplicate_and_unasked_answers(tmp_path):
    mix = fresh.select(["point_at/random", "normal_at/random"])      # in turn: 5 is point_at's
    report = session.soak(12, 3, mix, "binary64", script(tmp_path, "misbehaves.py", MISBEHAVES),
                          timeout=60)
    problems = "\n".join(report.problems)
    rows = report.rows()
    # the one failure is the unanswered case
    assert not report.ok and report.failures == 1 and rows["point_at/random"]["unanswered"] == 1
    assert "1 cases got no answer: point_at/random/s3-5" in problems
    assert "--case point_at/random/s3-5" in problems
    assert "1 cases answered more than once" in problems
    assert "1 answers for cases that were not asked" in problems and "1 lines that are no" in problems
    assert rows["point_at/random"]["fail"] == 1 and rows["normal_at/random"]["fail"] == 0
    assert rows["normal_at/random"]["pass"] == 6 and rows["point_at/random"]["pass"] == 5


def test_serials_keep_runs():
    rand = random.Random(1)
    order = list(range(1, 201))
    rand.shuffle(order)
    kept = Serials()
    for x in order[:150]:
        kept.add(x)
        kept.add(x)
    assert all((x in kept) == (x in set(order[:150])) for x in range(0, 202))
    missing = [x for a, b in kept.gaps(200) for x in range(a, b + 1)]
    assert missing == sorted(order[150:])
    for x in order[150:]:
        kept.add(x)
    assert (kept.lo, kept.hi, list(kept.gaps(200))) == ([1], [200], [])


# -- one session: run and --soak say the same of the same answers --------------------------

def report_from_table_on(out):
    """A report from its table on: what the answers decide.  The title (what was graded, in
    how long) and a soak's note under it (the cases skipped or drawn again) say how the
    cases came, and differ by design."""
    lines = out.splitlines()
    return lines[lines.index(""):]


def same_answers_both_ways(tmp_path, precision, run_args, soak_args, command):
    """(run's stdout and JSON, the soak's stdout and JSON) for the same command."""
    done = {}
    for name, args in (("run", run_args), ("soak", soak_args)):
        report = tmp_path / f"{name}.json"
        proc = subprocess.run([PY, "-m", "conformance", "run", *args, "--precision", precision,
                               "--json", str(report), "--", *command],
                              cwd=ROOT, capture_output=True, text=True, timeout=300)
        done[name] = proc.returncode, proc.stdout, json.loads(report.read_text())
    return done["run"], done["soak"]


SAME = ("families", "ulps", "ulps_unflagged", "output_problems", "digits", "failed", "failures",
        "ok", "cases", "max_ulps", "report_format", "run_problems")
"""What the JSON of run and of --soak must agree on: everything the answers decide."""


@pytest.mark.parametrize("how", ["generate", "case"])
def test_run_and_soak_print_the_same_report_for_the_same_answers(how, tmp_path):
    """The same fresh cases graded by `run` (a generated suite with --vectors, or the ids with
    --case) and by `run --soak`, answered by the same wrong driver: the same report from the
    table on (hints, worst cases, the commands that run them again, the verdict), and the
    same JSON but for the title's fields."""
    wrong = script(tmp_path, "wrong.py", WRONG)
    if how == "generate":       # one family: the soak's serials are the generated suite's
        count, seed = 60, 11
        out = tmp_path / "fresh"
        assert cli.main(["generate", "--family", "far-sphere", "--count", str(count), "--seed",
                         str(seed), "--out", str(out)]) == 0
        run_args = ["--vectors", str(out)]
        soak_args = ["--soak", str(count), "--seed", str(seed), "--family", "far-sphere"]
    else:                       # families in turn: the ids the soak draws, named one by one
        count, seed = 24, 4
        mix = fresh.select(["far-sphere", "sphere/grazing", "point_at/random"], "binary64")
        ids = [fresh.fresh_id(mix[(s - 1) % len(mix)].name, seed, s) for s in range(1, count + 1)]
        run_args = [a for i in ids for a in ("--case", i)]
        soak_args = ["--soak", str(count), "--seed", str(seed)] + [
            a for f in mix for a in ("--family", f.name)]
    (run_status, run_out, run_json), (soak_status, soak_out, soak_json) = same_answers_both_ways(
        tmp_path, "binary64", run_args, soak_args, wrong)
    assert run_status == soak_status == 1, run_out + soak_out
    assert "sphere/far-sphere: " in run_out and "      again:    " in run_out   # something to compare
    assert report_from_table_on(run_out) == report_from_table_on(soak_out)
    assert {k: run_json[k] for k in SAME} == {k: soak_json[k] for k in SAME}
    assert run_json["fresh"] is None and soak_json["fresh"]["cases"] == count

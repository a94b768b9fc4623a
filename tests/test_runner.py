"""The runner: grading, the answer protocol, and robustness against the implementation under test.

Runs against hand-made vectors (tests/runner_vectors.py) so that every
expected verdict here is worked out by hand, not taken from the code.
"""
import copy
import json
import os
import math
import re
import shlex
import subprocess
import sys
import textwrap

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.generator.tolerance import K
from conformance.precision import BINARY32
from conformance.runner import answers, cli, session
from conformance.runner.grading import excess, grade
from conformance.suite import ACCEPTABLE, FAIL, PASS
from conformance.runner.numbers import parse_number

PY = sys.executable
COMMITTED = (vectors.DEFAULT_DIR / "cases.txt").exists()
REFERENCE = [PY, "-m", "conformance.clients.python"]


@pytest.fixture(scope="module")
def vector_dir(tmp_path_factory):
    return runner_vectors.write(tmp_path_factory.mktemp("vectors"))


@pytest.fixture(scope="module")
def suite(vector_dir):
    return vectors.load(vector_dir)


def run_cli(*args):
    """(exit status, stdout, stderr) of python -m conformance ARGS, in a subprocess."""
    done = subprocess.run([PY, "-m", "conformance", *args], capture_output=True, text=True, timeout=120)
    return done.returncode, done.stdout, done.stderr


def fake(tmp_path, body):
    """A command running `body` as a Python script: a misbehaving implementation."""
    script = tmp_path / "fake.py"
    script.write_text(textwrap.dedent(body))
    return [PY, str(script)]


def reference_answers(vector_dir):
    """The reference's answers to every fixture case, by id (run once, through the real client)."""
    text = (vector_dir / "cases.txt").read_text()
    done = subprocess.run(REFERENCE, input=text, capture_output=True, text=True, timeout=60, check=True)
    return dict(line.split(" ", 1) for line in done.stdout.splitlines())


# -- numbers and answer lines ---------------------------------------------------

@pytest.mark.parametrize("token, value", [
    ("1", 1.0), ("-1", -1.0), ("2.5e3", 2500.0), (".5", 0.5), ("0x1.8p+1", 3.0),
    ("-0x1p-149", -2.0 ** -149), ("1e-45", 1e-45), ("inf", float("inf")), ("-Infinity", float("-inf"))])
def test_numbers_are_read_as_strtod_reads_them(token, value):
    assert parse_number(token) == value


@pytest.mark.parametrize("token", ["1_000", "1,5", "0x", "e5", "1e", "--1", "nanx", ""])
def test_what_strtod_would_not_read_is_not_a_number(token):
    assert parse_number(token) is None


def test_nan_is_a_number_but_never_inside_an_interval():
    from conformance.operations import inside
    x = parse_number("nan")
    assert x != x and not inside(x, [None, None])


def test_answer_shapes():
    ops = {"s": "sphere", "p": "plane", "c": "scene", "x": "point_at"}
    read = answers.read("s 2 1 3\np -1\nc 1 4 0 0 -1\nx 1 2 3\n# comment\n\ns error\n", ops)
    assert read.by_id["s"].count == 2 and read.by_id["s"].t == (1.0, 3.0)
    assert read.by_id["p"].count == 0
    assert read.by_id["c"].index == 1 and read.by_id["c"].normal == (0.0, 0.0, -1.0)
    assert read.by_id["x"].point == (1.0, 2.0, 3.0)
    assert read.duplicates == {"s": 1}


@pytest.mark.parametrize("text, problem", [
    ("s 3 1 2", "count '3'"), ("s 1 1", "2 fields"), ("s 2 one 2", "'one' is not a number"),
    ("s 1.0 1 -1", "count '1.0'"), ("c -1 4", "needs t = -1"), ("c 1.5 4", "not an integer"),
    ("c -2 -1", "neither an object"), ("p", "0 fields"),
    ("p error extra", "nothing may follow 'error' (here: 'extra')"),
    ("s error argument radius", "nothing may follow 'error' (here: 'argument radius')")])
def test_malformed_answers_say_what_is_wrong(text, problem):
    ops = {"s": "sphere", "c": "scene", "p": "plane"}
    answer = answers.read(text, ops).by_id[text.split()[0]]
    assert answer.kind == "malformed" and problem in answer.problem


# -- grading against outcomes ---------------------------------------------------------

def test_excess_is_the_error_over_the_tolerance_on_its_side():
    assert excess(11.0, 10.0, [9.0, 12.0]) == 0.5
    assert excess(8.0, 10.0, [9.0, 12.0]) == 2.0
    assert excess(10.0, 10.0, [10.0, 10.0]) == 0.0
    assert excess(10.5, 10.0, [10.0, 10.0]) == float("inf")
    assert excess(1e9, 10.0, [None, None]) == 0.0
    assert excess(0.0, 1e-8, [0.0, 2e-6]) == pytest.approx(1e-8 / (2e-6 - 1e-8))   # clipped at 0


def one(suite, case_id, text, precision="binary64"):
    case = suite.cases[case_id]
    answer = answers.read(f"{case_id} {text}", {case_id: case.operation}).by_id[case_id]
    return grade(case, answer, precision)


@pytest.mark.parametrize("case_id, text, status, tag", [
    ("sphere/lab-example/0000", "2 1 3", PASS, None),
    ("sphere/lab-example/0000", "2 1 3.0000001", FAIL, None),        # outside [3 - 3e-12, 3 + 3e-12]
    ("sphere/lab-example/0000", "2 3 1", FAIL, "t-order"),
    ("sphere/lab-example/0000", "2 nan 3", FAIL, "nan"),
    ("sphere/tangent/0000", "1 5 -1", PASS, None),
    ("sphere/tangent/0000", "0 -1 -1", ACCEPTABLE, None),          # the listed acceptable outcome
    ("sphere/tangent/0000", "2 5 5", FAIL, "tangent-twice"),          # even though count 2 is listed
    ("sphere/tangent/0000", "2 5 5.000000000001", ACCEPTABLE, None),  # two roots, near tangency
    ("sphere/tangent/0000", "1 5 5", FAIL, "absent-not-no-hit"),
    ("sphere/inside/0000", "2 -1 1", FAIL, "negative-t"),
    ("sphere/normalize/0000", "2 1.5 2.5", FAIL, "unnormalized"),
    ("sphere/normalize/0001", "2 3 5", FAIL, "normalized-anyway"),
    ("plane/parallel/0000", "inf", FAIL, "parallel-hit"),
    ("plane/lab/0000", "error", FAIL, "refused-valid-input"),
    ("scene/miss-first/0000", "0 -1", FAIL, "no-hit-as-t"),
    ("scene/ties/0000", "1 5", FAIL, "tie"),
    ("scene/basic/0000", "0 4 0 0 1", FAIL, "normal-flipped"),
    ("scene/basic/0000", "0 4 0 0 -1", PASS, None),
    ("scene/basic/0000", "0 4", PASS, None),                     # the normal is optional
    ("scene/miss/0000", "-1 -1", PASS, None),
    ("point_at/basic/0000", "1 5 7", PASS, None),
    ("point_at/basic/0000", "1 17 23", FAIL, "unnormalized"),           # P + D t with the raw D
    ("point_at/range/0000", "3.828176627860558e+38 0 0", PASS, None),
    ("errors/radius/0000", "error", PASS, None),
    ("errors/radius/0000", "0 -1 -1", FAIL, "accepted-bad-input"),
])
def test_grading(suite, case_id, text, status, tag):
    verdict = one(suite, case_id, text)
    assert verdict.status == status, verdict.reason
    if tag:
        assert tag in verdict.tags, (verdict.reason, verdict.tags)


def test_a_value_past_the_precisions_range_is_an_error_there(suite):
    verdict = one(suite, "point_at/range/0000", "3.828176627860558e+38 0 0", "binary32")
    assert verdict.status == FAIL and verdict.tags == {"past-range-not-error"}
    assert verdict.reason.startswith("expected 'error': the exact value (3.828176627860558e+38, 0, 0) "
                                     "is past the largest binary32 number")
    assert one(suite, "point_at/range/0000", "error", "binary32").status == PASS


def test_a_failure_reports_its_error_as_a_multiple_of_the_tolerance(suite):
    verdict = one(suite, "sphere/lab-example/0000", "2 1 3.000000000009")
    assert verdict.status == FAIL and 2.9 < verdict.multiple < 3.1
    assert "× tolerance" in verdict.reason


def test_selection_by_precision_family_and_flag(suite):
    everything = suite.select("binary64")
    assert len(suite.select("binary32")) == len(everything) - 3      # binary64-range is binary64 only
    assert {c.family for c in suite.select("binary64", ["tangent"])} == {"tangent"}
    assert {c.id for c in suite.select("binary64", ["sphere/far-sphere"])} == {"sphere/far-sphere/0000"}
    assert [c.id for c in suite.select("binary64", flags=["binary64-range"])] == [
        "plane/binary64-range/0000", "sphere/binary64-range/0000", "sphere/binary64-range/0001"]


# -- whole runs through the command line -----------------------------------------------

def test_the_reference_passes_every_fixture_case(vector_dir):
    status, out, err = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir), "--", *REFERENCE)
    assert status == 0, out + err
    assert "PASS: 33 passed, 0 acceptable, 0 failed." in out


def test_help_explains_the_protocol():
    status, out, _ = run_cli("run", "--help")
    assert status == 0 and "ID COUNT T1 T2" in out and "--timeout" in out and "exit status" in out
    limits = " ".join(out[out.index("limits (run):"):].split())
    assert "written more than 1000 bytes per case (at least 16 MiB) to its standard output" in limits
    assert "Its standard error is read to the end, never graded and never a reason to stop it" in limits


def test_grade_reads_an_offline_results_file_and_json_report(vector_dir, tmp_path):
    good = reference_answers(vector_dir)
    good["sphere/lab-example/0000"] = "2 1 4"
    results = tmp_path / "answers.txt"
    results.write_text("".join(f"{k} {v}\n" for k, v in good.items()))
    status, out, _ = run_cli("grade", "--precision", "binary64", "--vectors", str(vector_dir),
                             "--json", str(tmp_path / "r.json"), str(results))
    assert status == 1
    assert "sphere/lab-example/0000: t2 = 4 outside" in out
    report = json.loads((tmp_path / "r.json").read_text())
    assert [f["id"] for f in report["failures"]] == ["sphere/lab-example/0000"]
    assert report["families"]["sphere/lab-example"]["fail"] == 1


def test_usage_errors_exit_2(vector_dir):
    assert run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir), "--family", "nope",
                   "--", "true")[0] == 2
    assert run_cli("run", "--precision", "binary64", "--vectors", "/nonexistent", "--", "true")[0] == 2
    assert run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir))[0] == 2


MISBEHAVIOUR = {
    # name: (script, what the report must say; a run problem first, on the line below the title)
    "crash": ("""
        import os, signal, sys
        lines = [l for l in sys.stdin if not l.startswith('#')]
        print(lines[0].split()[1], '2 1 3', flush=True)
        os.kill(os.getpid(), signal.SIGSEGV)
        """, ["killed by SIGSEGV after answering 1 of 33 cases", "32 cases got no answer"]),
    "exit-status": ("""
        import sys
        sys.stdin.read()
        sys.stderr.write('out of cheese\\n')
        sys.exit(3)
        """, ["exited with status 3 after answering 0 of 33 cases", "    | out of cheese"]),
    "hang": ("""
        import sys, time
        print('sphere/lab-example/0000 2 1 3', flush=True)
        time.sleep(60)
        """, ["timed out after 2 s and was killed, after answering 1 of 33 cases"]),
    "garbage": ("""
        import sys
        sys.stdin.read()
        print('hello world')
        print('sphere/lab-example/0000 two 1 3')
        print('sphere/nope/0000 0 -1 -1')
        print('sphere/tangent/0000 1 5 -1')
        print('sphere/tangent/0000 1 5 -1')
        print('sphere/behind/0000 0 nan -1')
        print('plane/lab/0000 nan')
        """, ["1 lines that are no answer (no case id first): line 1 'hello world'",
              "malformed answers (graded as failures): line 2", "'two' is not a number",
              "1 answers for ids that are no case: line 3 'sphere/nope/0000 0 -1 -1'",
              "1 cases answered more than once (the first answer is graded): sphere/tangent/0000",
              "1 answers contain NaN: plane/lab/0000", "an absent root is nan"]),
    "endless-output": ("""
        import sys
        line = 'sphere/lab-example/0000 2 1 3\\n' * 10000
        while True:
            sys.stdout.write(line)
        """, ["wrote more than 16777216 bytes to standard output and was stopped",
              "(the cap: 1000 bytes per case, at least 16 MiB)", "cases answered more than once"]),
}
RUN_PROBLEMS = {"crash", "exit-status", "hang", "endless-output"}


@pytest.mark.parametrize("name", sorted(MISBEHAVIOUR))
def test_a_misbehaving_implementation_gets_clear_lines_and_no_traceback(name, vector_dir, tmp_path):
    script, expected = MISBEHAVIOUR[name]
    status, out, err = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                               "--timeout", "2", "--", *fake(tmp_path, script))
    assert status == 1
    assert "Traceback" not in out + err
    for text in expected:
        assert text in out, f"missing {text!r} in\n{out}"
    if name in RUN_PROBLEMS:
        assert out.splitlines()[1].startswith(f"  ! {expected[0]}"), out
    assert "FAIL:" in out


# -- what stops a program, and what never does -----------------------------------------

def test_a_correct_program_may_write_megabytes_to_standard_error(vector_dir, tmp_path):
    """Debug text is no fault: 2.6 MB of it (80 KB a case, some lines 5000 characters long) is
    read to the end, the program passes, and the report shows a few lines of it, each cut short."""
    status, out = report_of(vector_dir, tmp_path, "binary64", """
        def transform(case, words):
            sys.stderr.write(('debug: ' + ' '.join(case) + '\\n') * 500 + 'x' * 5000 + '\\n')
            return words
        """, "--json", str(tmp_path / "report.json"))
    lines = out.splitlines()
    assert status == 0 and lines[-1] == "PASS: 33 passed, 0 acceptable, 0 failed.", out
    written = int(re.fullmatch(r"  its standard error \((\d+) bytes, not graded\), the last 8 lines:",
                               lines[1]).group(1))
    assert written > 2_500_000
    tail = lines[2:10]
    assert all(line.startswith("    | ") and len(line) <= len("    | ") + 120 for line in tail), tail
    assert tail[-1] == "    | " + "x" * 117 + "..."
    kept = json.loads((tmp_path / "report.json").read_text())["stderr"]
    assert kept["bytes"] == written and len(kept["tail"]) == 64 << 10


@pytest.mark.parametrize("why", ["No such file or directory", "Permission denied"])
def test_a_program_that_cannot_start_is_a_usage_error_said_first(vector_dir, tmp_path, why):
    program = tmp_path / "driver"
    if why == "Permission denied":
        program.write_text("#!/bin/sh\n")             # there, but not executable
    status, out, err = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                               "--family", "lab-example", "--", str(program), "--fast")
    lines = out.splitlines()
    assert status == 2 and "Traceback" not in out + err
    assert lines[1].startswith(f"  ! could not start '{program}': {why}")
    assert lines[2:] == ["", "FAIL: the command could not be started; no case was run."]


def cannot_start(vector_dir, *command, cwd=None):
    """The line that says why `command` could not be started (and that it is the only problem)."""
    done = subprocess.run([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                           str(vector_dir), "--family", "lab-example", "--", *command],
                          capture_output=True, text=True, timeout=120, cwd=cwd,
                          env={**os.environ, "PYTHONPATH": os.getcwd()})
    lines = done.stdout.splitlines()
    assert done.returncode == 2 and "Traceback" not in done.stdout + done.stderr
    assert lines[2:] == ["", "FAIL: the command could not be started; no case was run."]
    return lines[1]


def test_a_program_that_cannot_start_gets_its_likely_fix(vector_dir, tmp_path):
    """The bare OS error, then the fix a new user needs: each made the way a user makes it."""
    folder = tmp_path / "build"
    folder.mkdir()
    assert cannot_start(vector_dir, str(folder)).endswith(": it is a directory; give the program "
                                                          "in it (a driver, not its folder)")
    script = tmp_path / "driver.js"             # a script with no '#!' line, but its run bit
    script.write_text("console.log('hi')\n")
    script.chmod(0o755)
    line = cannot_start(vector_dir, str(script))
    assert "Exec format error" in line and "add a `#!` line first (`#!/usr/bin/env node`)" in line
    assert f"or run it as `node {script}`" in line
    plain = tmp_path / "driver"                 # a script with its '#!' line, no run bit
    plain.write_text("#!/bin/sh\n")
    assert cannot_start(vector_dir, str(plain)).endswith(
        f"Permission denied: it has no run bit; `chmod +x {plain}` makes it a program")
    line = cannot_start(vector_dir, "driver.js", cwd=tmp_path)   # here, but not on PATH
    assert line.endswith("No such file or directory: a name without a '/' is looked up on PATH, "
                         "and it is not there; did you mean ./driver.js?")
    missing = tmp_path / "needs-node"
    missing.write_text("#!/nonexistent/bin/node\n")
    missing.chmod(0o755)
    assert cannot_start(vector_dir, str(missing)).endswith(
        "its `#!` line names /nonexistent/bin/node, which does not exist here")


def test_a_crash_is_the_first_line_with_the_end_of_standard_error_below(vector_dir, tmp_path):
    command = fake(tmp_path, """
        import os, signal, sys
        sys.stdin.readline()
        sys.stderr.write('starting\\n' * 1000 + 'assertion failed: \\x1b[31ma > 0\\n')
        sys.stderr.flush()
        os.kill(os.getpid(), signal.SIGSEGV)
        """)
    status, out, _ = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                             "--json", str(tmp_path / "report.json"), "--", *command)
    lines = out.splitlines()
    assert status == 1
    assert lines[1:4] == ["  ! killed by SIGSEGV after answering 0 of 33 cases",
                          "  its standard error (9029 bytes, not graded), the last 8 lines:",
                          "    | starting"]
    assert lines[10:12] == ["    | assertion failed: ?[31ma > 0", ""]     # no terminal control gets through
    report = json.loads((tmp_path / "report.json").read_text())
    assert list(report)[:5] == ["report_format", "precision", "source", "ok", "run_problems"]
    assert report["report_format"] == 1
    assert report["run_problems"] == ["killed by SIGSEGV after answering 0 of 33 cases"]


def test_a_program_that_answers_nothing_gets_one_line_not_a_page_per_family(vector_dir, suite, tmp_path):
    status, out, _ = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                             "--", *fake(tmp_path, "import sys\nsys.stdin.read()\n"))
    lines = after_table(out)
    families = len({case.group for case in suite.select("binary64")})
    # by weight: sphere/chord's 5 cases, the 2 each of sphere/binary64-range and sphere/normalize,
    # then the families of 1 case by name (tests/runner_vectors.py)
    some = (f"sphere/chord, sphere/binary64-range, sphere/normalize, errors/origin, errors/radius "
            f"and {families - 5} more")
    assert status == 1
    assert out.splitlines()[1] == "  ! exited with status 0 without answering any of the 33 cases"
    assert lines[1].startswith("  ! 33 cases got no answer: ")
    assert lines[2:] == [f"{families} families failed only by cases left unanswered: {some}",
                         f"FAIL: 0 passed, 0 acceptable, 33 failed in {families} families ({some}); "
                         "2 problems with the run or its output."]


@pytest.mark.parametrize("option, value", [("--timeout", "0"), ("--timeout", "-5"), ("--timeout", "nan"),
                                           ("--timeout", "inf"), ("--timeout", "soon"),
                                           ("--worst", "-1"), ("--worst", "1.5")])
def test_an_invalid_option_value_is_a_usage_error_naming_the_option(option, value, capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", "--precision", "binary64", f"{option}={value}", "--", "true"])
    assert stop.value.code == 2 and f"argument {option}: '{value}'" in capsys.readouterr().err


def long_path_driver(tmp_path):
    """The reference behind a script at a path of 200 characters or more (a driver deep in a
    build tree): the progress line's label."""
    where = tmp_path.joinpath(*["build-" + "x" * 60] * 3, "Release")
    where.mkdir(parents=True)
    driver = where / "driver"
    driver.write_text(f"#!/bin/sh\nexec {shlex.join(REFERENCE)} \"$@\"\n")
    driver.chmod(0o755)
    assert len(str(driver)) >= 200
    return str(driver)


@pytest.mark.parametrize("columns, locale", [(40, "C"), (80, "C.UTF-8"), (300, "C.UTF-8")])
def test_the_progress_line_on_a_terminal_needs_no_tqdm(vector_dir, tmp_path, columns, locale):
    """The runner ships with the standard library alone: on a terminal (a pty here, `columns`
    wide), with tqdm made unimportable, it draws its progress line and erases it; the line
    leads with the count, so that a driver at a path of 200 characters, on a narrow terminal,
    under any locale, still shows it, and it never wraps."""
    import fcntl
    import os
    import pty
    import struct
    import termios
    (tmp_path / "tqdm.py").write_text("raise ImportError('the runner must not need tqdm')\n")
    driver = long_path_driver(tmp_path)
    screen, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES") and not k.startswith("LC_")}
    runner = subprocess.Popen([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                               str(vector_dir), "--", driver], stdout=subprocess.PIPE, stderr=terminal,
                              env={**env, "PYTHONPATH": f"{tmp_path}{os.pathsep}{os.getcwd()}",
                                   "LC_ALL": locale, "LANG": locale})
    os.close(terminal)
    out = runner.communicate(timeout=60)[0].decode()
    drawn = b""
    while True:
        try:
            drawn += os.read(screen, 65536) or b""
        except OSError:         # the terminal's other end is closed: everything is read
            break
    os.close(screen)
    assert runner.returncode == 0 and out.splitlines()[-1] == "PASS: 33 passed, 0 acceptable, 0 failed."
    assert re.search(rb"\r\d+/33 answers", drawn), drawn
    assert drawn.split(b"\r")[-2].strip() == b"" and b"Traceback" not in drawn
    drawings = [d for d in drawn.split(b"\r") if d.strip()]
    assert drawings and all(len(d) <= columns - 1 for d in drawn.split(b"\r")), drawn
    assert all(re.match(rb"\d+/33 answers", d) for d in drawings), drawings
    label = drawings[-1].split(b"answers/s", 1)[1].strip()
    if columns < 60:                                    # the count first, what fits of the label
        assert driver.encode().endswith(label.split(b"...")[-1])
    elif columns >= len(driver) + 40:
        assert label == driver.encode()                 # room for it all: whole
    else:                                               # else its start and its program's name
        assert label.endswith(b"/Release/driver") and b"..." in label
        assert driver.encode().startswith(label.split(b"...")[0])


def test_answered_cases_are_still_graded_after_a_crash(vector_dir, tmp_path):
    good = reference_answers(vector_dir)
    command = fake(tmp_path, f"""
        import sys
        sys.stdin.read()
        answers = {json.dumps(good)}
        for i, (k, v) in enumerate(answers.items()):
            if i < 10:
                print(k, v)
        sys.stdout.flush()
        raise SystemExit(-11 % 256)
        """)
    status, out, _ = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir), "--", *command)
    assert status == 1
    assert "FAIL: 10 passed, 0 acceptable, 23 failed" in out
    assert "23 cases got no answer" in out
    assert "answer:   (none)" not in out        # an unanswered case is no example of a failure


def test_an_implementation_that_never_reads_its_input(suite):
    """A megabyte of case lines to a command that reads none: no deadlock, no traceback."""
    case = suite.cases["sphere/lab-example/0000"]
    command = [PY, "-c", "print('sphere/lab-example/0000 2 1 3')"]
    report = session.grade_command(suite, [case] * 20000, "binary64", command, timeout=20)
    assert report.verdicts[0].status == PASS
    assert not any("timed out" in p for p in report.problems)


def test_every_family_hint_names_a_family_of_the_vectors(committed_suite):
    """The hint table (families and flags to spec sections) has no stale entries."""
    from conformance.runner import hints
    suite = committed_suite
    families = set(suite.known_families())
    stale = [h.key for h in hints.TABLE if h.key.startswith("family:") and h.key[len("family:"):] not in families]
    stale += [h.key for h in hints.TABLE if h.key.startswith("flag:") and h.key[len("flag:"):] not in suite.known_flags()]
    assert not stale, stale
    for hint in hints.TABLE:
        assert hint.where.startswith("spec/"), hint


def test_hints_put_what_the_answers_show_before_what_the_inputs_provoke(suite):
    """A far-sphere case answered with a negative t: the pattern is the hint, not the cancellation."""
    from conformance.runner import hints
    verdict = one(suite, "sphere/far-sphere/0000", "2 -5 65536.66", precision="binary32")
    assert {"negative-t", "discriminant-cancels"} <= verdict.tags
    chosen = [hint.key for hint, _ in hints.for_family("sphere/far-sphere", [verdict])]
    assert chosen == ["tag:negative-t"]
    bare = one(suite, "sphere/far-sphere/0000", "1 65536 -1", precision="binary32")
    assert [hint.key for hint, _ in hints.for_family("sphere/far-sphere", [bare])] == ["tag:discriminant-cancels"]


def test_saved_answers_grade_offline_to_the_same_verdict(vector_dir, tmp_path):
    saved = tmp_path / "saved.txt"
    status, out, _ = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                             "--save-answers", str(saved), "--", *REFERENCE)
    status2, out2, _ = run_cli("grade", "--precision", "binary64", "--vectors", str(vector_dir), str(saved))
    assert status == status2 == 0
    assert out.splitlines()[-1] == out2.splitlines()[-1] == "PASS: 33 passed, 0 acceptable, 0 failed."


def test_a_reader_that_stops_early_gets_no_traceback():
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    # `python -m conformance list | head -1`, without a shell.
    import fcntl
    runner = subprocess.Popen([sys.executable, "-m", "conformance", "list"], cwd=root,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # A one-page pipe, smaller than the listing, so the runner's writes outlive the reader.
    fcntl.fcntl(runner.stdout.fileno(), fcntl.F_SETPIPE_SZ, 4096)
    runner.stdout.readline()
    runner.stdout.close()
    assert runner.wait(timeout=60) == 0
    assert b"Traceback" not in runner.stderr.read()


# -- the report as a user meets it: drivers that get one thing wrong -------------------

def driver(tmp_path, transform):
    """The reference behind the protocol, its answers' words passed through `transform`."""
    script = tmp_path / "driver.py"
    script.write_text(runner_vectors.driver_script(transform))
    return [PY, str(script)]


printed_with = runner_vectors.printed_with


def report_of(vector_dir, tmp_path, precision, transform, *options):
    status, out, err = run_cli("run", "--precision", precision, "--vectors", str(vector_dir), *options,
                               "--", *driver(tmp_path, transform))
    assert "Traceback" not in out + err, out + err
    return status, out


def after_table(out):
    """The report's lines after the table of families (and its footnotes)."""
    lines = out.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("('worst pass'"))
    footnotes = ("acceptable answers", "('ulps max", " over the ")
    return [l for l in lines[start + 1:] if l.strip() and not l.startswith(footnotes)]


@pytest.mark.parametrize("precision, fmt, carried", [("binary32", "%g", 6), ("binary64", "%.9g", 9)])
def test_too_few_digits_is_said_first_and_once(vector_dir, tmp_path, precision, fmt, carried):
    status, out = report_of(vector_dir, tmp_path, precision, printed_with(fmt))
    needed = {"binary32": 9, "binary64": 17}[precision]
    assert status == 1
    first = after_table(out)[0]
    assert first == (f"Digits: your answers carry {carried} significant digits; {precision} needs "
                     f"{needed}: print with %.{needed}g or %a"), out
    assert out.count("significant digits;") == 1
    chord = out[out.index("sphere/chord: 5 failed"):]
    assert chord.splitlines()[1].startswith("  hint [5 of 5]: answers printed with too few significant digits")
    assert f"(within the rounding of {carried} printed digits)" in chord
    hints = [line for line in out.splitlines() if line.startswith(("  hint", "        "))]
    assert not [h for h in hints if "b² − 4ac" in h or "decision 1" in h]   # no blame on formulas or ties


def test_enough_digits_say_nothing_about_digits(vector_dir, tmp_path):
    status, out = report_of(vector_dir, tmp_path, "binary64", printed_with("%.17g"))
    assert status == 0 and "Digits:" not in out


def test_an_infinity_is_an_overflow_not_a_missing_normalization(vector_dir, tmp_path):
    status, out = report_of(vector_dir, tmp_path, "binary64", """
        def transform(case, words):
            return [words[0], 'inf'] if words[0] == 'plane/binary64-range/0000' else words
        """)
    block = out[out.index("plane/binary64-range: 1 failed"):].splitlines()
    assert block[1].startswith("  hint [1 of 1]: an infinity (or a number at the edge of the range)")
    assert "  plane/binary64-range/0000: t = inf outside [9.99999999999, 10.00000000001]: overflow " \
           "(the exact value is 10, finite)" in block
    assert "not normalized" not in out


def test_an_underflow_to_zero_is_a_range_problem_not_a_cancellation(suite):
    from conformance.runner import hints
    verdict = one(suite, "sphere/binary64-range/0001", "0 -1 -1")      # D·D = 0: no real roots
    assert "out-of-range" in verdict.tags and "discriminant-cancels" not in verdict.tags
    assert [h.key for h, _ in hints.for_family("sphere/binary64-range", [verdict])] == ["tag:out-of-range"]


NORMALS = {
    # what the driver does to the scene's normal: (case, transform of the normal, reason, hint)
    "flipped": ("scene/basic/0000", "[-n for n in normal]",
                "normal (-0, -0, 1) is flipped: the exact normal is (0, 0, -1)", "the normal is flipped"),
    "toward the ray": ("scene/plane-normal/0000", "[-n for n in normal]",
                       "normal (-0, -0, -1) is flipped: the exact normal is (0, 0, 1)", "the normal is flipped"),
    "as given": ("scene/plane-normal/0000", "[0, 0, 2]", "normal (0, 0, 2) is not unit: |n| = 2",
                 "the normal is not unit length"),
    "X - C": ("scene/basic/0000", "[0, 0, -1.5]", "normal (0, 0, -1.5) is not unit: |n| = 1.5",
              "the normal is not unit length"),
    "off": ("scene/basic/0000", "[math.sin(1e-3), 0, -math.cos(1e-3)]",
            "is off by 0.001 rad from the exact normal (0, 0, -1)",
            "the normal's direction is off"),
}


@pytest.mark.parametrize("name", sorted(NORMALS))
def test_a_wrong_normal_says_what_is_wrong(vector_dir, tmp_path, name):
    case_id, change, reason, hint = NORMALS[name]
    status, out = report_of(vector_dir, tmp_path, "binary64", f"""
        def transform(case, words):
            if words[0] != {case_id!r}:
                return words
            normal = [float(w) for w in words[3:]]
            return words[:3] + [repr(float(n)) for n in {change}]
        """)
    assert status == 1
    group = case_id.rsplit("/", 1)[0]
    block = out[out.index(f"{group}: 1 failed"):].splitlines()
    assert block[1].startswith(f"  hint [1 of 1]: {hint}"), block
    assert any(reason in line for line in block), (reason, block)


def test_a_tie_hint_only_for_a_tie(vector_dir, tmp_path):
    status, out = report_of(vector_dir, tmp_path, "binary64", """
        def transform(case, words):
            return {'scene/ties/0000': [words[0], '1', '5'],
                    'scene/miss-first/0000': [words[0], '0', '4']}.get(words[0], words)
        """)
    ties = out[out.index("scene/ties: 1 failed"):].splitlines()
    assert ties[1].startswith("  hint [1 of 1]: the right t from the wrong object of a tie")
    miss = out[out.index("scene/miss-first: 1 failed"):].splitlines()
    assert "tie" not in miss[1] and "  scene/miss-first/0000: object 0 at t = 4, expected object 1" in miss


def test_hints_are_ordered_by_how_many_failures_they_explain(suite):
    from conformance.runner import hints
    chords = sorted(c for c in suite.cases if c.startswith("sphere/chord/"))
    t = {c: suite.cases[c].expected["t"] for c in chords}
    verdicts = [one(suite, c, f"2 {t[c][1]!r} {t[c][0]!r}") for c in chords[:2]]       # t1 > t2
    verdicts += [one(suite, c, f"2 -1 {t[c][1]!r}") for c in chords[2:]]              # a negative t
    assert [(h.key, n) for h, n in hints.for_family("sphere/chord", verdicts)] == [
        ("tag:negative-t", 3), ("tag:t-order", 2)]


def test_a_family_hint_explaining_more_failures_comes_first(suite):
    """The family's hint is sorted in with the tags' by how many failures it explains."""
    from conformance.runner import hints
    from conformance.runner.grading import Verdict
    case = suite.cases["sphere/far-sphere/0000"]
    verdicts = [Verdict(case, FAIL, tags={"negative-t"})] + [Verdict(case, FAIL) for _ in range(2)]
    assert [(h.key, n) for h, n in hints.for_family("sphere/far-sphere", verdicts)] == [
        ("family:sphere/far-sphere", 2), ("tag:negative-t", 1)]
    verdicts = [Verdict(case, FAIL, tags={"negative-t"}) for _ in range(2)] + [Verdict(case, FAIL)]
    assert [(h.key, n) for h, n in hints.for_family("sphere/far-sphere", verdicts)] == [
        ("tag:negative-t", 2), ("family:sphere/far-sphere", 1)]


def test_numbers_are_printed_with_the_digits_of_their_precision(suite):
    import math
    case = suite.cases["sphere/chord/0000"]
    for precision in ("binary64", "binary32"):
        hi = case.results[precision][0]["t"][0][1]
        verdict = one(suite, case.id, f"2 {math.nextafter(hi, 9)!r} {case.expected['t'][1]!r}", precision)
        x, lo, top = re.match(r"t1 = (\S+) outside \[(\S+), (\S+)\]", verdict.reason).groups()
        assert len({x, lo, top}) == 3, verdict.reason        # different numbers print apart
        assert float(x) == math.nextafter(hi, 9) and float(top) == hi


def test_the_reason_and_the_expected_line_name_the_same_outcome(vector_dir, tmp_path):
    """At binary32 the close roots of sphere/merged/0000 are one intersection: the valid outcome is
    count 1, whatever the exact count; both lines say 1."""
    status, out = report_of(vector_dir, tmp_path, "binary32", """
        def transform(case, words):
            return [words[0], '0', '-1', '-1'] if words[0] == 'sphere/merged/0000' else words
        """)
    block = out[out.index("sphere/merged: 1 failed"):].splitlines()
    reason = next(l for l in block if l.startswith("  sphere/merged/0000:"))
    expected = next(l for l in block if l.strip().startswith("expected:"))
    assert reason.endswith("count 0 (no t), expected 1")
    assert expected.strip().startswith("expected: count 1, t ∈ [") and "(the exact answer: count 2," in expected


def test_scene_inputs_are_printed_whole_and_kept_in_the_json(vector_dir, tmp_path):
    report = tmp_path / "r.json"
    status, out = report_of(vector_dir, tmp_path, "binary64", """
        def transform(case, words):
            return [words[0], '1', '4'] if words[0] == 'scene/basic/0000' else words
        """, "--json", str(report))
    block = out[out.index("scene/basic: 1 failed"):].splitlines()
    start = next(i for i, l in enumerate(block) if l.strip().startswith("input:"))
    assert block[start].strip() == "input:    ray origin=(0, 0, 0) direction=(0, 0, 1) normalize=true"
    assert block[start + 1].strip() == "object 0: sphere center=(0, 0, 5) radius=1"
    assert block[start + 2].strip() == "object 1: plane normal=(0, 0, 1) distance=-10"
    assert "…" not in out and "..." not in "\n".join(block[:start + 4])
    failure, = json.loads(report.read_text())["failures"]
    assert failure["input"]["scene"]["objects"][1] == {"plane": {"normal": [0.0, 0.0, 1.0], "distance": -10.0}}
    assert failure["line"].startswith("scene scene/basic/0000 1 ")


def test_normal_at_answers_are_graded_like_point_at(suite):
    """normal_at's answer 'ID NX NY NZ', or 'ID error' at a sphere's center (hand-made cases)."""
    cases = {case["id"]: vectors.Case.from_document(case, "normal_at", runner_vectors.MODEL)
             for case, _ in runner_vectors.normal_cases()}

    def graded(case_id, text):
        answer = answers.read(f"{case_id} {text}", {case_id: "normal_at"}).by_id[case_id]
        return grade(cases[case_id], answer, "binary64")

    assert graded("normal_at/sphere/0000", "0.6 0.8 0").status == PASS
    assert graded("normal_at/plane/0000", "0 0.6 0.8").status == PASS
    assert graded("normal_at/center/0000", "error").status == PASS
    flipped = graded("normal_at/sphere/0000", "-0.6 -0.8 0")
    assert flipped.status == FAIL and "point-normal-flipped" in flipped.tags and "is flipped" in flipped.reason
    as_given = graded("normal_at/plane/0000", "0 3 4")          # N, not N/|N|
    assert as_given.status == FAIL and as_given.reason == "normal (0, 3, 4) is not unit: |n| = 5"
    assert graded("normal_at/sphere/0000", "3 4 0").reason == "normal (3, 4, 0) is not unit: |n| = 5"
    assert graded("normal_at/center/0000", "0 0 1").tags == {"accepted-bad-input"}
    assert answers.parse("normal_at", ["0.6", "0.8"], 1, "x 0.6 0.8").problem.startswith("2 fields after the id")


def test_an_acceptable_object_with_a_wrong_normal_is_a_normal_failure_not_a_tie(suite):
    """A near tie lists the other object as acceptable; answering it with its normal flipped is
    explained by the normal, against that outcome's intervals."""
    import copy
    case = copy.deepcopy(suite.cases["scene/ties/0000"])
    case.flags = ["near-tie"]
    case.results["binary64"].append({"result": "acceptable", "index": 1, "flags": ["near-tie"],
                                     "t": runner_vectors.interval(5, "binary64"),
                                     "normal": [runner_vectors.interval(n, "binary64") for n in (0, 0, -1)]})
    answer = answers.read(f"{case.id} 1 5 0 0 1", {case.id: "scene"}).by_id[case.id]
    verdict = grade(case, answer, "binary64")
    assert verdict.status == FAIL and "normal-flipped" in verdict.tags and "tie" not in verdict.tags
    assert verdict.reason == ("object 1 (near-tie): normal (0, 0, 1) is flipped: its normal (the middle "
                              "of its intervals) is (0, 0, -1)")
    answer = answers.read(f"{case.id} 1 5 0 0 -1", {case.id: "scene"}).by_id[case.id]
    assert grade(case, answer, "binary64").status == ACCEPTABLE


def test_a_normal_not_of_unit_length_fails_however_wide_its_intervals(committed_suite):
    """The intervals are clipped to [-1 - K u, 1 + K u] and the length is graded on its own:
    | |n| - 1 | <= K u."""
    real = committed_suite

    def graded(case_id, normal, precision, prefix="", case=None):
        case = case or real.cases[case_id]
        text = " ".join(repr(x) for x in normal)
        answer = answers.read(f"{case_id} {prefix}{text}", {case_id: case.operation}).by_id[case_id]
        return grade(case, answer, precision)

    # No committed normal_at case has every interval the whole clip any more (its tolerance
    # is that of normalizing an exact X - C, spec/13): widen one's to it here.
    n = real.cases["normal_at/off-surface/0003"].expected["normal"]
    edge = 1 + K * BINARY32.u
    wide = copy.deepcopy(real.cases["normal_at/off-surface/0003"])
    wide.results["binary32"][0]["normal"] = [[-edge, edge] for _ in range(3)]
    assert graded("normal_at/off-surface/0003", n, "binary32", case=wide).status == PASS
    doubled = graded("normal_at/off-surface/0003", [2 * x for x in n], "binary32", case=wide)
    assert doubled.status == FAIL and "not unit: |n| = 2" in doubled.reason
    assert "point-normal-not-unit" in doubled.tags
    for case_id in ("normal_at/pythagorean/0002", "normal_at/pythagorean/0011", "normal_at/off-surface/0002"):
        n = real.cases[case_id].expected["normal"]
        for k in (0.5, 2):
            assert graded(case_id, [k * x for x in n], "binary32").status == FAIL, (case_id, k)
    for case_id in ("scene/far-room/0038", "scene/far-room/0053"):
        case = real.cases[case_id]
        hit = f"{case.expected['index']} {case.expected['t']!r} "
        assert graded(case_id, case.expected["normal"], "binary32", hit).status == PASS
        for k in (0.9, 1.1):
            verdict = graded(case_id, [k * x for x in case.expected["normal"]], "binary32", hit)
            assert verdict.status == FAIL and "not unit: |n| = " in verdict.reason, (case_id, k)


def test_a_suite_is_graded_with_the_k_of_its_own_header(tmp_path):
    """The constants of the grade are the graded files' own: a normal 100 u longer than unit
    fails under the fixture's K = 8 and passes when the header says K = 1000 (a pinned suite
    of another K is graded with it); a header without K is bad vectors, said with its file."""
    directory = runner_vectors.write(tmp_path / "v")
    normal = [repr(x * (1 + 100 * BINARY32.u)) for x in (0.6, 0.8, 0.0)]
    text = "normal_at/sphere/0000 " + " ".join(normal) + "\n"

    def verdict():
        suite = vectors.load(directory)
        case = suite.cases["normal_at/sphere/0000"]
        return session.grade_text(suite, [case], "binary32", text, "test").verdicts[0]

    assert runner_vectors.MODEL["K"] * BINARY32.u < 100 * BINARY32.u
    eight = verdict()
    assert eight.status == FAIL and "point-normal-not-unit" in eight.tags, eight.reason
    path = directory / "normal_at.json"
    document = json.loads(path.read_text())
    document["tolerance_model"] = {**runner_vectors.MODEL, "K": 1000}
    path.write_text(json.dumps(document))
    assert verdict().status == PASS
    del document["tolerance_model"]["K"]
    path.write_text(json.dumps(document))
    with pytest.raises(vectors.VectorError, match=r"normal_at.json: its header's tolerance_model has no K"):
        vectors.load(directory)


# -- the strict grade (--max-ulps) and the errors in ulps --------------------------------

def test_every_flag_is_either_uncertain_or_certain_for_the_strict_grade():
    """Each Flag record says whether it makes the outcome uncertain (a required field: a new
    flag must say it), and the committed vectors agree: every acceptable outcome carries an
    uncertain flag (another outcome is right only where the outcome is uncertain), and every
    uncertain flag allows some acceptable outcome."""
    from conformance.flags import CERTAIN, FLAGS, UNCERTAIN, Flag
    assert all(isinstance(flag.uncertain, bool) for flag in FLAGS.values())
    assert "uncertain" in Flag._fields and "uncertain" not in Flag._field_defaults
    assert not UNCERTAIN & CERTAIN
    assert UNCERTAIN | CERTAIN == set(FLAGS)
    if not COMMITTED:
        pytest.skip("the generated vectors are not committed yet")
    allowing = set()
    for case in vectors.load().cases.values():
        for outcomes in case.results.values():
            for outcome in outcomes[1:]:
                assert set(outcome.get("flags", [])) & UNCERTAIN, (case.id, outcome)
                allowing |= set(outcome.get("flags", [])) & UNCERTAIN
    assert allowing == UNCERTAIN


def test_errors_are_in_ulps_of_the_exact_value_rounded_to_the_precision():
    from conformance.runner.ulps import error
    assert error(3 + 2.0 ** -22, 3.0, "binary32") == 1          # one binary32 number up
    assert error(3 + 2.0 ** -51, 3.0, "binary64") == 1
    assert error(1 - 2.0 ** -24, 1.0, "binary32") == 0.5        # below a power of two: its ulp is above
    assert error(2.0 ** -149, 0.0, "binary32") == 1             # 0: the smallest subnormal
    assert error(-5e-324, 0.0, "binary64") == 1
    assert error(float("inf"), 1.0, "binary32") == float("inf")
    assert error(float("nan"), 1.0, "binary64") == float("inf")
    assert error(1.0, 2.0 ** 128, "binary32") is None           # past binary32: not measured
    # exactly, not in floating point: 1/3 rounded to binary64 against a binary32 answer
    from fractions import Fraction
    third, x = 1 / 3, float.fromhex("0x1.555556p-2")
    assert error(x, third, "binary32") == float(abs(Fraction(x) - Fraction(third)) / Fraction(2.0 ** -25))


def test_at_binary32_the_error_is_that_of_the_float_a_9_digit_decimal_names():
    """%.9g names a binary32 number uniquely; the decimal itself can be a tenth of an ulp from it,
    which the strict grade must not count (spec/11, 'A strict grade')."""
    import random
    from conformance.precision import to_binary32
    from conformance.runner.ulps import error
    rand = random.Random(9)
    apart = 0
    for _ in range(2000):
        exact = rand.uniform(0.5, 1000.0)
        x = to_binary32(exact)                  # correctly rounded: within half an ulp
        decimal = float(f"{x:.9g}")
        apart += decimal != x
        assert error(decimal, exact, "binary32") == error(x, exact, "binary32") <= 0.5
    assert apart > 1000                         # the decimals are mostly not the floats themselves
    assert error(3.4028236e38, 3e38, "binary32") == float("inf")   # past the largest binary32


def test_the_summary_is_max_p99_and_median_by_nearest_rank():
    from conformance.runner.ulps import compact, summary
    assert summary([]) == {"answers": 0, "max": None, "p99": None, "median": None}
    assert summary([3, 0, 4, 1, 2]) == {"answers": 5, "max": 4, "p99": 4, "median": 2}
    errors = list(range(1, 201))                    # 1 .. 200: 99 % are within 198
    assert summary(errors) == {"answers": 200, "max": 200, "p99": 198, "median": 100}
    assert [compact(x) for x in (None, 0, 0.0069, 0.495, 4.3, 125, 1023, 6.1e5, float("inf"))] == [
        "-", "0", "6.9e-3", "0.495", "4.3", "125", "1.0e3", "6.1e5", "inf"]


def strict(suite, case_id, text, precision, max_ulps):
    case = suite.cases[case_id]
    answer = answers.read(f"{case_id} {text}", {case_id: case.operation}).by_id[case_id]
    return grade(case, answer, precision, max_ulps)


def test_the_strict_grade_fails_unflagged_answers_past_the_bound_and_nothing_else(suite):
    up32, up64 = repr(3 + 2.0 ** -22), repr(3 + 2.0 ** -51)
    for precision, up in (("binary32", up32), ("binary64", up64)):
        assert strict(suite, "sphere/lab-example/0000", f"2 1 {up}", precision, None).status == PASS
        verdict = strict(suite, "sphere/lab-example/0000", f"2 1 {up}", precision, 0.5)
        assert verdict.status == FAIL and verdict.tags == {"ulps"} and verdict.ulps == 1
        assert verdict.reason.startswith(f"t2 = {'3.00000024' if precision == 'binary32' else up} is 1 ulp "
                                         "from the exact 3, more than --max-ulps 0.5")
        assert strict(suite, "sphere/lab-example/0000", f"2 1 {up}", precision, 1).status == PASS
    # a flagged case (near-tangent, on its acceptable outcomes) is left to the tolerance
    tangent = strict(suite, "sphere/tangent/0000", f"1 {5 + 2.0 ** -20!r} -1", "binary32", 0)
    assert tangent.status == PASS and tangent.ulps == 2 and not tangent.unflagged
    # a count other than the exact one is not measured (the merged roots at binary32: count 1)
    merged = strict(suite, "sphere/merged/0000", "1 5 -1", "binary32", 0)
    assert merged.status == PASS and merged.ulps is None
    # point_at and normal_at per coordinate; an exact 0 has the smallest subnormal for its ulp
    point = strict(suite, "point_at/basic/0000", f"1 {5 + 2.0 ** -21!r} 7", "binary32", 0.5)
    assert point.status == FAIL and point.ulps == 1 and point.reason.startswith("y = 5.00000048 is 1 ulp")
    cases = {c["id"]: vectors.Case.from_document(c, "normal_at", runner_vectors.MODEL)
             for c, _ in runner_vectors.normal_cases()}
    case = cases["normal_at/sphere/0000"]
    answer = answers.read(f"{case.id} 0.6 0.8 5e-324", {case.id: "normal_at"}).by_id[case.id]
    assert grade(case, answer, "binary64", 0.5).ulps == 1
    # a scene's t, not its optional normal; an error answer is not measured
    assert strict(suite, "scene/basic/0000", "0 4 1e-300 0 -1", "binary64", 0).status == PASS
    assert strict(suite, "errors/radius/0000", "error", "binary64", 0).ulps is None


def test_max_ulps_fails_an_answer_one_ulp_off_that_the_tolerance_passes(vector_dir, tmp_path):
    for precision in ("binary32", "binary64"):
        moved = runner_vectors.off_by_ulps(precision, {"sphere/lab-example/0000": {3: 1}})
        family = ("--family", "sphere/lab-example", "--family", "sphere/tangent")
        status, out = report_of(vector_dir, tmp_path, precision, moved, *family)
        others = len(vectors.load(vector_dir).select(precision)) - 2     # a narrowed run passes no suite
        assert status == 0 and out.splitlines()[-1] == (
            f"PASS on the selected cases: 2 passed, 0 acceptable, 0 failed; {others} cases of the suite "
            f"not graded ({others} of other families (--family sphere/lab-example --family sphere/tangent)).")
        status, out = report_of(vector_dir, tmp_path, precision, moved, *family, "--max-ulps", "0.5")
        assert status == 1, out
        assert out.splitlines()[0].startswith(f"scenery conformance at {precision}, --max-ulps 0.5: 2 cases")
        assert "is 1 ulp from the exact 3, more than --max-ulps 0.5 (within the tolerance" in out
        assert "hint [1 of 1]: within the tolerance but more ulps from the exact value" in out
        assert out.splitlines()[-1] == ("FAIL: 1 passed, 0 acceptable, 1 failed (1 of them within the "
                                        "tolerance, by --max-ulps 0.5) in 1 families (sphere/lab-example).")
        assert report_of(vector_dir, tmp_path, precision, moved, *family, "--max-ulps", "1")[0] == 0


def test_the_ulp_statistics_are_right_on_a_known_input(vector_dir, tmp_path):
    """The five chord cases answered with the exact t1 and the exact t2 moved 0, 1, 2, 3 and 4
    binary64 numbers up: the family's errors are 0..4 ulps, so max 4, p99 4, median 2."""
    chords = {c["id"]: c["expected"]["t"] for c, _ in runner_vectors.build()["sphere"]
              if c["id"].startswith("sphere/chord/")}
    table = {}
    for k, (case_id, (t1, t2)) in enumerate(sorted(chords.items())):
        for _ in range(k):
            t2 = math.nextafter(t2, math.inf)
        table[case_id] = ["2", repr(t1), repr(t2)]
    report = tmp_path / "r.json"
    status, out = report_of(vector_dir, tmp_path, "binary64", runner_vectors.answering(table),
                            "--family", "sphere/chord", "--json", str(report))
    assert status == 0, out
    row = next(l for l in out.splitlines() if l.startswith("sphere/chord "))
    assert row.split()[-3:] == ["4", "4", "2"], row
    assert "ulps max    p99 median" in out.splitlines()[2]
    data = json.loads(report.read_text())
    expected = {"answers": 5, "max": 4.0, "p99": 4.0, "median": 2.0}
    assert data["families"]["sphere/chord"]["ulps"] == expected
    assert data["families"]["sphere/chord"]["ulps_unflagged"] == expected
    assert data["ulps"] == expected and data["max_ulps"] is None
    # the same answers under --max-ulps 2.5: the two past it fail, and the JSON says why
    status, out = report_of(vector_dir, tmp_path, "binary64", runner_vectors.answering(table),
                            "--family", "sphere/chord", "--max-ulps", "2.5", "--json", str(report))
    data = json.loads(report.read_text())
    assert status == 1 and data["max_ulps"] == 2.5
    assert sorted((f["id"], f["ulps"], f["tags"]) for f in data["failures"]) == [
        ("sphere/chord/0003", 3.0, ["ulps"]), ("sphere/chord/0004", 4.0, ["ulps"])]
    assert data["families"]["sphere/chord"]["failed_max_ulps"] == 2


def test_the_report_without_max_ulps_grades_as_before(vector_dir, tmp_path):
    """The errors in ulps are shown, never graded, unless --max-ulps is given: the reference at
    binary64 passes every fixture case, the ulps column beside the counts."""
    status, out = report_of(vector_dir, tmp_path, "binary64", "def transform(case, words):\n    return words")
    assert status == 0 and out.splitlines()[-1] == "PASS: 33 passed, 0 acceptable, 0 failed."
    assert "--max-ulps" not in out.splitlines()[0]
    errors_row = next(l for l in out.splitlines() if l.startswith("errors/radius "))
    assert errors_row.split()[-3:] == ["-", "-", "-"]       # nothing measured in an error case


@pytest.mark.parametrize("value", ["-1", "-0.5", "nan", "NaN", "abc", ""])
@pytest.mark.parametrize("command", ["run", "grade"])
def test_a_bad_max_ulps_is_a_usage_error_naming_the_option(vector_dir, tmp_path, command, value):
    tail = ["--", "true"] if command == "run" else [str(tmp_path / "answers.txt")]
    (tmp_path / "answers.txt").write_text("")
    status, out, err = run_cli(command, "--precision", "binary64", "--vectors", str(vector_dir),
                               f"--max-ulps={value}", *tail)
    assert status == 2 and "--max-ulps" in err and "Traceback" not in err, err


def test_errors_past_binary64s_range_of_counts_are_infinite_and_every_path_is_exact():
    import random
    from fractions import Fraction
    from conformance.precision import to_binary32
    from conformance.runner.ulps import error, ulp_of
    assert error(1.0, 0.0, "binary64") == float("inf")        # 2^1074 ulps of 0: more than binary64 holds
    rng = random.Random(5)
    for _ in range(2000):
        e = rng.uniform(-4, 4) * 2.0 ** rng.randint(-60, 60)
        x = e * (1 + rng.uniform(-1e-6, 1e-6)) if rng.random() < 0.8 else rng.uniform(-1, 1)
        for precision in ("binary32", "binary64"):
            named = to_binary32(x) if precision == "binary32" else x    # the number the answer names
            exact = float(abs(Fraction(named) - Fraction(e)) / Fraction(ulp_of(e, precision)))
            assert error(x, e, precision) == exact


@pytest.mark.parametrize("option", ["--json", "--save-answers"])
def test_an_output_file_that_cannot_be_written_is_a_usage_error_before_anything_runs(vector_dir, tmp_path,
                                                                                        option):
    marker = tmp_path / "ran"
    command = [PY, "-c", f"open({str(marker)!r}, 'w')"]
    for target in (tmp_path / "no-such-dir" / "out.json", tmp_path):
        status, out, err = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir),
                                   option, str(target), "--", *command)
        assert status == 2 and option in err and "Traceback" not in err, err
    assert not marker.exists() and not (tmp_path / "no-such-dir").exists()


def test_the_json_report_is_readable_by_all(vector_dir, tmp_path):
    run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir), "--json", str(tmp_path / "r.json"),
            "--", *REFERENCE)
    assert (tmp_path / "r.json").stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize("before", ["", "threading.Thread(target=time.sleep, args=(60,), daemon=True).start()"],
                         ids=["alone", "beside-another-thread"])
def test_a_ctrl_c_while_the_runner_starts_its_threads_waits_until_all_run(before):
    """A KeyboardInterrupt inside Thread.start leaves the thread neither surely started nor
    surely not (CI once met a second start of one, whose bootstrap printed a traceback):
    ctrl_c_held holds a Ctrl-C back until every thread runs, and then raises it, also where
    another thread is there to take the signal (numpy's, in `run --soak --bulk`).  Here the
    first thread sends the process a SIGINT as soon as it runs, while the others are being
    started."""
    script = textwrap.dedent(f"""
        import os, signal, threading, time
        from conformance.runner.process import ctrl_c_held
        signal.signal(signal.SIGINT, signal.default_int_handler)   # not the SIG_IGN that a
        {before}                                                  # shell's background job gets
        def first():
            os.kill(os.getpid(), signal.SIGINT)
        def later():
            time.sleep(0.01)
        threads = [threading.Thread(target=first, daemon=True)]
        threads += [threading.Thread(target=later, daemon=True) for _ in range(31)]
        try:
            with ctrl_c_held():
                for thread in threads:
                    thread.start()
            time.sleep(5)
            print("no interrupt")
        except KeyboardInterrupt:
            print("interrupted with", sum(t.ident is not None for t in threads), "started")
    """)
    done = subprocess.run([PY, "-c", script], capture_output=True, text=True, timeout=60,
                          cwd=runner_vectors.ROOT)
    assert done.stdout.strip() == "interrupted with 32 started" and done.stderr == "", done


def test_a_ctrl_c_as_the_command_starts_still_takes_it_down():
    """A Ctrl-C that lands as subprocess.Popen returns, before the runner has listed the
    command for killing, must not leave it running on in its own session: here the SIGINT is
    sent from inside Popen, just after the command has started."""
    script = textwrap.dedent("""
        import os, signal, subprocess, sys
        from conformance.runner import process
        signal.signal(signal.SIGINT, signal.default_int_handler)
        started = []
        class Interrupted(subprocess.Popen):
            def __init__(self, *args, **kwargs):
                super().__init__(*args, **kwargs)
                started.append(self)
                os.kill(os.getpid(), signal.SIGINT)
        subprocess.Popen = Interrupted
        try:
            process.run([sys.executable, "-c", "import time; time.sleep(60)"], [],
                        lambda number, line: None, timeout=60, output_cap=1 << 20)
            print("no interrupt")
        except KeyboardInterrupt:
            command = started[0]
            try:
                print("interrupted; the command ended by", command.wait(timeout=10))
            except subprocess.TimeoutExpired:
                command.kill()
                print("interrupted; the command was still running")
    """)
    done = subprocess.run([PY, "-c", script], capture_output=True, text=True, timeout=60,
                          cwd=runner_vectors.ROOT)
    assert done.stdout.strip() == "interrupted; the command ended by -9" and done.stderr == "", done


@pytest.mark.parametrize("soak", [[], ["--soak", "100000"]], ids=["run", "soak"])
def test_ctrl_c_stops_the_command_under_test_and_says_so(vector_dir, tmp_path, soak):
    """The command runs in a session of its own, so a terminal's Ctrl-C reaches the runner alone:
    the runner must take the command down with it, and end without a traceback."""
    import signal
    import time
    pid_file = tmp_path / "pid"
    sleeper = [PY, "-c", f"import os, time; open({str(pid_file)!r}, 'w').write(str(os.getpid())); time.sleep(60)"]
    vectors_args = [] if soak else ["--vectors", str(vector_dir)]
    runner = subprocess.Popen([PY, "-m", "conformance", "run", "--precision", "binary64", *vectors_args, *soak,
                               "--", *sleeper], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for _ in range(200):
        if pid_file.exists() and pid_file.read_text():
            break
        time.sleep(0.05)
    runner.send_signal(signal.SIGINT)
    out, err = runner.communicate(timeout=30)
    assert runner.returncode == 130 and "interrupted" in err and "Traceback" not in err, err
    with pytest.raises(ProcessLookupError):
        for _ in range(100):            # the sleeper is gone (give the kill a moment to land)
            os.kill(int(pid_file.read_text()), 0)
            time.sleep(0.05)


def test_the_numbers_the_spec_gives_of_the_session_are_the_codes():
    """spec/11 and spec/09 state the bounded report's constants in words: each is the code's."""
    from pathlib import Path
    from conformance.runner import session, ulps
    root = Path(__file__).resolve().parent.parent
    guide = " ".join((root / "spec" / "11-checking-an-implementation.md").read_text().split())
    schema = " ".join((root / "spec" / "09-conformance.md").read_text().split())
    assert f"at most {ulps.EXACT_UP_TO:,} answers measured" in guide
    assert f"log-spaced bins, {ulps.BINS_PER_OCTAVE} to a power of two" in guide
    assert f"at most {100 * (2 ** (1 / ulps.BINS_PER_OCTAVE) - 1):.1f} % above it" in guide
    assert f"more than {session.WINDOW} cases after it was sent" in guide
    assert f"the worst {session.KEPT} of each family for a soak" in guide
    assert f"`ulps_exact_up_to` ({ulps.EXACT_UP_TO}:" in schema
    from conformance.runner.report import REPORT_FORMAT
    assert f"its version, {REPORT_FORMAT} here" in schema
    assert f"a soak's {session.KEPT})" in schema


def test_the_runner_tests_no_operation_name_and_no_answer_kind():
    """What differs by operation is in its record (conformance/operations.py): the runner's
    modules dispatch through it and never compare an operation's name or an answer's kind."""
    from pathlib import Path
    from conformance.operations import OPERATIONS
    names = "|".join(sorted(OPERATIONS))
    kinds = "|".join(sorted({op.kind for op in OPERATIONS.values()} | {"error", "malformed"}))
    test = re.compile(rf"""(\.kind|\boperation|\bkind|\.file)\s*(==|!=|\bin\b)\s*\(?\s*["'](?:{names}|{kinds})["']"""
                      rf"""|["'](?:{names}|{kinds})["']\s*(==|!=)""")
    runner = Path(__file__).resolve().parent.parent / "conformance" / "runner"
    found = [f"{path.name}:{n}: {line.strip()}" for path in sorted(runner.glob("*.py"))
             for n, line in enumerate(path.read_text().splitlines(), 1) if test.search(line)]
    assert not found, found
    # the pattern catches what it is for
    assert test.search('if answer.kind == "hits":') and test.search('case.operation == "plane"')


def test_past_its_exact_limit_a_spread_bins_and_stays_within_its_stated_bound():
    """A soak's spread of errors in ulps holds EXACT_UP_TO errors one by one, then bins them:
    the maximum stays exact, p99 and median are never below the nearest-rank value of the
    same errors and at most 2^(1/BINS_PER_OCTAVE) above it (spec/11, 'A strict grade')."""
    import random
    from conformance.runner.ulps import BINS_PER_OCTAVE, EXACT_UP_TO, Spread, nearest_rank
    rand = random.Random(3)
    errors = [0.0] * 500 + [rand.lognormvariate(-1, 2) for _ in range(EXACT_UP_TO + 5000)] + [math.inf]
    rand.shuffle(errors)
    spread = Spread()
    for i, x in enumerate(errors, 1):
        spread.add(x)
        assert spread.exact == (i <= EXACT_UP_TO)
    ordered = sorted(errors)
    binned = spread.summary()
    assert binned["answers"] == len(errors) and binned["max"] == math.inf
    for key, share in (("p99", 0.99), ("median", 0.5)):
        true = nearest_rank(ordered, share)
        assert true <= binned[key] <= true * 2 ** (1 / BINS_PER_OCTAVE), (key, true, binned[key])
    assert Spread.of(errors[:EXACT_UP_TO]).summary()["median"] == nearest_rank(sorted(errors[:EXACT_UP_TO]), 0.5)


def test_the_report_orders_failing_families_by_their_failures(vector_dir, suite):
    """The family with the most failures is shown first, named first in the last line, and
    its hint is the one the `spec` command at the end prints; ties go by name.  Here the
    largest family (sphere/chord, refused: decision 9) comes after the others by name, and
    plane/lab's one malformed answer cites another chapter (the answer protocol)."""
    answers = reference_answers(vector_dir)
    wrong = {"sphere/chord": 5, "sphere/normalize": 2, "plane/lab": 1, "errors/t": 1}   # by hand
    for case_id in answers:
        group = case_id.rsplit("/", 1)[0]
        if group in wrong:
            answers[case_id] = {"plane/lab": "1 2", "errors/t": "0 1 0"}.get(group, "error")
    text = "\n".join(f"{k} {v}" for k, v in answers.items())
    report = session.grade_text(suite, suite.select("binary64"), "binary64", text, "test")
    assert {g: r["fail"] for g, r in report.rows().items() if r["fail"]} == wrong
    out = report.render(worst=1, prog="scenery")
    lines = out.splitlines()
    sections = [l.split(":")[0] for l in lines if re.fullmatch(r"\S+: \d+ failed.*", l)]
    assert sections == ["sphere/chord", "sphere/normalize", "errors/t", "plane/lab"]
    assert lines[-1].endswith("in 4 families (sphere/chord, sphere/normalize, errors/t, plane/lab); "
                              "1 problems with the run or its output.")
    assert lines[lines.index("sphere/chord: 5 failed") + 2] == "        see spec/08-decisions.md, decision 9"
    assert "        see spec/09-conformance.md, 'The answer protocol'" in lines
    spec_line = next(l for l in lines if l.startswith("The spec travels"))
    assert spec_line.startswith("The spec travels with the checker: scenery spec 08-decisions ")


# -- the output's encoding, and what a terminal would hide ----------------------------

def test_a_byte_order_mark_or_utf16_is_told_from_the_first_bytes():
    from conformance.runner import text
    line = "sphere/lab-example/0000 2 1 3\r\n"
    assert text.decode(line.encode()) == (line, None)
    assert text.decode(b"\xef\xbb\xbf" + line.encode()) == (line, text.UTF8_BOM_FOUND)
    for data, how in ((line.encode("utf-16"), "with a byte-order mark"),       # PowerShell's >
                      (line.encode("utf-16-le"), "little-endian"), (line.encode("utf-16-be"), "big-endian")):
        decoded, found = text.decode(data)
        assert decoded == line and "looks like UTF-16" in found and how in found
    decoded, found = text.decode(b"sphere/x \xff 1\n")      # no UTF-8: the byte kept, escaped
    assert decoded == "sphere/x \\xff 1\n" and found is None
    assert text.escape("\ufeffsphere/x\x1b[31m\x00") == "\\ufeffsphere/x\\x1b[31m\\x00"
    # fed in small blocks, the text is the same: the codec is told once enough bytes have come
    decoder, out = text.Decoder(), ""
    data = (line * 40).encode("utf-16")
    for i in range(0, len(data), 7):
        out += decoder.decode(data[i:i + 7])
    assert out + decoder.decode(b"", final=True) == line * 40 and "UTF-16" in decoder.found


@pytest.mark.parametrize("encode, found", [
    (lambda t: b"\xef\xbb\xbf" + t.encode(), "the output starts with a UTF-8 byte-order mark"),
    (lambda t: t.replace("\n", "\r\n").encode("utf-16"), "the output looks like UTF-16 with a "
                                                          "byte-order mark (PowerShell's `>` writes it)")],
    ids=["bom", "utf-16"])
def test_a_results_file_with_a_byte_order_mark_or_in_utf16_is_graded_and_said(vector_dir, tmp_path,
                                                                              encode, found):
    """Every answer is graded, the first included (its id would not match with the mark
    before it), and the output's problem says what was found: the exit status is 1."""
    text = "".join(f"{k} {v}\n" for k, v in reference_answers(vector_dir).items())
    results = tmp_path / "answers.txt"
    results.write_bytes(encode(text))
    status, out, _ = run_cli("grade", "--precision", "binary64", "--vectors", str(vector_dir), str(results))
    assert status == 1
    assert out.splitlines()[-1] == "FAIL: 33 passed, 0 acceptable, 0 failed; 1 problems with the run or its output."
    assert f"  ! {found}" in out and "answers for ids that are no case" not in out


def test_a_driver_printing_a_byte_order_mark_first_is_graded_and_a_stray_one_shown_escaped(vector_dir, tmp_path):
    good = reference_answers(vector_dir)
    first, *rest = good.items()
    command = fake(tmp_path, f"""
        import sys
        sys.stdin.read()
        out = sys.stdout.buffer
        out.write(b"\\xef\\xbb\\xbf")
        for k, v in {json.dumps(good)}.items():
            out.write(f"{{k}} {{v}}\\n".encode())
        out.write("\\ufeffsphere/nope/0000 2 1 3\\n".encode())     # a second mark, mid-output
        """)
    status, out, _ = run_cli("run", "--precision", "binary64", "--vectors", str(vector_dir), "--", *command)
    assert status == 1 and "FAIL: 33 passed, 0 acceptable, 0 failed;" in out
    assert "  ! the output starts with a UTF-8 byte-order mark" in out
    assert "1 answers for ids that are no case: line 34 '\\ufeffsphere/nope/0000 2 1 3'" in out


def test_junk_printed_in_a_loop_is_counted_not_kept(vector_dir, tmp_path):
    """A driver printing junk until the cap stops it: the runner keeps a few examples and a
    count, and its memory stays within the cap's room (16 MiB of output waiting to be read)
    of a quiet run's, not the hundreds of MB holding the junk would take."""
    def peak(command):
        runner = subprocess.Popen([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                                   str(vector_dir), "--", *command], stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True)
        out = runner.stdout.read()
        _, status, usage = os.wait4(runner.pid, 0)
        runner.returncode = os.waitstatus_to_exitcode(status)
        return out, usage.ru_maxrss << 10          # kilobytes on Linux
    quiet_out, quiet = peak(fake(tmp_path, "import sys\nsys.stdin.read()\n"))
    junk = tmp_path / "junk.py"
    junk.write_text("import sys\nline = 'junk ' * 20 + '\\n'\nwhile True:\n    sys.stdout.write(line * 1000)\n")
    out, loud = peak([PY, str(junk)])
    lines = [l for l in out.splitlines() if "lines that are no answer" in l]
    count = int(re.search(r"! (\d+) lines that are no answer", lines[0]).group(1))
    assert count > (16 << 20) // 101 - 1 and lines[0].count("'junk junk") == 3      # 3 examples
    assert loud < quiet + (48 << 20), (quiet, loud)

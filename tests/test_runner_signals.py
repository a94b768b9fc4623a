"""Signals to the runner, with real processes: SIGTERM and SIGHUP take the program under test
down with the runner; SIGINT (Ctrl-C) stops it, and the report of what was graded is printed,
--json written (marked interrupted), the exit status 130.

The program under test is a driver that answers a few cases, starts a child of its own (so
that the whole process group must go, not only the driver), says where it is, and hangs.
Every wait is bounded; no test measures time.
"""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import runner_vectors

PY = sys.executable
WAIT = 60           # seconds any one wait may take before the test gives up (never asserted)
ANSWERED = 5        # cases the hanging driver answers (rightly) before it hangs


@pytest.fixture(scope="module")
def vector_dir(tmp_path_factory):
    return runner_vectors.write(tmp_path_factory.mktemp("vectors"))


def hanging_driver(tmp_path, vector_dir, soak=False):
    """A driver that answers ANSWERED cases (the reference's answers; for a soak, 'error'),
    starts a sleeping child, writes its pid to `ready` once it has read its input, and hangs."""
    ready = tmp_path / "ready"
    script = tmp_path / "hang.py"
    script.write_text(textwrap.dedent(f"""
        import os, subprocess, sys, time
        soak = {soak!r}
        lines = []
        if soak:                        # fresh cases stream in: answer the first few as they come
            sys.stdin.readline()
            for _ in range({ANSWERED}):
                lines.append(sys.stdin.readline().split()[1] + " error")   # OPERATION ID ...
        else:                           # the cases come all at once: the reference answers a few
            text = sys.stdin.read()
            lines = subprocess.run([sys.executable, "-m", "conformance.clients.python"], input=text,
                                   capture_output=True, text=True).stdout.splitlines()[:{ANSWERED}]
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(3600)"])
        print("\\n".join(lines), flush=True)
        with open({str(ready)!r} + ".tmp", "w") as f:
            f.write(f"{{os.getpid()}} {{child.pid}}")
        os.replace({str(ready)!r} + ".tmp", {str(ready)!r})
        time.sleep(3600)
        """))
    return [PY, str(script)], ready


def start(tmp_path, vector_dir, soak=False, extra=()):
    command, ready = hanging_driver(tmp_path, vector_dir, soak)
    what = (["--soak", "1000", "--seed", "3"] if soak else ["--vectors", str(vector_dir)])
    runner = subprocess.Popen([PY, "-m", "conformance", "run", "--precision", "binary64", *what,
                               *extra, "--", *command],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env={**os.environ, "PYTHONPATH": os.getcwd()},
                              # a runner started where SIGINT is ignored (a pytest-xdist worker)
                              # would ignore it too: Python sets its handler only if it is not
                              preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + WAIT
    while not ready.exists():
        if runner.poll() is not None or time.monotonic() > deadline:
            runner.kill()
            pytest.fail(f"the driver never got ready: {runner.communicate()}")
        time.sleep(0.05)
    driver, child = map(int, ready.read_text().split())
    return runner, driver, child


def session_members(sid):
    """The live processes (not zombies) of session `sid`."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        state, session = fields[0], int(fields[3])
        if session == sid and state != "Z":
            found.append(int(entry))
    return found


def assert_gone(sid):
    """No live process of the driver's session remains (waiting, bounded, for the kernel)."""
    deadline = time.monotonic() + WAIT
    while session_members(sid) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = session_members(sid)
    for pid in left:            # leave nothing behind even when the test fails
        os.kill(pid, signal.SIGKILL)
    assert not left, f"processes of the driver's session left running: {left}"


pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="reads /proc")


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_take_the_program_under_test_down_with_the_runner(tmp_path, vector_dir, signum):
    runner, driver, child = start(tmp_path, vector_dir)
    assert session_members(driver), "the driver runs in a session of its own"
    assert child in session_members(driver)
    runner.send_signal(signum)
    runner.communicate(timeout=WAIT)
    assert runner.returncode == -signum         # the runner ends by that signal, as it would have
    assert_gone(driver)


def test_ctrl_c_in_a_run_prints_what_was_graded_writes_the_json_and_exits_130(tmp_path, vector_dir):
    report = tmp_path / "report.json"
    runner, driver, child = start(tmp_path, vector_dir, extra=["--json", str(report)])
    runner.send_signal(signal.SIGINT)
    out, err = runner.communicate(timeout=WAIT)
    assert runner.returncode == 130, (out, err)
    assert_gone(driver)
    assert "Traceback" not in err and "interrupted" in err
    assert "family" in out and "total" in out                  # the table
    assert f"INTERRUPTED: {ANSWERED} passed, 0 acceptable, 0 failed" in out.splitlines()[-1]
    assert f"interrupted (Ctrl-C) and stopped after answering {ANSWERED} of 33 cases" in out
    data = json.loads(report.read_text())
    assert data["interrupted"] is True and data["ok"] is False
    assert data["cases"] == ANSWERED and data["failed"] == 0     # the rest were not run, not failed


def test_ctrl_c_in_a_soak_keeps_the_cases_graded(tmp_path, vector_dir):
    report = tmp_path / "report.json"
    runner, driver, child = start(tmp_path, vector_dir, soak=True, extra=["--json", str(report)])
    runner.send_signal(signal.SIGINT)
    out, err = runner.communicate(timeout=WAIT)
    assert runner.returncode == 130, (out, err)
    assert_gone(driver)
    assert f"INTERRUPTED: 0 passed, 0 acceptable, {ANSWERED} failed" in out.splitlines()[-1], out + err
    data = json.loads(report.read_text())
    assert data["interrupted"] is True and data["fresh"]["cases"] == 1000
    assert data["cases"] == ANSWERED and data["failed"] == ANSWERED
    assert len(data["failures"]) == ANSWERED


def test_a_clean_run_is_not_interrupted(tmp_path, vector_dir):
    report = tmp_path / "report.json"
    done = subprocess.run([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                           str(vector_dir), "--json", str(report), "--",
                           PY, "-m", "conformance.clients.python"],
                          capture_output=True, text=True, timeout=WAIT)
    assert done.returncode == 0
    assert json.loads(report.read_text())["interrupted"] is False

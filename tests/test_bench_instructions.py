"""bench.instructions without valgrind (it is too slow for make test): the cut copies of the
one-pass case stop where they say, the counted child runs, the count is read from cachegrind's
summary line, and without valgrind the command says so."""
import shutil
import subprocess
import sys

import pytest

from bench import generator, instructions
from conformance.generator import sphere_fast

LAB = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), 1.0, True)
MISS = ((0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (2.0, 0.0, 0.0), 1.0, True)    # no real root


def test_a_cut_copy_stops_at_its_heading_and_an_uncut_one_is_the_case():
    """A cut stops every case, a hit's and a miss's, whose way skips the points' heading."""
    whole_case, names = instructions.cut_whole_case(-1)
    assert names == generator.instrumented()[1]
    for inputs in (LAB, MISS):
        assert whole_case(*inputs) == sphere_fast.whole_case(*inputs) is not None
        for j in range(len(names)):
            cut, _ = instructions.cut_whole_case(j)
            assert cut(*inputs) is None, (inputs, names[j])


def test_the_count_is_the_difference_of_two_runs_over_n(monkeypatch):
    seen = []

    cwds = []

    def run(argv, **kwargs):
        seen.append(argv)
        cwds.append(kwargs.get("cwd"))
        refs = {"10": "1,000,000", "20": "1,250,000"}[argv[-3]]
        return subprocess.CompletedProcess(argv, 0, "", f"==1== I   refs:      {refs}\n")
    monkeypatch.setattr(instructions.subprocess, "run", run)
    assert instructions.instructions("today", 10) == 25_000
    assert [a[-4:] for a in seen] == [["today", "10", "20", "-1"], ["today", "20", "20", "-1"]]
    assert all(kwargs_cwd == instructions.ROOT for kwargs_cwd in cwds)


def test_the_counted_child_runs_each_method_and_no_other():
    for method, cut in (("today", "-1"), ("before", "-1"), ("cut", "2")):
        run = subprocess.run([sys.executable, "-m", "bench.instructions", "--child", method, "3",
                              "6", cut], capture_output=True, text=True, cwd=instructions.ROOT)
        assert run.returncode == 0, run.stderr
    run = subprocess.run([sys.executable, "-m", "bench.instructions", "--child", "fast", "3", "6",
                          "-1"], capture_output=True, text=True, cwd=instructions.ROOT)
    assert run.returncode == 1 and "no method 'fast'" in run.stderr


def test_without_valgrind_it_says_so(monkeypatch, capsys):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert instructions.main([]) == 2
    assert "valgrind is not on PATH" in capsys.readouterr().err


def test_too_few_cases_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exited:
        instructions.main(["--cases", "5"])
    assert exited.value.code == 2
    assert "--cases must be 10 or more" in capsys.readouterr().err

"""bench/bulk.py, the bulk checker's speed goals: a smoke run on tiny sizes, and its goals'
verdicts (the benchmark prints them; no test asserts a speed)."""
import json

import pytest

pytest.importorskip("numpy")

from bench import bulk, goals          # noqa: E402


@pytest.mark.slow    # a benchmark run: make check-slow (make runs the benchmark itself)
def test_a_tiny_run_prints_every_goal_met_or_missed(tmp_path, capsys):
    out = tmp_path / "bulk.json"
    assert bulk.main(["--count", "3000", "--files", "500", "--lines", "300", "--memory", "3000",
                      "--json", str(out), "--build", str(tmp_path / "cpp")]) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert all(v == 0 for v in data["measured"]["failures"].values())
    bounded = [g for g in data["goals"] if g["op"]]
    assert len(bounded) == len(bulk.IN_PROCESS) + 3
    for g in bounded:
        assert f"{goals.verdict(g):7} {g['measured']}" in printed


def test_the_goals_decide_by_their_bounds():
    measured = {"in_process": {"sphere/random binary64": 2e6, "plane/random binary64": 1e5},
                "files": 3e5, "line_bulk": 19_999, "line_today": 3e3, "memory": 2 << 30,
                "memory_small": 1 << 20}
    rows = goals.bulk(measured, 10, 10, 10, 10, 1)
    assert [goals.verdict(g) for g in rows] == ["met", "missed", "met", "missed", None, "missed", None]

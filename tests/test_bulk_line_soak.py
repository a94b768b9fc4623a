"""run --soak N --bulk (conformance/bulk/line_soak.py): the line protocol with the bulk
checker's draws and grading, the runner's own report."""
import json
import subprocess

import pytest

pytest.importorskip("numpy")

from conformance.generator import fresh                                       # noqa: E402
from test_fresh import PY, ROOT, SAME, WRONG, report_from_table_on, script     # noqa: E402

FAMILIES = ["sphere/random", "sphere/grazing", "plane/random"]


def _run(tmp_path, name, args, command, precision="binary64"):
    report = tmp_path / f"{name}.json"
    done = subprocess.run([PY, "-m", "conformance", "run", *args, "--precision", precision,
                           "--json", str(report), "--", *command],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout, json.loads(report.read_text()), done.stderr


def test_the_bulk_soak_reports_as_run_does_on_the_same_cases(tmp_path):
    """The cases the bulk soak draws, named one by one with --case and graded by `run`, answered
    by the same wrong driver: the same report from the table on (hints, worst cases, the
    commands that run them again, the verdict) and the same JSON but for the title's."""
    count, seed = 30, 5
    wrong = script(tmp_path, "wrong.py", WRONG)
    ids = [fresh.bulk_id(f, seed, s) for f in FAMILIES for s in range(1, count // 3 + 1)]
    run = _run(tmp_path, "run", [a for i in ids for a in ("--case", i)], wrong)
    soak = _run(tmp_path, "soak", ["--soak", str(count), "--bulk", "--seed", str(seed)]
                + [a for f in FAMILIES for a in ("--family", f)], wrong)
    assert run[0] == soak[0] == 1, run[1] + soak[1]
    assert "      again:    " in run[1] and "sphere/random" in run[1]      # something to compare
    assert report_from_table_on(run[1]) == report_from_table_on(soak[1])
    assert {k: run[2][k] for k in SAME} == {k: soak[2][k] for k in SAME}
    assert soak[2]["fresh"]["cases"] == count and "30 bulk cases of 3 families" in soak[1]


BAD = """\
    import sys
    from conformance.clients.python.adapter import answer
    for n, line in enumerate(sys.stdin):
        reply = answer(line)
        if reply is None:
            continue
        if n == 3:
            continue                                    # one case never answered
        if n == 5:
            print(reply, flush=True)                    # one answered twice
            print("garbage", flush=True)                # a line with no id
            print("sphere/random/p5-999999 0 -1 -1", flush=True)   # a case not asked
        print(reply, flush=True)
"""


def test_the_outputs_problems_are_said_as_the_runner_says_them(tmp_path):
    bad = script(tmp_path, "bad.py", BAD)
    status, out, data, _ = _run(tmp_path, "bad", ["--soak", "20", "--bulk", "--seed", "5",
                                                  "--family", "sphere/random"], bad)
    assert status == 1
    problems = "\n".join(data["output_problems"])
    for said in ("1 cases got no answer: sphere/random/p5-3",
                 "1 cases answered more than once", "1 lines that are no answer",
                 "1 answers for cases that were not asked: sphere/random/p5-999999"):
        assert said in problems, problems
    assert data["families"]["sphere/random"]["unanswered"] == 1


def test_bad_usage_says_what_to_do(tmp_path):
    for args, said in ((["--soak", "5", "--bulk", "--family", "point_at/random"], "no bulk draw"),
                       (["--bulk"], "--bulk goes with --soak N"),
                       (["--soak", "5", "--bulk", "--operation", "sphere"], "--family")):
        done = subprocess.run([PY, "-m", "conformance", "run", *args, "--precision", "binary64",
                               "--", "true"], cwd=ROOT, capture_output=True, text=True, timeout=60)
        assert done.returncode == 2 and said in done.stderr, (args, done.stderr)


def test_unanswered_cases_are_counted_whole_across_blocks_and_old_blocks_are_drawn_again():
    """A command that answers every other case and reads all its input first: the report
    counts every unanswered case (not the examples), and the blocks whose columns were let
    go (KEPT_BLOCKS) are drawn again to grade their answers, as the first draw."""
    from conformance.bulk import line_soak
    from conformance.clients.python.adapter import answer
    source = line_soak.BulkLines(100, 5, ["sphere/random"], "binary64", block=4)
    text = "".join(source.chunks())
    assert sum(b.columns is None for b in source.pending.values()) == 25 - line_soak.KEPT_BLOCKS
    lines = [answer(line) for line in text.splitlines()[1:]]
    for number, reply in enumerate(lines[::2], 1):
        source.read_line(number, reply)
    source.read_line(99, lines[0])                      # twice more: said once
    source.read_line(100, lines[0])
    source.finish()
    report = source.state.render()
    row = report.families["sphere/random"]
    assert row.unanswered == 50 and row.passed == 50
    assert source.state.output.unanswered.count == 50
    assert source.state.output.duplicated.count == 1


def test_an_interrupted_soak_grades_what_was_answered_and_counts_no_unanswered():
    from conformance.bulk import line_soak
    from conformance.clients.python.adapter import answer
    source = line_soak.BulkLines(40, 5, ["plane/random"], "binary64", block=16)
    text = "".join(source.chunks())
    for number, line in enumerate(text.splitlines()[1:10], 1):
        source.read_line(number, answer(line))
    source.finish(interrupted=True)
    row = source.state.render().families["plane/random"]
    assert row.passed == 9 and row.unanswered == 0 and source.state.output.unanswered.count == 0


def test_bulk_soak_takes_its_own_options_from_the_command_line(tmp_path):
    """`scenery bulk soak --family ...` reaches bulk/soak.py's parser whole (argparse would
    otherwise refuse its options)."""
    done = subprocess.run([PY, "-m", "conformance", "bulk", "soak", "--family", "plane/random",
                           "--count", "50", "--seed", "3", "--kernel",
                           "bench.bulk_kernels:plane64", "--workers", "0", "--quiet"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "PASS: 50 passed" in done.stdout
    done = subprocess.run([PY, "-m", "conformance", "bulk", "soak", "--help"], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "--kernel" in done.stdout and "--scheduler" in done.stdout


def test_spec_11_says_the_block_size_the_code_uses():
    from conformance.bulk import line_soak
    text = (ROOT / "spec" / "11-checking-an-implementation.md").read_text()
    section = text.split("### The same soak at bulk speed\n", 1)[1].split("\n## ", 1)[0]
    assert f"blocks of {line_soak.BLOCK:,} as arrays" in section

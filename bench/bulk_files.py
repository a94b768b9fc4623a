"""Fresh cases through .npy files against the C++ batch client, beside the line protocol.

    python -m bench.bulk_files [--count 100000] [--seed 0] [--family sphere/random ...]
                               [--json build/bench/bulk_files.json]

For each family, the same fresh binary32 cases (serials 1 to COUNT at the seed) go
through both paths against the same classes (conformance/clients/cpp, the stable build):

* bulk files: `scenery bulk export` (the cases drawn and written as .npy columns), the
  batch client (batch.cc: reads them, answers, writes the answers directory), and
  `scenery bulk grade` (the answers read and graded) -- each phase timed on its own, in
  this process but the client's, and the rate is COUNT over their sum (and, a figure
  beside it, over their sum less the drawing: what the files themselves cost);
* line protocol: `scenery run --soak COUNT --family F` against the line driver (driver.cc),
  which draws the same serials, writes case lines, and grades each answer line.

Both paths must pass every case (a failure is printed and the run exits 1).  The goal,
bench.goals.bulk_files: at least 300,000 cases per second through the files.  Rates are
of wall time (time.perf_counter) on a machine other work shares: noisy, never asserted
by a test.  The JSON goes under build/, never to a committed path.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conformance.bulk import cli, files
from conformance.files import write_atomically

from . import goals, measure

ROOT = Path(__file__).resolve().parent.parent
CPP = ROOT / "conformance" / "clients" / "cpp"


def build_clients(build):
    """The stable build's batch client and line driver under `build`, made as
    `make check-cpp-bulk` makes them."""
    subprocess.run(["make", "-s", "-C", str(CPP), f"BUILD={build}", "batch",
                    str(build / "stable" / "driver")], check=True)
    return build / "stable" / "batch", build / "stable" / "driver"


def through_files(family, count, seed, batch, work):
    """{phase: seconds} and the report of one family's cases through the bulk files."""
    seconds = {}
    start = time.perf_counter()
    columns = cli.draw(family, seed, range(1, count + 1), "binary32")
    seconds["draw"] = time.perf_counter() - start
    start = time.perf_counter()
    files.export(columns, work / "cases")
    seconds["write"] = time.perf_counter() - start
    start = time.perf_counter()
    subprocess.run([str(batch), str(work / "cases"), str(work / "answers")], check=True)
    seconds["client"] = time.perf_counter() - start
    start = time.perf_counter()
    back = files.read(work / "cases")
    report = cli.grade(back, files.read_answers(work / "answers", back))
    seconds["grade"] = time.perf_counter() - start
    return seconds, report


def through_lines(family, count, seed, driver):
    """(seconds, exit status) of `run --soak` on the same cases against the line driver."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "conformance", "run", "--soak", str(count),
                           "--seed", str(seed), "--family", family, "--precision", "binary32",
                           "--", str(driver)], cwd=ROOT, capture_output=True, text=True)
    return time.perf_counter() - start, done


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.bulk_files", description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=100_000, metavar="N",
                        help="fresh cases of each family (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0, metavar="S")
    parser.add_argument("--family", action="append", default=[], metavar="F",
                        help="a sphere or plane family, repeatable (default: sphere/random and plane/random)")
    parser.add_argument("--json", type=Path, default=ROOT / "build" / "bench" / "bulk_files.json")
    parser.add_argument("--build", type=Path, default=ROOT / "build" / "cpp",
                        help="where the C++ client is built (default: %(default)s)")
    args = parser.parse_args(argv)
    families = args.family or ["sphere/random", "plane/random"]
    batch, driver = build_clients(args.build.resolve())
    rows, ok = [], True
    total_files = total_lines = total_draw = 0.0
    for family in families:
        with tempfile.TemporaryDirectory() as work:
            seconds, report = through_files(family, args.count, args.seed, batch, Path(work))
        line_seconds, done = through_lines(family, args.count, args.seed, driver)
        files_seconds = sum(seconds.values())
        total_files, total_lines = total_files + files_seconds, total_lines + line_seconds
        total_draw += seconds["draw"]
        rows.append({"family": family, "cases": args.count, "seconds": seconds,
                     "files_rate": args.count / files_seconds, "failed": len(report.failed),
                     "line_seconds": line_seconds, "line_rate": args.count / line_seconds,
                     "line_status": done.returncode})
        phases = ", ".join(f"{name} {measure.number(args.count / s)}/s" for name, s in seconds.items())
        print(f"{family}: {args.count} cases; files {measure.number(args.count / files_seconds)} "
              f"cases/s ({phases}), {len(report.failed)} failed; line protocol "
              f"{measure.number(args.count / line_seconds)} cases/s, exit {done.returncode}")
        if report.failed or done.returncode:
            ok = False
            print(report.render(worst=3, prog="python -m conformance") + done.stdout[-2000:])
    cases = args.count * len(families)
    result = goals.bulk_files(cases / total_files, cases / (total_files - total_draw),
                              cases / total_lines, cases)
    print(f"\ngoals ({cases} cases, one run; timings are noisy):")
    for line in goals.lines(result):
        print(line)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(args.json, json.dumps({"rows": rows, "goals": result}, indent=1) + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""The bulk checker's speed goals, measured side by side in one run (issue 20).

    python -m bench.bulk [--count 1000000] [--files 200000] [--lines 100000]
                         [--memory 10000000] [--json build/bench/bulk.json]

Each row is cases per second, wall clock, one process (the fast paths' arrays use both
cores through conformance/bulk/kernels/chunks.py):

* in process: bulk.draw of `--count` fresh cases (the fast path, the exact generator for the
  rows it cannot settle), an array kernel of the project's on their input columns (the stable
  Dr.Jit sphere kernel, the stable plane), grade.fold; a scene family has no fast path and no
  array kernel here, so its row grades the exact answers (the checker alone);
* bulk files: the same through .npy files against the C++ batch client (bench.bulk_files:
  export, client, grade), beside the line protocol of today's soak (`run --soak`) on the
  same serials against the C++ line driver;
* the line protocol at bulk speed: `run --soak N --bulk` against the C++ line driver;
* memory: the peak resident size of a child process soaking `--memory` cases in blocks
  (bulk soak in one process, shards of 65,536), beside one soaking a tenth of them: a chunked
  soak's memory does not grow with its length.

Goals (bench.goals.bulk): sphere >= 1,000,000/s, plane and scene >= 200,000/s, files >=
300,000/s, the line soak >= 20,000/s, memory < 2 GB.  Each is printed met or missed; timings
are noisy on a shared machine and never asserted by a test.
"""
import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conformance.bulk import api, grade
from conformance.files import write_atomically

from . import bulk_files, goals, measure

ROOT = Path(__file__).resolve().parent.parent
IN_PROCESS = (("sphere/random", "binary64", "stable64"), ("sphere/random", "binary32", "stable32"),
              ("plane/random", "binary64", "plane64"), ("scene/room", "binary64", None))
"""(family, precision, bench.bulk_kernels' kernel or None: the exact answers) of the in-process rows."""
BLOCK = 1 << 16


def in_process(family, precision, kernel, count, seed=0):
    """(cases per second, failures): draw, kernel, grade, in blocks of BLOCK."""
    from . import bulk_kernels
    run = getattr(bulk_kernels, kernel) if kernel else None
    state, start = None, time.perf_counter()
    for first in range(1, count + 1, BLOCK):
        cols = api.draw(family, min(BLOCK, count - first + 1), seed, precision, start=first)
        answers = run(cols.inputs) if run else cols.expected
        state = grade.fold(cols, answers, state)
    seconds = time.perf_counter() - start
    return count / seconds, state.report.failures


def line_soak(family, count, seed, driver, bulk):
    """(cases per second, exit status) of `run --soak` (with --bulk or not) against the C++ line
    driver, its start included; no rate (None) unless every case passed."""
    extra = ["--bulk"] if bulk else []
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "conformance", "run", "--soak", str(count), *extra,
                           "--seed", str(seed), "--family", family, "--precision", "binary32",
                           "--", str(driver)], cwd=ROOT, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode:         # no rate for a run that did not pass: the goal is missed
        print(done.stdout[-2000:] + done.stderr[-2000:])
        return None, done.returncode
    return count / seconds, done.returncode


MEMORY_CHILD = """\
import resource, sys
from conformance.bulk import soak
report = soak.soak("sphere/random", int(sys.argv[1]), 0, "bench.bulk_kernels:stable64",
                   workers=0, shards=max(1, int(sys.argv[1]) // 65536), progress=False)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024, report.failures)
"""


def peak_memory(count):
    """The peak resident bytes of a child soaking `count` cases in one process."""
    done = subprocess.run([sys.executable, "-c", MEMORY_CHILD, str(count)], cwd=ROOT,
                          capture_output=True, text=True, check=True)
    peak, failures = done.stdout.split()
    return int(peak), int(failures)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.bulk", description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=1_000_000, help="in-process cases per row")
    parser.add_argument("--files", type=int, default=200_000, help="cases through .npy files")
    parser.add_argument("--lines", type=int, default=100_000, help="cases through the line protocol")
    parser.add_argument("--memory", type=int, default=10_000_000, help="cases of the memory row")
    parser.add_argument("--json", type=Path, default=ROOT / "build" / "bench" / "bulk.json")
    parser.add_argument("--build", type=Path, default=ROOT / "build" / "cpp")
    args = parser.parse_args(argv)
    measured = {"in_process": {}, "failures": {}}
    for family, precision, kernel in IN_PROCESS:
        rate, failures = in_process(family, precision, kernel, args.count if kernel else
                                    max(1, args.count // 1000))
        measured["in_process"][f"{family} {precision}"] = rate
        measured["failures"][f"{family} {precision}"] = failures
        print(f"in process: {family} at {precision}, kernel {kernel or 'the exact answers'}: "
              f"{measure.number(rate)} cases/s, {failures} failed", flush=True)
    batch, driver = bulk_files.build_clients(args.build.resolve())
    with tempfile.TemporaryDirectory() as work:
        seconds, report = bulk_files.through_files("sphere/random", args.files, 0, batch, Path(work))
    measured["files"] = args.files / sum(seconds.values())
    measured["files_phases"] = {name: args.files / s for name, s in seconds.items()}
    print(f"bulk files: {measure.number(measured['files'])} cases/s ("
          + ", ".join(f"{n} {measure.number(r)}/s" for n, r in measured["files_phases"].items())
          + f"), {len(report.failed)} failed", flush=True)
    measured["line_bulk"], status_bulk = line_soak("sphere/random", args.lines, 0, driver, True)
    measured["line_today"], status_today = line_soak("sphere/random", max(1, args.lines // 10), 0,
                                                     driver, False)
    print(f"line protocol: run --soak --bulk {measure.number(measured['line_bulk'])} cases/s "
          f"(exit {status_bulk}); run --soak {measure.number(measured['line_today'])} cases/s "
          f"(exit {status_today})", flush=True)
    small = max(1, args.memory // 10)
    measured["memory"], _ = peak_memory(args.memory)
    measured["memory_small"], _ = peak_memory(small)
    print(f"memory: {measured['memory'] / 2**20:.0f} MiB peak soaking {args.memory} cases, "
          f"{measured['memory_small'] / 2**20:.0f} MiB soaking {small}", flush=True)
    result = goals.bulk(measured, args.count, args.files, args.lines, args.memory, small)
    print(f"\ngoals (one run on this machine; timings are noisy):")
    for line in goals.lines(result):
        print(line)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(args.json, json.dumps({"measured": measured, "goals": result}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

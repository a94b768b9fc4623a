"""The generator's cost in machine instructions: a count that the machine's load does not move.

    python -m bench.instructions [--cases 3000] [--json PATH]

bench.generator times the generator by the clock, and on a shared machine a
rate moves by a tenth from run to run.  This counts instead: each method runs
in a child Python under valgrind's cachegrind (`--cache-sim=no`: instruction
counts only), once on the first N of 2N of bench.generator's cases and once on
all 2N, with hash randomization off and one BLAS thread; the difference over
N is the instructions one case costs, start-up, imports and drawing cancelled.
Two runs of the same code give the same count to within a few instructions
per case, so a change of a few hundred shows.

Counted: today's whole case (sphere_case), the part-by-part path it replaced
(sphere_case(fast=False), on a tenth as many cases, beside today's on those:
it costs ten times as much), and where today's goes — sphere_fast.whole_case cut short at each of
its fragment headings (`# ---- ... ----`, as bench.generator's clock reads
are placed), the difference between consecutive cuts the fragment's cost,
and the case dict sphere_case builds around it.  It takes a few minutes and
needs valgrind on PATH; `make` does not run it.  The JSON goes under build/.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from conformance.files import write_atomically

from .generator import cases, fragment_copy

OUT = Path("build/bench/instructions.json")
ROOT = Path(__file__).resolve().parent.parent
_REFS = re.compile(r"I\s+refs:\s+([\d,]+)")


def cut_whole_case(j):
    """sphere_fast.whole_case with _whole_case returning None at its j-th fragment heading
    and at every one after it (a heading inside a branch, such as the points' for a ray
    that misses, is not on every case's way; j < 0: not cut), in a namespace of its own;
    the headings' names."""
    namespace, names = fragment_copy(
        lambda i, indent: f"{indent}return None" if 0 <= j <= i else None, "bench.instructions._cut")
    return namespace["whole_case"], names


def child(method, n, drawn, cut):
    """Run one method on the first n of `drawn` cases (the counted process: both of a
    pair of runs draw as many, so that the drawing cancels)."""
    from conformance.generator.sphere import sphere_case
    batch = [(tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, C)), float(r), normal)
             for P, D, C, r, normal in cases(drawn)][:n]
    if method == "today":
        for P, D, C, r, normalize in batch:
            sphere_case("bench", "", P, D, normalize, C, r)
    elif method == "before":
        for P, D, C, r, normalize in batch:
            sphere_case("bench", "", P, D, normalize, C, r, fast=False)
    elif method == "cut":           # the one-pass whole_case, cut at a heading or not
        whole_case, _ = cut_whole_case(cut)
        for inputs in batch:
            whole_case(*inputs)
    else:
        raise SystemExit(f"error: no method '{method}' (today, before, cut)")


def instructions(method, n, cut=-1):
    """Instructions per case of one method: (count at 2n cases - count at n) / n."""
    counts = []
    for m in (n, 2 * n):
        env = {**os.environ, "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1"}
        run = subprocess.run(
            ["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
             sys.executable, "-m", "bench.instructions", "--child", method, str(m), str(2 * n),
             str(cut)],
            capture_output=True, text=True, env=env, cwd=ROOT)
        found = _REFS.search(run.stderr)
        if run.returncode or not found:
            raise SystemExit(f"error: the counted run failed:\n{run.stderr[-2000:]}")
        counts.append(int(found.group(1).replace(",", "")))
    return (counts[1] - counts[0]) / n


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.instructions",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=3000, help="N, 10 or more (default 3000)")
    parser.add_argument("--json", type=Path, default=OUT, help=f"results file (default {OUT})")
    parser.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.cases < 10:
        parser.error("--cases must be 10 or more (the part-by-part path is counted on a tenth)")
    if args.child:
        method, n, drawn, cut = args.child
        child(method, int(n), int(drawn), int(cut))
        return 0
    if shutil.which("valgrind") is None:
        print("error: valgrind is not on PATH; bench.instructions counts with it "
              "(bench.generator times by the clock without it)", file=sys.stderr)
        return 2
    n, few = args.cases, max(1, args.cases // 10)
    today = instructions("today", n)
    before, today_few = instructions("before", few), instructions("today", few)
    print(f"instructions per whole sphere case ({n} of bench.generator's cases):")
    print(f"  {today:10.0f}  today's (sphere_case)")
    print(f"  {before:10.0f}  the part-by-part path (sphere_case(fast=False)), on {few} cases: "
          f"{before / today_few:.1f}x today's on the same ones")
    _, names = cut_whole_case(-1)
    cuts = [instructions("cut", n, j) for j in range(len(names))] + [instructions("cut", n)]
    stages = [{"stage": "the binary32 test and the call (whole_case)", "instructions": cuts[0]}]
    stages += [{"stage": name, "instructions": cuts[j + 1] - cuts[j]} for j, name in enumerate(names)]
    stages.append({"stage": "the case dict (sphere_case)", "instructions": today - cuts[-1]})
    print("where today's go (sphere_fast.whole_case cut short at each fragment heading):")
    for s in stages:
        print(f"  {s['instructions']:10.0f}  {s['stage']}")
    write_atomically(args.json, json.dumps({"cases": n, "today": today, "before": before,
                                            "before_cases": few, "today_on_those": today_few,
                                            "stages": stages}, indent=1) + "\n")
    print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

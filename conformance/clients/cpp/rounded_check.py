"""The rounded build's strict check: its sphere roots against the exact ones, in binary32 ulps.

    python -m conformance.clients.cpp.rounded_check build/cpp/rounded/driver [--reference]

Feeds the driver every binary32 sphere case (with SCENERY_RUNGS set, so that
it names on standard error the rung of spec/15 that settled each), and
measures each root against the case's `expected` value (the exact root
rounded once to binary64, chapter 13) in ulps of binary32, over the cases not
flagged near-tangent or root-near-zero: the closest root's max / p99 /
median, and every root's max.  Exits 1 unless every such root is within
half an ulp (plus 2**-28 for the expected value's own rounding to binary64).
With --reference, also checks that every answer, flagged cases included, is
the reference's rounds-once answer (reference/rounded.py) bit for bit, and
compares the rungs.  (The runner's --max-ulps, when it exists, grades the
same thing case by case; this is the build's own measurement.)
"""
import argparse
import math
import os
import struct
import subprocess
import sys
from collections import Counter

from conformance import suite as vectors

ILL_CONDITIONED = {"near-tangent", "root-near-zero"}
LIMIT = 0.5 + 2.0 ** -28


def spacing32(x):
    """The binary32 ulp of |x| (x rounded to binary32 first), the subnormal one at 0."""
    x = abs(x)
    if x == 0:
        return 2.0 ** -149
    f = struct.unpack("<f", struct.pack("<f", x))[0]
    bits = struct.unpack("<I", struct.pack("<f", f))[0]
    return struct.unpack("<f", struct.pack("<I", bits + 1))[0] - f if bits < 0x7f7fffff else 2.0 ** 104


def f32(text):
    """The decimal `text` read as binary32 (round to nearest, as strtof)."""
    return struct.unpack("<f", struct.pack("<f", float(text)))[0]


def percentile(values, q):
    """numpy's default (linear) percentile, without numpy."""
    s = sorted(values)
    k = (len(s) - 1) * q / 100
    lo = math.floor(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def run(command, suite=None):
    """{case id: ((count, t1, t2), rung)} for every binary32 sphere case, and the cases."""
    suite = suite or vectors.load()
    cases = [c for c in suite.select("binary32") if c.file == "sphere"]
    text = "".join(c.line + "\n" for c in cases)
    done = subprocess.run(command, input=text, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "SCENERY_RUNGS": "1"})
    if done.returncode != 0:
        raise RuntimeError(f"{command[0]} exited with {done.returncode}: {done.stderr[-2000:]}")
    rungs = {}
    for line in done.stderr.splitlines():
        words = line.split()
        if len(words) == 3 and words[0] == "rung":
            rungs[words[1]] = words[2]
    answers = {}
    for line in done.stdout.splitlines():
        words = line.split()
        # %.9g names a float uniquely once read back as a float (strtof), not as a double
        answers[words[0]] = ((int(words[1]), f32(words[2]), f32(words[3])), rungs.get(words[0]))
    return answers, cases


def measure(answers, cases):
    """The ulp errors and rung counts of `answers` to `cases` (see the module's docstring)."""
    closest, every, worst = [], [], []
    rungs, unflagged_rungs = Counter(), Counter()
    for case in cases:
        (count, t1, t2), rung = answers[case.id]
        rungs[rung] += 1
        if ILL_CONDITIONED & set(case.flags) or not case.expected["t"]:
            if not ILL_CONDITIONED & set(case.flags):
                unflagged_rungs[rung] += 1
            continue
        unflagged_rungs[rung] += 1
        for k, (got, exact) in enumerate(zip((t1, t2)[:count], case.expected["t"])):
            e = abs(got - exact) / spacing32(exact)
            every.append(e)
            if k == 0:
                closest.append(e)
            if e > LIMIT:
                worst.append((e, case.id, got, exact))
    return {
        "cases": len(cases), "unflagged": sum(unflagged_rungs.values()), "roots": len(every),
        "closest": {"max": max(closest), "p99": percentile(closest, 99), "median": percentile(closest, 50)},
        "every_max": max(every), "over": sorted(worst, reverse=True),
        "rungs": dict(rungs), "unflagged_rungs": dict(unflagged_rungs),
    }


def against_reference(answers, cases):
    """(differing answers, rung mismatches) against reference/rounded.py's solve at binary32."""
    from reference import rounded
    differ, rungs = [], Counter()
    for case in cases:
        ray, sphere = case.input["ray"], case.input["sphere"]
        expected, path = rounded.solve(ray["origin"], ray["direction"], sphere["center"], sphere["radius"],
                                       ray["normalize"], "binary32")
        got, rung = answers[case.id]
        if got != expected:
            differ.append((case.id, got, expected))
        rungs[(path, rung)] += 1
    return differ, rungs


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("driver", nargs="+", help="the rounded build's driver (and its arguments)")
    parser.add_argument("--reference", action="store_true",
                        help="also compare every answer with reference/rounded.py, bit for bit")
    args = parser.parse_args(argv)
    answers, cases = run(args.driver)
    m = measure(answers, cases)
    c = m["closest"]
    print(f"rounded build, binary32 sphere cases: {m['cases']}, unflagged {m['unflagged']} "
          f"({m['roots']} roots)")
    print(f"  closest root: max {c['max']:.4f} p99 {c['p99']:.4f} median {c['median']:.4f} ulp; "
          f"every root max {m['every_max']:.4f} ulp")
    order = ("binary64", "double-word", "exact")
    for name, counts in (("all cases", m["rungs"]), ("unflagged", m["unflagged_rungs"])):
        total = sum(counts.values())
        print(f"  rungs, {name}: " + ", ".join(
            f"{k} {counts.get(k, 0)} ({100 * counts.get(k, 0) / total:.1f} %)" for k in order))
    ok = not m["over"]
    for e, case_id, got, exact in m["over"][:10]:
        print(f"  OVER HALF AN ULP: {case_id}: {got!r} against {exact!r}, {e:.4f} ulp")
    if args.reference:
        differ, rungs = against_reference(answers, cases)
        same = sum(n for (a, b), n in rungs.items() if a == b)
        print(f"  against reference/rounded.py: {len(cases) - len(differ)} of {len(cases)} answers "
              f"the same bits; same rung on {same}")
        for (a, b), n in sorted(rungs.items()):
            if a != b:
                print(f"    reference {a}, C++ {b}: {n}")
        for case_id, got, expected in differ[:10]:
            print(f"  DIFFERS: {case_id}: {got} against the reference's {expected}")
        ok = ok and not differ
    print("OK: every unflagged root within half an ulp" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

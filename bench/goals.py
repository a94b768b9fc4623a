"""The benchmark's goals, each defined once: what is measured, its bound, met or missed.

`bench.run` measures them (`measured`) into build/bench/results.json, and
`bench.generator` the generator's (`generator`) into build/bench/generator.json;
the benchmark's console, the report's goals table and the closing summary of
`make` (tools/summary.py) all say met or missed through `verdict`, and the
two plain-text ones print through `lines`.  A goal is decided by one number:
a count or an error as measured, or a speed ratio's median over the rounds
(each round times every method once, close together: see measure.ratio);
the range over the rounds is printed beside it.  Figures without a bound
(shares, error by conditioning) are reported with the goals, unmarked.
"""
import operator

import numpy as np

from . import measure, vectors

OPS = {"<=": operator.le, ">=": operator.ge, "==": operator.eq, "<": operator.lt}

HALF_ULP = 0.5 + 2.0 ** -29
"""The bound of a correctly rounded binary32 answer's error, in ulps, as the
benchmark measures it: half an ulp from the exact root, and 2**-29 ulp more
because the expected value it is measured against is the exact root rounded
to binary64 (the vectors', bench/exact.py's).  Printed "0.5"."""


def _record(measured, value, op=None, bound=None):
    """One row of results.json's "goals": a number, or a ratio (median and range)."""
    ratio = isinstance(value, dict)
    return {"measured": measured, "op": op, "bound": bound,
            "value": value["median"] if ratio else value,
            "range": [value["min"], value["max"]] if ratio else None}


def measured(seconds, counts, err, graded, fallback=None):
    """The goals as measured in one run: the error goals on the vectors (if
    graded) and on the benchmark's rays, then the speed ratios, then figures
    that explain them (throughput against the memory-bound ceiling measured
    in the same rounds, bench.methods.Stream; the share of the timed rays the
    rounds-once kernels left to numpy, `fallback`)."""
    def ratio(a, b):
        return measure.ratio(seconds, counts, a, b)
    stable64 = err["jit-stable-64"]
    rows = []
    if graded:
        v = graded["jit-stable-64"]["all"]
        r32, r64 = graded["jit-rounded-32"]["all"], graded["jit-rounded-64"]["all"]
        s32 = graded["jit-stable-32"]["all"]
        rows += [
            _record("rounds-once binary32 (Dr.Jit) max ulps on vectors not flagged ill-conditioned",
                    r32["max_ulps_regular"], "<=", HALF_ULP),
            _record("rounds-once binary64 (Dr.Jit) max ulps on vectors not flagged ill-conditioned",
                    r64["max_ulps_regular"], "<=", 1),
            _record("rounds-once binary32 / binary64 (Dr.Jit) vector cases failing",
                    failing(r32) + failing(r64), "==", 0),
            _record("stable binary32 (Dr.Jit, worker threads) vector cases failing",
                    failing(s32), "==", 0),
            _record("stable binary32 (Dr.Jit) max ulps on vectors not flagged (for comparison)",
                    s32["max_ulps_regular"]),
            _record("stable binary64 max ulps on vectors not flagged (for comparison)",
                    v["max_ulps_regular"]),
            _record("stable binary64 wrong verdicts on vectors not flagged",
                    v["wrong_verdict_regular"], "==", 0),
            _record("stable binary64 share within 1 ulp on vectors not flagged",
                    v["share_regular_within_1_ulp"]),
            _record(f"stable binary64 max ulps on vectors with kappa <= {vectors.WELL_CONDITIONED}",
                    v[f"max_ulps_kappa_le_{vectors.WELL_CONDITIONED}"]),
        ]
        rows += [_record(f"stable binary64 max ulps, regular vectors with kappa/|t| in "
                         f"{vectors.bin_label(b)} ({b['n']} cases)", b["max_ulps"])
                 for b in v["by_condition"] if b["n"]]
    worst = max((s["max_ulps_well_conditioned"] or 0) for s in stable64.values())
    wrong = sum(s["wrong_verdict_well_conditioned"] for s in stable64.values())
    rounded = err["jit-rounded-32"]["well-conditioned"]["max_ulps"]
    mitsuba = err["mitsuba-llvm"]["well-conditioned"]["max_ulps"]
    # The lab-cost goal (stable <= 1.25 x the lab's cost) is retired (issue 21: spec/12
    # shows it out of reach for a bit-compatible kernel); its figures stay, unmarked.
    lab_stable = "lab/stable throughput = stable/lab cost"
    return rows + [
        _record("rounds-once binary32 (Dr.Jit) max ulps, well-conditioned bench rays",
                rounded, "<=", HALF_ULP),
        _record("rounds-once binary32 (Dr.Jit) max ulps, well-conditioned bench rays, against "
                "Mitsuba llvm's in this run", rounded, "<", mitsuba),
        _record(f"stable binary64 max ulps, bench rays with kappa <= {measure.KAPPA_ILL}",
                worst, "<=", 1),
        _record(f"stable binary64 wrong verdicts, bench rays with kappa <= {measure.KAPPA_ILL}",
                wrong, "==", 0),
        _record("rounds-once binary32 / Mitsuba llvm throughput, Dr.Jit",
                ratio("jit-rounded-32", "mitsuba-llvm"), ">=", 1.5),
        _record("rounds-once binary64 / stable binary64 throughput, Dr.Jit",
                ratio("jit-rounded-64", "jit-stable-64"), ">=", 0.5),
        _record("rounds-once binary32 / stable binary64 throughput, Dr.Jit (the same steps "
                "in binary64, and a test)", ratio("jit-rounded-32", "jit-stable-64")),
        _record(f"{lab_stable}, numpy binary32", ratio("numpy-lab-32", "numpy-stable-32")),
        _record(f"{lab_stable}, numpy binary64", ratio("numpy-lab-64", "numpy-stable-64")),
        _record(f"{lab_stable}, Dr.Jit binary32", ratio("jit-lab-32", "jit-stable-32")),
        _record(f"{lab_stable}, Dr.Jit binary64", ratio("jit-lab-64", "jit-stable-64")),
        _record(f"{lab_stable}, reference", ratio("reference-lab", "reference-stable")),
        _record("stable binary32 / Mitsuba llvm throughput, Dr.Jit",
                ratio("jit-stable-32", "mitsuba-llvm"), ">=", 2),
    ] + [
        _record(f"stable binary32 today / the stable binary32 kernel at {name[-7:]}, Dr.Jit",
                ratio("jit-stable-32", name), ">=", 1.0)
        for name in seconds if name.startswith("jit-stable-32-")
    ] + [
        _record("stable binary64 / Mitsuba llvm throughput, Dr.Jit",
                ratio("jit-stable-64", "mitsuba-llvm"), ">=", 0.5),
        _record("stable binary32 / Mitsuba llvm throughput, numpy",
                ratio("numpy-stable-32", "mitsuba-llvm"), ">=", 1.0),
        _record("stable binary64 / Mitsuba llvm throughput, numpy",
                ratio("numpy-stable-64", "mitsuba-llvm"), ">=", 0.5),
    ] + [
        _record(f"{name} throughput (median) / memory-bound ceiling ({precision} inputs, "
                "its fastest round)", _rate(seconds, counts, name) / _best(seconds, counts, stream))
        for name, precision in (("jit-rounded-32", "binary32"), ("jit-stable-32", "binary32"),
                                ("mitsuba-llvm", "binary32"), ("jit-lab-32", "binary32"),
                                ("jit-rounded-64", "binary64"), ("jit-stable-64", "binary64"))
        for stream in [f"stream-{precision[-2:]}"] if stream in seconds
    ] + [
        _record(f"{name}: share of the timed rays its first kernel left (to the binary64 rung's "
                "kernel or to numpy, conformance.bulk.kernels.rounds_once)", share)
        for name, share in sorted((fallback or {}).items())
    ]


def _rate(seconds, counts, name):
    """rays/s: the median over the rounds, as the tables report it."""
    return counts[name] / float(np.median(seconds[name]))


def _best(seconds, counts, name):
    """rays/s in the fastest round (the memory-bound ceiling's)."""
    return counts[name] / min(seconds[name])


def failing(graded):
    """The number of cases a method fails, from its graded statistics."""
    return int(round(graded["fail"] * graded["n"]))


def kernel_goals(seconds, counts, failing_stable32, before):
    """Issue 21's four goals as bench.kernel_goals measures them in one run: each a
    ratio of throughputs (median of the per-round ratios, and the range); the
    stable binary32 one also asks that the kernel fail no vector case (graded on
    Dr.Jit's worker threads), a row of its own."""
    def ratio(a, b):
        return measure.ratio(seconds, counts, a, b)
    return [
        _record("rounds-once binary32 / Mitsuba llvm throughput, Dr.Jit",
                ratio("jit-rounded-32", "mitsuba-llvm"), ">=", 1.5),
        _record("stable binary32 / Mitsuba llvm throughput, Dr.Jit",
                ratio("jit-stable-32", "mitsuba-llvm"), ">=", 2),
        _record("stable binary32 (Dr.Jit, worker threads) vector cases failing",
                failing_stable32, "==", 0),
        _record(f"stable binary32 today / the stable binary32 kernel at {before}, Dr.Jit",
                ratio("jit-stable-32", f"jit-stable-32-{before}"), ">=", 1.0),
        _record("rounds-once binary64 / stable binary64 throughput, Dr.Jit",
                ratio("jit-rounded-64", "jit-stable-64"), ">=", 0.5),
    ]


GENERATOR_RATE = 50_000
"""Whole sphere cases per second on one core that the generator must build
(bench.generator): roots, points, normals, tolerances, outcomes and flags."""


def generator(rate, ratio, cases):
    """The generator's goal as bench.generator measures it: whole sphere cases per second
    on one core (median of its rounds, with the range), and, unbounded, how many times the
    rate of the part-by-part path it replaced that is (sphere_case(fast=False), the same
    cases, each round)."""
    return [
        _record(f"generator: whole sphere cases per second on one core ({cases} draws of generator.draws.draw)",
                rate, ">=", GENERATOR_RATE),
        _record("generator: whole sphere cases, today's rate / the part-by-part path's", ratio),
    ]


BULK_FILES_RATE = 300_000
"""Issue 20's goal for bulk files: fresh cases per second exported, answered by the C++
batch client and graded, through .npy files."""


def bulk_files(rate, undrawn_rate, line_rate, cases):
    """The bulk files' goal as bench.bulk_files measures it: fresh cases per second through
    .npy files against the C++ batch client (export + client + grade), and, unbounded, the
    same without drawing the cases (what the files, the client and the grade cost) and the
    line-protocol soak's rate on the same cases against the same classes."""
    return [
        _record(f"bulk files: fresh cases per second, export + C++ batch client + grade "
                f"({cases} cases)", rate, ">=", BULK_FILES_RATE),
        _record("bulk files: the same, the cases' drawing left out (write + client + grade)",
                undrawn_rate),
        _record(f"line protocol: fresh cases per second, run --soak against the C++ line "
                f"driver ({cases} cases, for comparison)", line_rate),
    ]


BULK_SPHERE_RATE, BULK_OTHER_RATE, BULK_LINE_RATE = 1_000_000, 200_000, 20_000
BULK_MEMORY = 2 << 30
"""Issue 20's bounds: fresh sphere cases drawn and graded per second in process, plane and
scene cases, the line protocol's, and the peak memory of a chunked soak (bytes)."""


def bulk(measured, count, files, lines_, memory, small):
    """The bulk checker's goals as bench.bulk measures them (`measured`: its dict)."""
    rows = []
    for name, rate in measured["in_process"].items():
        sphere = name.startswith("sphere/")
        what = "exact answers, no fast path" if name.startswith("scene/") else "an array kernel"
        rows.append(_record(f"bulk in process: {name} cases drawn, answered ({what}) and graded "
                            f"per second ({count if not name.startswith('scene/') else max(1, count // 1000)} cases)",
                            rate, ">=", BULK_SPHERE_RATE if sphere else BULK_OTHER_RATE))
    rows += [
        _record(f"bulk files: sphere/random cases per second, export + C++ batch client + grade "
                f"({files} cases)", measured["files"], ">=", BULK_FILES_RATE),
        _record(f"line protocol at bulk speed: run --soak --bulk against the C++ line driver "
                f"({lines_} cases)", measured["line_bulk"], ">=", BULK_LINE_RATE),
        _record(f"line protocol today: run --soak against the same driver ({max(1, lines_ // 10)} "
                f"cases, for comparison)", measured["line_today"]),
        _record(f"peak memory (bytes) of a soak of {memory} cases in blocks", measured["memory"],
                "<", BULK_MEMORY),
        _record(f"peak memory (bytes) of a soak of {small} cases (for comparison)",
                measured["memory_small"]),
    ]
    return rows


def verdict(goal):
    """'met' or 'missed' for a goal with a bound, None for a figure without one.
    A value of None (nothing to measure it on) misses, as does a bound of None
    (a bound measured in the run, with nothing to measure it on)."""
    if goal["op"] is None:
        return None
    value, limit = goal["value"], goal["bound"]
    return "met" if value is not None and limit is not None and OPS[goal["op"]](value, limit) \
        else "missed"


def bound(goal):
    """The goal's bound as written: '<= 1.25' ('' for a figure without one).
    A bound measured in the run (Mitsuba's error) is written as measured."""
    if not goal["op"]:
        return ""
    return f"{goal['op']} {measure.number(goal['bound']) if goal['op'] == '<' else format(goal['bound'], 'g')}"


def lines(goals):
    """One line per goal: met / missed (blank without a bound), what, the value
    that decides it (and a ratio's range over the rounds), the bound."""
    out = []
    for g in goals:
        value = measure.number(g["value"])
        if g["range"]:
            value += f"  [{measure.number(g['range'][0])} ... {measure.number(g['range'][1])}]"
        out.append(f"{verdict(g) or '':7} {g['measured']}: {value}"
                   + (f"  (goal {bound(g)})" if g["op"] else ""))
    return out

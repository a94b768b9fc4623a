"""The benchmark: every method's throughput and error, side by side in one run.

    python -m bench.run [--rays 1000000] [--rounds 9] [--family-rays 4000]

Throughput: the same `--rays` well-conditioned rays at one unit sphere for
every vectorized method (per-ray methods on a sample), the median of
`--rounds` interleaved repeats.  Error: against exact expected values
(bench/exact.py) on each family of bench/cases.py, and the closest hit
graded against the committed conformance vectors.  Prints the tables and
the goals' ratios; writes build/bench/results.json for `make report`.
"""
import argparse
import json
import os
import platform
import subprocess
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
from tqdm import tqdm

from conformance.files import write_atomically

from . import cases, goals, measure, vectors
from .methods import MESH_SUBDIVISIONS, JitBefore, Stream, all_methods

OUT = Path("build/bench/results.json")
CONDITIONING_FORMULAS = ("stable", "rounds-once")
"""The formulas of the error-by-conditioning table (console and report)."""


def machine():
    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import drjit
    import mitsuba
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "drjit": drjit.__version__, "mitsuba": mitsuba.__version__,
            "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "commit": _commit()}


def _commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def throughput(methods, n_rays, rounds):
    """rays/s of each method on the same well-conditioned rays (the memory-bound
    ceilings, bench.methods.Stream, timed in the same rounds)."""
    [group] = cases.family("well-conditioned", n_rays)
    methods = methods + CEILINGS + BESIDE
    states, counts = {}, {}
    for m in tqdm(methods, desc="prepare (throughput)", leave=False):
        states[m.name] = m.prepare(group)
        counts[m.name] = len(m.rays(group)[0])
    with tqdm(total=rounds, desc=f"time {len(methods)} methods", leave=False) as bar:
        seconds = measure.time_rounds(methods, states, rounds, bar)
    rate = {name: counts[name] / float(np.median(s)) for name, s in seconds.items()}
    # the rounds-once kernels' lanes left to numpy, on the timed rays
    fallback = {m.name: m.fallbacks / counts[m.name] for m in methods if hasattr(m, "fallbacks")}
    return rate, counts, seconds, fallback


CEILINGS = [Stream("binary32"), Stream("binary64")]
BESIDE = [JitBefore()]
"""Timed with the methods, for a goal only: the stable binary32 kernel at BEFORE."""


def ceilings(seconds, counts):
    """The memory-bound ceilings measured beside the methods: rays/s and GB/s in
    their fastest round (a ceiling is the best the memory allows; the kernel is
    so short that a round the scheduler disturbs says little)."""
    out = {}
    for m in CEILINGS:
        rate = counts[m.name] / min(seconds[m.name])
        out[m.precision] = {"rays_per_second": rate, "bytes_per_ray": m.bytes_per_ray,
                            "gigabytes_per_second": rate * m.bytes_per_ray / 1e9}
    return out


def print_ceilings(ceiling):
    print("memory-bound ceiling (a Dr.Jit kernel that reads P and D and writes one number "
          "per ray; its fastest round): " + "; ".join(
              f"{p} {measure.per_second(c['rays_per_second'])} rays/s "
              f"({c['bytes_per_ray']} bytes a ray, {c['gigabytes_per_second']:.3g} GB/s)"
              for p, c in ceiling.items()))


def accuracy(methods, family_rays):
    """Error statistics per method and family."""
    out = {m.name: {} for m in methods}
    for name in tqdm(cases.FAMILIES, desc="families (exact values, then every method)",
                     leave=False):
        groups = cases.family(name, family_rays)
        truth = [measure.expected(g) for g in groups]
        for m in methods:
            t_hat, t, kappa = [], [], []
            for g, (tg, kg) in zip(groups, truth):
                state = m.prepare(g)
                t_hat.append(m.fetch(state, m.run(state)))
                n = len(t_hat[-1])
                t.append(tg[:n])
                kappa.append(kg[:n])
            out[m.name][name] = measure.errors(np.concatenate(t_hat), np.concatenate(t),
                                               np.concatenate(kappa), m.precision)
    return out


def accuracy_vectors(methods, per_family):
    """Grades per method on the committed sphere vectors (None if there are none).
    Scene-based methods build one scene per case, so they take `per_family`
    cases of each family; the others take every case."""
    if not vectors.SPHERE_VECTORS.exists():
        return None
    loaded = {p: vectors.load(p) for p in ("binary32", "binary64")}
    out = {}
    for m in tqdm(methods, desc="conformance vectors", leave=False):
        cs = loaded[m.precision]
        if not m.per_ray_spheres:
            cs = vectors.sample(cs, per_family)
        # A method that takes the normalize flag gets each direction as given;
        # the others get it as a ray of their precision holds it (normalized).
        D = cs.D if m.takes_normalize else vectors.directions(cs, m.precision)
        normalize = cs.normalize if m.takes_normalize else None
        if m.per_ray_spheres:
            sample, m.sample = m.sample, None
            state = m.prepare(cases.Group(cs.C, cs.r, cs.P, D, "vectors", normalize))
            t_hat = m.fetch(state, m.run(state))
            m.sample = sample
        else:
            t_hat = np.full(len(cs), np.nan)
            for i in range(len(cs)):
                g = cases.Group(cs.C[i], float(cs.r[i]), cs.P[i:i + 1], D[i:i + 1])
                try:
                    state = m.prepare(g)
                    t_hat[i] = m.fetch(state, m.run(state))[0]
                except Exception:          # an oracle that cannot take the case misses it
                    t_hat[i] = np.nan
        out[m.name] = vectors.statistics(cs, t_hat, m.precision)
    return out


def print_vectors(methods, graded):
    """The report's vectors and conditioning tables (bench/report/tables.py), as text."""
    number = measure.number
    fams = sorted(k for k in next(iter(graded.values())) if k != "all")
    print(f"\nconformance vectors ({vectors.SPHERE_VECTORS}), closest hit graded; "
          "per family: % failing")
    print(f"{'method':18} {'cases':>6} {'valid':>6} {'accept':>6} {'fail':>6} {'max ulp*':>9}  "
          + " ".join(f"{f[:9]:>9}" for f in fams))
    for m in methods:
        a = graded[m.name]["all"]
        cells = [f"{100 * graded[m.name][f]['fail']:9.3g}" if f in graded[m.name] else f"{'':9}"
                 for f in fams]
        print(f"{m.name:18} {a['n']:6d} {100 * a['valid']:6.1f} {100 * a['acceptable']:6.1f} "
              f"{100 * a['fail']:6.1f} {number(a['max_ulps_regular']):>9}  " + " ".join(cells))
    print("  * over the regular cases: not flagged near-tangent or root-near-zero, root not 0")
    print("\nerror of the closest root by its relative condition number kappa/|t| "
          "(regular vectors; max / p99 ulp, share within 1 ulp)")
    bins = next(iter(graded.values()))["all"]["by_condition"]
    print(f"{'method':18} " + " ".join(f"{vectors.bin_label(b):>24}" for b in bins))
    for m in methods:
        if m.formula not in CONDITIONING_FORMULAS:
            continue
        print(f"{m.name:18} " + " ".join(
            f"{number(b['max_ulps']):>8} / {number(b['p99_ulps']):>7} "
            f"{100 * b['within_1_ulp']:5.1f}%" if b["n"] else f"{'–':>24}"
            for b in graded[m.name]["all"]["by_condition"]))


def print_table(methods, rate, counts, err):
    """The report's main table (bench/report/tables.py), max and p99 ulp only, as text."""
    number = measure.number
    fams = list(cases.FAMILIES)
    print(f"\n{'method':18} {'prec':8} {'rays/s':>8} {'(rays)':>9}  "
          + " ".join(f"{f[:18]:>18}" for f in fams))
    print(f"{'':18} {'':8} {'':>8} {'':>9}  " + " ".join(f"{'max / p99 ulp':>18}" for _ in fams))
    for m in methods:
        cells = []
        for f in fams:
            s = err[m.name][f]
            flag = "*" if s["wrong_verdict"] else " "
            if s["max_ulps"] is None:
                cells.append(f"{'all wrong' if s['wrong_verdict'] else '–':>17}{flag}")
            else:
                cells.append(f"{number(s['max_ulps']) + ' / ' + number(s['p99_ulps']):>17}{flag}")
        print(f"{m.name:18} {m.precision:8} {measure.per_second(rate[m.name]):>8} "
              f"{counts[m.name]:9d}  " + " ".join(cells))
    print("  * some verdicts (hit or miss) wrong; ulps are over the rays both call a hit")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rays", type=int, default=10 ** 6,
                        help="rays per vectorized throughput run (default 10^6)")
    parser.add_argument("--rounds", type=int, default=9, help="timed repeats (median)")
    parser.add_argument("--family-rays", type=int, default=4000,
                        help="rays per family for the error measurement")
    parser.add_argument("--vector-sample", type=int, default=40,
                        help="conformance cases per family for the scene-based oracles")
    parser.add_argument("--only", nargs="*", help="only these methods (by name)")
    parser.add_argument("--mesh-subdivisions", type=int, default=MESH_SUBDIVISIONS,
                        help="icosphere subdivisions of embree and trimesh-numpy "
                             f"(default {MESH_SUBDIVISIONS})")
    parser.add_argument("--out", type=Path, default=OUT, help=f"results file (default {OUT})")
    args = parser.parse_args(argv)

    every = all_methods(args.mesh_subdivisions)
    known = [m.name for m in every]
    unknown = sorted(set(args.only or ()) - set(known))
    if unknown:
        parser.error(f"unknown method(s) {', '.join(unknown)}; choose from {', '.join(known)}")
    methods = [m for m in every if not args.only or m.name in args.only]
    start = time.time()
    rate, counts, seconds, fallback = throughput(methods, args.rays, args.rounds)
    err = accuracy(methods, args.family_rays)
    graded = accuracy_vectors(methods, args.vector_sample)
    result = {
        "machine": machine(), "rays": args.rays, "rounds": args.rounds,
        "family_rays": args.family_rays, "seconds": time.time() - start,
        "tolerance": {"forward_bound_factor": measure.FORWARD_BOUND_FACTOR,
                      "kappa_ill": measure.KAPPA_ILL},
        "memory_ceiling": ceilings(seconds, counts),
        "methods": [{"name": m.name, "engine": m.engine, "formula": m.formula,
                     "precision": m.precision, "vectorized": m.vectorized,
                     "rays_per_second": rate[m.name], "timed_rays": counts[m.name],
                     "seconds_per_round": seconds[m.name],
                     "fallback_share": fallback.get(m.name),
                     "errors": err[m.name],
                     "vectors": graded[m.name] if graded else None} for m in methods],
    }
    print_table(methods, rate, counts, err)
    print_ceilings(result["memory_ceiling"])
    if graded:
        print_vectors(methods, graded)
    if not args.only:
        result["goals"] = goals.measured(seconds, counts, err, graded, fallback)
        print("\ngoals (ratios measured in this run: median of the per-round ratios [range]):")
        for line in goals.lines(result["goals"]):
            print(f"  {line}")
    write_atomically(args.out, json.dumps(result, indent=1))
    print(f"\nwrote {args.out} ({result['seconds']:.0f} s)")
    return result


if __name__ == "__main__":
    main()

"""Calibrating K: how far correct and incorrect implementations land, in units of u kappa.

For every sphere and plane case and each precision this evaluates four
implementations — the stable formulation and the lab's formulas, each at
binary64 (the reference, one ray at a time) and binary32 (conformance/bulk/kernels/, every
operation a binary32 operation) — and measures each root's error as a
multiple of u kappa, kappa recovered from the valid interval
(half-width = K u kappa + ulp).  `python -m bench.calibrate`
prints the table spec/13 quotes ("The value of K"): the largest multiple a stable
implementation reaches (K must exceed it with margin) and, per family, how
many cases the lab's formulas fail.
"""
import argparse
import collections
import json
import math
import sys
from pathlib import Path

import numpy as np

from conformance import suite
from conformance.files import write_atomically
from conformance.generator.tolerance import K
from conformance.operations import hits_answer as hits
from conformance.precision import BY_NAME
from conformance.suite import ACCEPTABLE, FAIL, PASS
from reference import Plane, Ray, Sphere

from conformance.bulk.kernels import intersections_naive, intersections_stable, normalize, plane_intersection

VECTORS = suite.DEFAULT_DIR


def multiples(case, precision, count, ts):
    """Each root's |t_hat - t*| / (u kappa), when the count is the exact one.

    Only roots whose tolerance is set by K u kappa count here, not those
    where the one-ulp floor is larger (subnormal results, t* = 0): K is
    measured where it matters."""
    valid = case.results[precision.name][0]
    if count != valid["count"] or count != case.expected["count"]:
        return []
    out = []
    for t, exact, (lo, hi) in zip(ts, case.expected["t"], valid["t"]):
        if lo is None or hi is None:
            continue
        half = max(exact - lo, hi - exact)
        ukappa = (half - precision.ulp(exact)) / K
        if ukappa > precision.ulp(exact) and math.isfinite(ukappa):
            out.append(abs(t - exact) / ukappa)
    return out


def _rays(cases):
    P = np.array([c.input["ray"]["origin"] for c in cases], dtype=np.float64)
    D = np.array([c.input["ray"]["direction"] for c in cases], dtype=np.float64)
    norm = np.array([c.input["ray"]["normalize"] for c in cases])
    return P, D, norm


def sphere_answers(cases):
    """{(implementation, precision): [Answer per case]}, and the binary32 cases."""
    out = collections.defaultdict(list)
    for c in cases:
        i = c.input
        ray = Ray(i["ray"]["origin"], i["ray"]["direction"], i["ray"]["normalize"])
        s = Sphere(i["sphere"]["center"], i["sphere"]["radius"])
        for name, fn in (("stable", s.intersections), ("lab", s.intersections_naive)):
            try:
                n, t1, t2 = fn(ray)
            except ArithmeticError:        # the lab's formulas may divide by an underflowed a
                n, t1, t2 = -1, -1.0, -1.0
            out[(name, "binary64")].append(hits(n, [t1, t2]))
    narrow = [c for c in cases if "binary32" in c.results]
    if narrow:
        P, D, norm = _rays(narrow)
        C = np.array([c.input["sphere"]["center"] for c in narrow])
        r = np.array([c.input["sphere"]["radius"] for c in narrow])
        with np.errstate(all="ignore"):
            P32, C32, r32 = P.astype(np.float32), C.astype(np.float32), r.astype(np.float32)
            D32 = D.astype(np.float32)
            Dn = np.where(norm[:, None], normalize(D32, np.float32), D32)
            for name, fn in (("stable", intersections_stable), ("lab", intersections_naive)):
                n, t1, t2 = fn(P32, Dn, C32, r32, np.float32)
                for k in range(len(narrow)):
                    out[(name, "binary32")].append(hits(int(n[k]), [float(t1[k]), float(t2[k])]))
    return out, narrow


def plane_answers(cases):
    out = collections.defaultdict(list)
    for c in cases:
        i = c.input
        ray = Ray(i["ray"]["origin"], i["ray"]["direction"], i["ray"]["normalize"])
        t = Plane(i["plane"]["distance"], i["plane"]["normal"]).intersection(ray)
        out[("lab", "binary64")].append(hits(0, [t]) if t < 0 else hits(1, [t]))
    narrow = [c for c in cases if "binary32" in c.results]
    if narrow:
        P, D, norm = _rays(narrow)
        N = np.array([c.input["plane"]["normal"] for c in narrow]).astype(np.float32)
        d = np.array([c.input["plane"]["distance"] for c in narrow]).astype(np.float32)
        with np.errstate(all="ignore"):
            D32 = D.astype(np.float32)
            Dn = np.where(norm[:, None], normalize(D32, np.float32), D32)
            t = plane_intersection(P.astype(np.float32), Dn, N, d, np.float32)
        for k in range(len(narrow)):
            out[("lab", "binary32")].append(hits(0, [float(t[k])]) if t[k] < 0 else hits(1, [float(t[k])]))
    return out, narrow


def calibrate(directory=VECTORS):
    """{(file, implementation, precision): {"worst": multiple, "families": {family: Counter}}}."""
    report = {}
    everything = suite.load(directory).cases.values()
    for stem, answers_of in (("sphere", sphere_answers), ("plane", plane_answers)):
        cases = [c for c in everything if c.file == stem]
        if not cases:
            continue
        answers, narrow = answers_of(cases)
        for (name, pname), rows in answers.items():
            precision = BY_NAME[pname]
            graded = cases if pname == "binary64" else narrow
            fams = collections.defaultdict(collections.Counter)
            worst, where = 0.0, None
            for case, answer in zip(graded, rows):
                verdict, _ = suite.grade(answer, case.results[pname], case)
                fams[case.family][verdict] += 1
                for m in multiples(case, precision, answer.count, answer.t):
                    if m > worst:
                        worst, where = m, case.id
            report[(stem, name, pname)] = {"worst": worst, "worst_case": where,
                                           "families": {f: dict(v) for f, v in fams.items()}}
    return report


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.calibrate",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--vectors", type=Path, default=VECTORS)
    parser.add_argument("--json", type=Path, help="also write the table as JSON here")
    args = parser.parse_args(argv)
    report = calibrate(args.vectors)
    for (stem, name, pname), row in report.items():
        total = collections.Counter()
        for counts in row["families"].values():
            total.update(counts)
        print(f"{stem:6} {name:6} {pname}: worst |t - t*| = {row['worst']:.3g} u kappa "
              f"({row['worst_case']}); pass {total[PASS]}, acceptable {total[ACCEPTABLE]}, "
              f"fail {total[FAIL]}")
        for fam, counts in sorted(row["families"].items()):
            if counts.get(FAIL):
                print(f"    {fam:22} fail {counts[FAIL]:5} of {sum(counts.values())}")
    if args.json:
        write_atomically(args.json, json.dumps({"K": K, "rows": [
            {"file": s, "implementation": n, "precision": p, **row}
            for (s, n, p), row in report.items()]}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""python -m conformance.crossval: check the vectors against trimesh and Mitsuba 3."""
import argparse
import sys
from pathlib import Path

from ..operations import OPERATIONS
from ..oracles import cases as casesmod
from ..oracles.mitsuba_oracle import llvm_available
from . import report
from .run import CrossValidation

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
# the order the report lists the files in (its committed bytes)
FILES = ("sphere", "plane", "scene", "point_at", "normal_at", "errors")

WHAT = {
    "trimesh-embree": "trimesh.ray.ray_pyembree (embreex, binary32 triangle test, binary64 "
                      "hit location) on icosphere patches and quads; every case",
    "trimesh-numpy": "trimesh.ray.ray_triangle (pure numpy, binary64) on the same stand-ins; "
                     "every case unless --numpy-every samples it",
    "mitsuba-scalar_rgb": "Mitsuba 3 scalar_rgb: `sphere` (binary64 quadratic) and `rectangle` "
                          "(Embree, binary32) via scene.ray_intersect, one ray at a time",
    "mitsuba-llvm_ad_rgb": "Mitsuba 3 llvm_ad_rgb: `sphere` (binary32 quadratic) and `rectangle` "
                           "via one vectorised scene.ray_intersect per scene",
}


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m conformance.crossval",
        description="Cross-validate the conformance vectors against two independent "
                    "oracles, trimesh ray casts and Mitsuba 3 scenes, and check the "
                    "reference implementation against the same oracles.  Each oracle is "
                    "held to a tolerance derived from its own precision and, for trimesh, "
                    "from its mesh stand-in (spec/10-cross-validation.md).  Writes a "
                    "Markdown and a JSON report; exits 1 if any disagreement is unexplained.")
    parser.add_argument("--vectors", type=Path, default=ROOT / "conformance" / "vectors",
                        help="directory of the vector files (default: %(default)s)")
    parser.add_argument("--out", type=Path, default=HERE,
                        help="directory for report.md and report.json (default: %(default)s)")
    parser.add_argument("--oracles", nargs="+", default=list(WHAT), choices=list(WHAT),
                        help="which oracles to run (default: all)")
    parser.add_argument("--numpy-every", type=int, default=1, metavar="N",
                        help="run trimesh's numpy intersector on every N-th case of each "
                             "file (default: %(default)s, every case)")
    parser.add_argument("--sample", type=int, default=0, metavar="N",
                        help="check only every N-th case of each file (0: all); a sampled "
                             "run writes its report only with --out")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    args = parser.parse_args(argv)

    oracles = list(args.oracles)
    skipped = {}
    if "mitsuba-llvm_ad_rgb" in oracles:
        ok, why = llvm_available()
        if not ok:
            oracles.remove("mitsuba-llvm_ad_rgb")
            skipped["mitsuba-llvm_ad_rgb"] = why
    cv = CrossValidation(oracles, numpy_every=args.numpy_every, quiet=args.quiet)
    files = {}
    for name in FILES:
        path = args.vectors / OPERATIONS[name].file
        if not path.exists():
            print(f"crossval: {path} does not exist (run `make vectors`)", file=sys.stderr)
            return 2
        header, cases = casesmod.load_file(path)
        files[path.name] = header.get("number_of_cases", len(cases))
        if args.sample > 1:
            cases = cases[::args.sample]
        cv.run_file(header.get("operation", name), cases)

    what = dict(WHAT)
    if args.numpy_every > 1:
        what["trimesh-numpy"] += f" (this run: every {args.numpy_every}-th case)"
    meta = {"oracles": {name: {"what": what[name], "ran": name in oracles,
                               "why": skipped.get(name, "")}
                        for name in WHAT if name in args.oracles},
            "files": files, "not_applicable": cv.not_applicable,
            "numpy_every": args.numpy_every}
    doc = report.build(cv.tally.as_dict(), meta)
    if args.sample > 1 and args.out == HERE:
        print("crossval: sampled run, report not written (give --out to keep it)")
    else:
        args.out.mkdir(parents=True, exist_ok=True)
        report.write(doc, args.out / "report.md", args.out / "report.json")
    _summary(doc)
    return 1 if doc["unexplained_disagreements"] else 0


def _summary(doc):
    totals = {}
    for checks in doc["families"].values():
        for check, row in checks.items():
            t = totals.setdefault(check, [0, 0, 0, 0])
            for i, k in enumerate(("checked", "agreed", "ambiguous", "disagreed")):
                t[i] += row[k]
    print(f"{'check':40s} {'checked':>8s} {'agreed':>8s} {'ambiguous':>10s} {'disagreed':>10s}")
    for check in sorted(totals):
        c, a, m, d = totals[check]
        print(f"{check:40s} {c:8d} {a:8d} {m:10d} {d:10d}")
    for name, info in doc["oracles"].items():
        if not info["ran"]:
            print(f"skipped {name}: {info['why']}")
    for cause, entry in doc["oracle_defects"].items():
        print(f"{cause}: " + ", ".join(f"{check} {n}" for check, n in entry["checked"].items()))
    print(f"unexplained disagreements: {len(doc['unexplained_disagreements'])}, "
          f"explained: {len(doc['explained_disagreements'])}")


if __name__ == "__main__":
    sys.exit(main())

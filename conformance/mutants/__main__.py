"""python -m conformance.mutants: which vectors catch which mutant (and that the reference passes)."""
import argparse
import sys
from collections import Counter

from .. import suite as vectors
from . import MUTANTS
from .check import catches


def main(argv=None):
    top = argparse.ArgumentParser(prog="python -m conformance.mutants",
                                  description="Grade the reference and every deliberately wrong variant "
                                              "of it against the vectors; exit 1 if the reference fails "
                                              "a case or some mutant fails none.")
    top.add_argument("--precision", default="binary64", choices=vectors.PRECISIONS)
    top.add_argument("--vectors", default=vectors.DEFAULT_DIR)
    top.add_argument("--show", type=int, default=3, metavar="N", help="catching case ids shown per mutant")
    args = top.parse_args(argv)
    suite = vectors.load(args.vectors)
    reference, caught = catches(suite, args.precision, progress=True)
    print(f"reference: {len(reference.verdicts)} cases at {args.precision}, {len(reference.failed)} failed")
    for v in reference.failed[: args.show]:
        print(f"  ! {v.case.id}: {v.reason}")
    print()
    print(f"{'mutant':<22} {'caught by':>9}  families (cases)  e.g.")
    for name, ids in caught.items():
        families = Counter(suite.cases[i].group for i in ids)
        top_families = ", ".join(f"{g} ({n})" for g, n in families.most_common(3))
        print(f"{name:<22} {len(ids):>9}  {top_families or 'NOT CAUGHT'}  {' '.join(ids[: args.show])}")
        print(f"{'':<22} {'':>9}  {MUTANTS[name].description}")
    return 0 if not reference.failed and all(caught.values()) else 1


if __name__ == "__main__":
    sys.exit(main())

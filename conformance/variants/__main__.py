"""python -m conformance.variants: grade the reference and every mutant on every case, at binary32 and
binary64; say which cases catch each, and (--record) write the table tests/test_variants.py checks."""
import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from .. import suite as vectors
from ..precision import NAMES as PRECISION_NAMES
from . import MUTANTS
from .check import catches

TABLE = Path(__file__).resolve().parent / "catching.json"
"""{mutant: {precision: {"caught_by": N, "cases": [a few catching ids]}}}, written by --record."""
RECORDED = 3   # catching cases named per mutant and precision: one from each of its top families


def named(suite, ids):
    """A few of `ids` to name: from different families, most catching first; exact cases first."""
    families = Counter(suite.cases[i].group for i in ids)
    chosen = []
    for group, _ in families.most_common(RECORDED):
        members = [i for i in ids if suite.cases[i].group == group]
        chosen.append(min(members, key=lambda i: ("exact" not in suite.cases[i].flags, i)))
    return sorted(chosen)


def load_table(path=TABLE):
    return json.loads(Path(path).read_text())


def markdown(table):
    """spec/14's table of the catalogue (tests/test_variants.py checks that the two agree)."""
    rows = ["| mutant | the mistake | the line changed, in | binary32 | binary64 |",
            "|---|---|---|---|---|"]
    for name, mutant in MUTANTS.items():
        cells = [f"equivalent" if mutant.equivalent.get(p) else f"{table[name][p]['caught_by']}"
                 for p in ("binary32", "binary64")]
        where = f"`{mutant.change.module}.{mutant.change.function}`"
        description = mutant.description.replace("|", "\\|")
        rows.append(f"| `{name}` | {description} | {where} | {cells[0]} | {cells[1]} |")
    return "\n".join(rows) + "\n"


def main(argv=None):
    top = argparse.ArgumentParser(prog="python -m conformance.variants",
                                  description="Grade the reference and every deliberately wrong variant "
                                              "of it (conformance/variants) against the vectors at each "
                                              "precision; exit 1 if the reference fails a case, a mutant "
                                              "is caught by none though not equivalent, or one said to be "
                                              "equivalent is caught.")
    top.add_argument("--precision", action="append", choices=PRECISION_NAMES,
                     help="only this precision (repeatable; default: both)")
    top.add_argument("--vectors", default=vectors.DEFAULT_DIR, help="the vector directory")
    top.add_argument("--record", action="store_true", help=f"write the catching cases to {TABLE.name}")
    top.add_argument("--markdown", action="store_true",
                     help=f"print spec/14's table from {TABLE.name} (grades nothing)")
    top.add_argument("--show", type=int, default=RECORDED, metavar="N", help="catching case ids shown")
    args = top.parse_args(argv)
    if args.markdown:
        print(markdown(load_table()["mutants"]), end="")
        return 0
    suite = vectors.load(args.vectors)
    precisions = args.precision or list(PRECISION_NAMES)
    table, ok = {name: {} for name in MUTANTS}, True
    for precision in precisions:
        reference, caught = catches(suite, precision, progress=True)
        print(f"\n== {precision}: the reference compiled for it fails {len(reference.failed)} "
              f"of {len(reference.verdicts)} cases ==")
        for v in reference.failed[: args.show]:
            print(f"  ! {v.case.id}: {v.reason}")
        ok &= not reference.failed
        print(f"{'mutant':<24} {'caught by':>9}  families (cases)  e.g.")
        for name, ids in caught.items():
            equivalent = MUTANTS[name].equivalent.get(precision)
            families = Counter(suite.cases[i].group for i in ids)
            shown = ", ".join(f"{g} ({n})" for g, n in families.most_common(3))
            verdict = shown or ("equivalent" if equivalent else "NOT CAUGHT")
            if ids and equivalent:
                verdict = "CAUGHT THOUGH SAID TO BE EQUIVALENT: " + shown
            print(f"{name:<24} {len(ids):>9}  {verdict}  {' '.join(named(suite, ids)[: args.show])}")
            print(f"{'':<24} {'':>9}  {MUTANTS[name].description}"
                  + (f"\n{'':<36}equivalent: {equivalent}" if equivalent else ""))
            ok &= bool(ids) != bool(equivalent)
            table[name][precision] = {"caught_by": len(ids), "cases": named(suite, ids)}
    if args.record:
        TABLE.write_text(json.dumps({"generator_version": suite.generator_version, "mutants": table},
                                    indent=1, sort_keys=True) + "\n")
        print(f"\nwrote {TABLE}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

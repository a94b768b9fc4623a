"""python -m conformance.variants: grade both tables of variants on every case, at binary32 and binary64.

The must-fail table (mutants.py): the reference and every mutant; each mutant must be caught.
The must-pass table (formulations.py): every formulation on every case its contract claims; each
must pass them all but its known failures, exactly those.  --record writes the tables the tests
check: catching.json (the cases that catch each mutant) and passing.json (each formulation's worst
margin to the tolerance).
"""
import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from .. import suite as vectors
from ..files import write_atomically
from ..precision import NAMES as PRECISION_NAMES
from . import FORMULATIONS, MUTANTS
from .check import answer_lines, catches, claimed, failed_ids, formulation_report, worst_margin
from .compiled import build
from .formulations import one_right_answer

HERE = Path(__file__).resolve().parent
TABLE = HERE / "catching.json"
"""{mutant: {precision: {"caught_by": N, "cases": [a few catching ids]}}}, written by --record."""
PASSING = HERE / "passing.json"
"""{formulation: {precision: {"claimed": N, "known_unfair": N, "worst_margin": x, "worst_case": id,
"differ": N}}}, written by --record ("differ": the claimed cases whose answer line is not the
reference's)."""
RECORDED = 3   # catching cases named per mutant and precision: one from each of its top families
TABLES = ("mutants", "formulations")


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
    """spec/14's table of the must-fail catalogue (tests/test_variants.py checks that the two agree)."""
    rows = ["| mutant | the mistake | the line changed, in | binary32 | binary64 |",
            "|---|---|---|---|---|"]
    for name, mutant in MUTANTS.items():
        cells = [f"equivalent" if mutant.equivalent.get(p) else f"{table[name][p]['caught_by']}"
                 for p in ("binary32", "binary64")]
        where = f"`{mutant.change.module}.{mutant.change.function}`"
        description = mutant.description.replace("|", "\\|")
        rows.append(f"| `{name}` | {description} | {where} | {cells[0]} | {cells[1]} |")
    return "\n".join(rows) + "\n"


def markdown_passing(passing):
    """spec/14's table of the must-pass catalogue, from passing.json."""
    rows = ["| formulation | what it is | claims | binary32: cases claimed, answered otherwise than "
            "the reference, failed (known), worst margin | binary64: the same |", "|---|---|---|---|---|"]
    for name, formulation in FORMULATIONS.items():
        cells = []
        for p in PRECISION_NAMES:
            row = passing[name][p]
            margin = "-" if row["worst_margin"] is None else f"{row['worst_margin']:.3g}"
            cells.append(f"{row['claimed']}, {row['differ']}, {row['known_unfair']}, {margin}")
        claims = formulation.contract.describe().replace("|", "\\|")
        description = formulation.description.replace("|", "\\|")
        rows.append(f"| `{name}` | {description} | {claims} | {cells[0]} | {cells[1]} |")
    return "\n".join(rows) + "\n"


def run_mutants(suite, precision, show, table):
    """Grade the reference and every mutant at `precision`, print, fill `table`; True when all is well."""
    reference, caught = catches(suite, precision, progress=True)
    print(f"\n== must fail, {precision}: the reference compiled for it fails {len(reference.failed)} "
          f"of {len(reference.verdicts)} cases ==")
    for v in reference.failed[:show]:
        print(f"  ! {v.case.id}: {v.reason}")
    ok = not reference.failed
    print(f"{'mutant':<24} {'caught by':>9}  families (cases)  e.g.")
    for name, ids in caught.items():
        equivalent = MUTANTS[name].equivalent.get(precision)
        families = Counter(suite.cases[i].group for i in ids)
        shown = ", ".join(f"{g} ({n})" for g, n in families.most_common(3))
        verdict = shown or ("equivalent" if equivalent else "NOT CAUGHT")
        if ids and equivalent:
            verdict = "CAUGHT THOUGH SAID TO BE EQUIVALENT: " + shown
        print(f"{name:<24} {len(ids):>9}  {verdict}  {' '.join(named(suite, ids)[:show])}")
        print(f"{'':<24} {'':>9}  {MUTANTS[name].description}"
              + (f"\n{'':<36}equivalent: {equivalent}" if equivalent else ""))
        ok &= bool(ids) != bool(equivalent)
        table[name][precision] = {"caught_by": len(ids), "cases": named(suite, ids)}
    return ok


def unfair_problems(suite, formulation, precision, failed):
    """What is wrong with `formulation`'s failures `failed` at `precision` against its table: one
    line each (none when they are exactly its known failures, each under a claim of one right answer)."""
    known = formulation.unfair(precision)
    problems = [f"FAILS {i}, inside its contract and not a known failure" for i in sorted(failed - known)]
    problems += [f"PASSES {i}, a known failure: remove it from known_unfair" for i in sorted(known - failed)]
    problems += [f"{i} is a known failure, but the suite claims no one right answer there"
                 for i in sorted(known & failed) if one_right_answer(suite.cases[i], precision) is None]
    return problems


def run_formulations(suite, precision, show, passing):
    """Grade every formulation at `precision` on the cases it claims, print, fill `passing`."""
    print(f"\n== must pass, {precision}: every formulation on every case it claims ==")
    print(f"{'formulation':<18} {'claimed':>8} {'differ':>7} {'failed':>7} {'worst margin':>13}  (case)")
    ok = True
    reference = answer_lines(build(precision).answer, suite.select(precision))
    for name, formulation in FORMULATIONS.items():
        if precision not in formulation.contract.precisions:
            continue
        cases = claimed(suite, formulation, precision)
        lines = answer_lines(formulation.answer(precision), cases)
        differ = sum(line != reference[i] for i, line in lines.items())
        report = formulation_report(suite, formulation, precision, cases, lines)
        failed = failed_ids(report)
        margin, where = worst_margin(report)
        problems = unfair_problems(suite, formulation, precision, failed) + report.problems
        shown = "-" if margin is None else f"{margin:.4g}"
        print(f"{name:<18} {len(cases):>8} {differ:>7} {len(failed):>7} {shown:>13}  ({where})")
        print(f"{'':<18} {formulation.description}; claims {formulation.contract.describe()}")
        if failed and not problems:
            families = Counter(suite.cases[i].group for i in failed)
            print(f"{'':<18} known failures, a finding: "
                  + ", ".join(f"{g} ({n})" for g, n in families.most_common()))
            print(f"{'':<18} why: {formulation.unfair_because}")
        for line in problems[:show * 4]:
            print(f"{'':<18} {line}")
        ok &= not problems
        passing[name][precision] = {"claimed": len(cases), "known_unfair": len(failed),
                                    "worst_margin": margin, "worst_case": where, "differ": differ}
    return ok


def main(argv=None):
    top = argparse.ArgumentParser(prog="python -m conformance.variants",
                                  description="Grade the variants of the reference (conformance/variants) "
                                              "against the vectors at each precision: every mutant (must "
                                              "fail) and every correct formulation (must pass).  Exit 1 if "
                                              "the reference fails a case, a mutant is caught by none though "
                                              "not equivalent, one said to be equivalent is caught, or a "
                                              "formulation's failures are not exactly its known ones.")
    top.add_argument("--table", choices=TABLES, action="append",
                     help="only this table (repeatable; default: both)")
    top.add_argument("--precision", action="append", choices=PRECISION_NAMES,
                     help="only this precision (repeatable; default: both)")
    top.add_argument("--vectors", default=vectors.DEFAULT_DIR, help="the vector directory")
    top.add_argument("--record", action="store_true",
                     help=f"write the tables graded: {TABLE.name} (mutants), {PASSING.name} (formulations); "
                          f"needs both precisions")
    top.add_argument("--markdown", action="store_true",
                     help=f"print spec/14's two tables from {TABLE.name} and {PASSING.name} (grades nothing)")
    top.add_argument("--show", type=int, default=RECORDED, metavar="N", help="catching case ids shown")
    args = top.parse_args(argv)
    if args.markdown:
        print(markdown(load_table()["mutants"]) + "\n" + markdown_passing(load_table(PASSING)["formulations"]),
              end="")
        return 0
    tables, precisions = args.table or list(TABLES), args.precision or list(PRECISION_NAMES)
    if args.record and len(set(precisions)) < len(PRECISION_NAMES):
        top.error("--record writes a table at both precisions: give no --precision")
    suite = vectors.load(args.vectors)
    table, passing, ok = {name: {} for name in MUTANTS}, {name: {} for name in FORMULATIONS}, True
    for precision in precisions:
        if "mutants" in tables:
            ok &= run_mutants(suite, precision, args.show, table)
        if "formulations" in tables:
            ok &= run_formulations(suite, precision, args.show, passing)
    if args.record:
        for path, key, value in ((TABLE, "mutants", table), (PASSING, "formulations", passing)):
            if key not in tables:
                continue
            write_atomically(path, json.dumps({"generator_version": suite.generator_version, key: value},
                                              indent=1, sort_keys=True) + "\n")
            print(f"wrote {path}")
    print("\nAS REQUIRED: " + "; ".join(
        {"mutants": "every mutant caught", "formulations": "every formulation passes its contract"}[t]
        for t in dict.fromkeys(tables)) if ok else "\nNOT AS REQUIRED (see above).")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

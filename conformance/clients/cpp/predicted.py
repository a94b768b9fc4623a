"""Did the lab's C++ build fail exactly where spec/05 predicts?  python predicted.py LAB_REPORT.json

spec/05-sphere.md, 'Where the lab's formulas lose accuracy', names three
cancellations and one range problem.  Each maps to vector families below.
The lab's build must fail in every one of them (otherwise the tolerances do
not discriminate) and nowhere else (otherwise either the build or a
tolerance is wrong).  Exit status 0 when both hold.
"""
import json
import sys

PREDICTED = {
    # family (file/family, as the report's rows): the spec's reason
    "sphere/far-sphere": "problem 1: b^2 - 4ac cancels for a far sphere",
    "sphere/far-from-origin": "problem 2: c and P.D - D.C cancel far from the world origin",
    "sphere/near-surface": "problem 3: -b + sqrt(disc) cancels for an origin near the surface",
    "sphere/huge-direction": "range: a = D.D overflows",
    "sphere/tiny-direction": "range: a = D.D underflows",
}


def check(report):
    """(ok, lines): the comparison of the report's failing families with PREDICTED."""
    rows = report["families"]
    failing = {group for group, row in rows.items() if row["fail"]}
    unexpected = sorted(failing - set(PREDICTED))
    missing = sorted(g for g in PREDICTED if g in rows and g not in failing)
    absent = sorted(g for g in PREDICTED if g not in rows)
    lines = []
    for group in sorted(PREDICTED):
        row = rows.get(group)
        state = "no such family in the vectors" if row is None else \
            f"{row['fail']} of {row['cases']} failed" + ("" if row["fail"] else "  <-- predicted, but passed")
        lines.append(f"  predicted  {group:<28} {state}   ({PREDICTED[group]})")
    for group in unexpected:
        lines.append(f"  UNEXPECTED {group:<28} {rows[group]['fail']} of {rows[group]['cases']} failed")
    ok = not unexpected and not missing and not absent
    return ok, lines


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        report = json.load(f)
    ok, lines = check(report)
    print("The lab's formulas against spec/05's prediction:")
    print("\n".join(lines))
    print("AS PREDICTED: the lab's build fails in every predicted family and nowhere else." if ok else
          "NOT AS PREDICTED (see above).")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

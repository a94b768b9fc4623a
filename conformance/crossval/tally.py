"""Counting verdicts per family and per check, deterministically."""
import math
from collections import Counter, defaultdict

from ..oracles.outcomes import AGREED, AMBIGUOUS, DISAGREED, ORACLE_DEFECT


class Tally:
    """verdicts[(family, check)] -> counts, worst multiple, causes, disagreements, and the
    cases whose oracle answer is a defect of the oracle (with its cause)."""

    def __init__(self):
        self.rows = defaultdict(lambda: {"checked": 0, AGREED: 0, AMBIGUOUS: 0, DISAGREED: 0,
                                         ORACLE_DEFECT: 0,
                                         "worst_multiple": 0.0, "worst_case": None,
                                         "causes": Counter(), "disagreements": [],
                                         "defects": []})

    def add(self, family, check, case_id, verdict, multiple=None, causes=()):
        row = self.rows[(family, check)]
        row["checked"] += 1
        row[verdict] += 1
        if verdict == AGREED and multiple is not None and multiple > row["worst_multiple"]:
            row["worst_multiple"], row["worst_case"] = multiple, case_id
        if verdict == AMBIGUOUS:
            for cause in (causes or ["(no cause recorded)"]):
                row["causes"][cause] += 1
        if verdict == DISAGREED:
            row["disagreements"].append({"id": case_id, "multiple": _sig(multiple),
                                         "causes": list(causes)})
        if verdict == ORACLE_DEFECT:
            row["defects"].append({"id": case_id, "causes": list(causes)})

    def as_dict(self):
        out = {}
        for (family, check), row in sorted(self.rows.items()):
            out.setdefault(family, {})[check] = {
                "checked": row["checked"], AGREED: row[AGREED], AMBIGUOUS: row[AMBIGUOUS],
                DISAGREED: row[DISAGREED], ORACLE_DEFECT: row[ORACLE_DEFECT],
                "worst_multiple": _sig(row["worst_multiple"]), "worst_case": row["worst_case"],
                "ambiguous_causes": dict(sorted(row["causes"].items())),
                "disagreements": sorted(row["disagreements"], key=lambda d: d["id"]),
                "oracle_defects": sorted(row["defects"], key=lambda d: d["id"]),
            }
        return out


def _sig(x, digits=3):
    """x to `digits` significant digits: stable across machines and runs."""
    if x is None or not math.isfinite(x):
        return None if x is None else str(float(x))
    return float(f"{x:.{digits}g}")

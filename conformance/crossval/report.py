"""The cross-validation report: Markdown for people, JSON for machines.

Both are committed, so both are deterministic: no timings, no dates, no
paths of the machine; error multiples are rounded to three digits.
"""
import json

from ..files import write_atomically
from .explanations import EXPLAINED, ORACLE_DEFECTS, REGRESSIONS

ORACLE_ORDER = ("trimesh-embree", "trimesh-numpy", "mitsuba-scalar_rgb", "mitsuba-llvm_ad_rgb")


def build(families, meta):
    """The JSON document: meta, per family per check, disagreements explained, and the
    oracle defects counted per documented cause and check."""
    unexplained, explained, defects = [], [], {}
    for family, checks in families.items():
        for check, row in checks.items():
            for d in row.get("oracle_defects", []):
                for cause in d["causes"]:
                    if cause not in ORACLE_DEFECTS:
                        unexplained.append({"family": family, "check": check, "id": d["id"],
                                            "multiple": None, "causes": [
                                                f"undocumented oracle defect: {cause}"]})
                        continue
                    entry = defects.setdefault(cause, {"explanation": ORACLE_DEFECTS[cause],
                                                       "checked": {}})
                    entry["checked"][check] = entry["checked"].get(check, 0) + 1
            for d in row["disagreements"]:
                entry = {"family": family, "check": check, **d}
                if d["id"] in EXPLAINED:
                    entry["explanation"] = EXPLAINED[d["id"]]
                    explained.append(entry)
                else:
                    unexplained.append(entry)
    return {"format": "scenery-crossval", "format_version": 1, **meta,
            "families": families, "explained_disagreements": explained,
            "unexplained_disagreements": unexplained, "regressions": REGRESSIONS,
            "oracle_defects": {cause: {"explanation": e["explanation"],
                                       "checked": dict(sorted(e["checked"].items()))}
                               for cause, e in sorted(defects.items())}}


def _checks(families):
    names = set()
    for checks in families.values():
        names |= set(checks)
    def key(name):
        base = name.split("~")[-1].split(":")[0]
        rank = ORACLE_ORDER.index(base) if base in ORACLE_ORDER else 99
        return (name.startswith("reference~"), ":" in name, rank, name)
    return sorted(names, key=key)


def _cell(row):
    if row is None:
        return "—"
    worst = f"{row['worst_multiple']:.3g}" if row["agreed"] else "—"
    defects = f" + {row['oracle_defect']} oracle defect" if row.get("oracle_defect") else ""
    return (f"{row['checked']} / {row['agreed']} / {row['ambiguous']} / **{row['disagreed']}** / "
            f"{worst}{defects}")


def markdown(doc):
    fam = doc["families"]
    out = ["# Cross-validation report", "",
           "Written by `make crossval` (`python -m conformance.crossval`); "
           "spec/10-cross-validation.md explains every number.  Each cell is "
           "*checked / agreed / ambiguous / **disagreed** / worst error as a "
           "multiple of the oracle's tolerance* (over the agreed cases).  "
           "*Ambiguous* means the oracle's own error can change the verdict "
           "(the causes are listed below); such a case still had to match one "
           "of the outcomes the oracle can produce.  *+ n oracle defect* counts "
           "the checked cases whose oracle answer is a bug of the oracle's own "
           "(listed below): they witness nothing.", ""]
    out += ["## What ran", ""]
    for name, info in doc["oracles"].items():
        out.append(f"* **{name}** — {info['what']}" + ("" if info["ran"] else
                                                       f" — **skipped**: {info['why']}"))
    out += ["", "Vector files: " + ", ".join(f"`{f}` ({n} cases)" for f, n in doc["files"].items()),
            ""]
    checks = _checks(fam)
    groups = [("Oracles against the vectors' expected t", [c for c in checks
                                                          if "~" not in c and ":" not in c]),
              ("Mitsuba's hit point and normal against the vectors'", [c for c in checks
                                                                       if "~" not in c and ":" in c]),
              ("The reference (binary64) against the oracles", [c for c in checks if "~" in c])]
    for title, names in groups:
        if not names:
            continue
        out += [f"## {title}", ""]
        out.append("| family | " + " | ".join(names) + " |")
        out.append("|---|" + "---|" * len(names))
        for family in sorted(fam):
            cells = [_cell(fam[family].get(n)) for n in names]
            if all(c == "—" for c in cells):
                continue
            out.append(f"| {family} | " + " | ".join(cells) + " |")
        totals = []
        for n in names:
            rows = [fam[f][n] for f in fam if n in fam[f]]
            t = {k: sum(r.get(k, 0) for r in rows)
                 for k in ("checked", "agreed", "ambiguous", "disagreed", "oracle_defect")}
            t["worst_multiple"] = max((r["worst_multiple"] for r in rows if r["agreed"]), default=0.0)
            totals.append(_cell(t))
        out.append("| **all** | " + " | ".join(totals) + " |")
        out.append("")
    out += ["## Not applicable", ""]
    for what, info in sorted(doc["not_applicable"].items()):
        out.append(f"* `{what}`: {info['cases']} cases — {info['why']}")
    out += ["", "## Why cases are ambiguous", "",
            "Counts over all families, per check (a case may have several causes).", ""]
    for n in checks:
        causes = {}
        for f in fam:
            for cause, k in fam[f].get(n, {}).get("ambiguous_causes", {}).items():
                causes[cause] = causes.get(cause, 0) + k
        if causes:
            out.append(f"* **{n}**: " + "; ".join(f"{c} ({k})" for c, k in sorted(causes.items())))
    out += ["", "## Disagreements", ""]
    if not doc["explained_disagreements"] and not doc["unexplained_disagreements"]:
        out.append("None: every case agreed with every oracle, or was ambiguous at its precision.")
    for d in doc["explained_disagreements"]:
        out.append(f"* `{d['id']}` ({d['check']}): {d['explanation']}")
    for d in doc["unexplained_disagreements"]:
        out.append(f"* **unexplained** `{d['id']}` ({d['check']}, multiple {d['multiple']}): "
                   + "; ".join(d["causes"]))
    out += ["", "## Oracle defects", ""]
    if not doc["oracle_defects"]:
        out.append("None: no oracle answer was its own defect.")
    for cause, entry in doc["oracle_defects"].items():
        out += [f"**{cause}** — {entry['explanation']}", "",
                "Cases per check: " + ", ".join(f"{check} {n}" for check, n
                                                 in entry["checked"].items()) + ".", ""]
        out += _defect_cases(fam, cause)
    out += ["", "## Regressions", ""]
    if doc["regressions"]:
        for r in doc["regressions"]:
            out.append(f"* `{r['id']}`: {r['finding']}")
    else:
        out.append("No vector, generator or reference bug was found by the oracles.")
    return "\n".join(out) + "\n"


def _defect_cases(families, cause):
    """One line per family and set of checks: the case numbers whose answer was `cause`."""
    groups = {}
    for family, checks in sorted(families.items()):
        by_case = {}
        for check, row in checks.items():
            for d in row.get("oracle_defects", []):
                if cause in d["causes"]:
                    by_case.setdefault(d["id"], []).append(check)
        for case_id, names in sorted(by_case.items()):
            key = (family, ", ".join(sorted(names, key=lambda n: (n.startswith("reference~"), n))))
            groups.setdefault(key, []).append(case_id.rsplit("/", 1)[-1])
    return [f"* `{family}` ({names}): " + " ".join(numbers)
            for (family, names), numbers in groups.items()]


def write(doc, md_path, json_path):
    write_atomically(json_path, json.dumps(doc, indent=1, sort_keys=True) + "\n")
    write_atomically(md_path, markdown(doc))

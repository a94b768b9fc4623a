"""The last step of `make`: one screen on what the main job produced (python -m tools.summary).

Reads only what the earlier steps wrote — the vector headers, the
cross-validation report, the C++ clients' grades, the benchmark's goal
ratios and the generator's goal — and says where each fuller account is.  A missing input is said,
not guessed.
"""
import json
import sys
from pathlib import Path

from bench import goals

ROOT = Path(__file__).resolve().parent.parent
VECTORS = ROOT / "conformance" / "vectors"
CROSSVAL = ROOT / "conformance" / "crossval" / "report.json"
CPP = ROOT / "build" / "cpp"
BENCH = ROOT / "build" / "bench" / "results.json"
GENERATOR = ROOT / "build" / "bench" / "generator.json"


def load(path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None


def vectors():
    headers = {p.name: load(p) for p in sorted(VECTORS.glob("*.json"))}
    total = sum(h["number_of_cases"] for h in headers.values())
    version = {h["generator_version"] for h in headers.values()}
    print(f"vectors     {total} cases, generator {', '.join(sorted(version))}: "
          + ", ".join(f"{name} {h['number_of_cases']}" for name, h in headers.items()))


def crossval():
    report = load(CROSSVAL)
    if report is None:
        print("crossval    no report (run `make crossval`)")
        return
    totals = {}
    for per_oracle in report["families"].values():
        for oracle, cell in per_oracle.items():
            if ":" in oracle:   # point and normal checks are reported beside t
                continue
            t = totals.setdefault(oracle, [0, 0, 0, 0])
            for i, key in enumerate(("checked", "agreed", "ambiguous", "disagreed")):
                t[i] += cell[key]
    unexplained = len(report["unexplained_disagreements"])
    print(f"crossval    {unexplained} unexplained disagreements "
          f"(conformance/crossval/report.md); checked / agreed / ambiguous / disagreed:")
    for oracle, (checked, agreed, ambiguous, disagreed) in sorted(totals.items()):
        print(f"              {oracle:30} {checked:6} {agreed:6} {ambiguous:6} {disagreed:6}")


def cpp():
    for build in ("stable", "lab"):
        report = load(CPP / f"{build}-report.json")
        if report is None:
            print(f"C++ {build:7} not graded (run `make check-cpp`)")
            continue
        fam = report["families"].values()
        n = {k: sum(f[k] for f in fam) for k in ("cases", "pass", "acceptable", "fail")}
        failing = sorted(name for name, f in report["families"].items() if f["fail"])
        print(f"C++ {build:7} {report['precision']}: {n['pass']} pass, {n['acceptable']} acceptable, "
              f"{n['fail']} fail of {n['cases']}" + (f" (in {len(failing)} families)" if failing else ""))


def _goals(path, label, absent, heading):
    """The goals a benchmark's results file records, each met or missed, under `heading`."""
    results = load(path)
    if results is None or "goals" not in results:
        print(f"{label:<11} {absent}")
        return
    print(f"{label:<11} {heading}")
    for line in goals.lines(results["goals"]):
        print(f"              {line}")


def bench():
    _goals(BENCH, "speed", "no benchmark results of every method (run `make report`)",
           "the benchmark's goals, measured in one run (build/report/, spec/12-numerics.md):")


def generator():
    _goals(GENERATOR, "generator", "no timing of the generator (run `make bench`)",
           "its goal, timed beside the path it replaced (python -m bench.generator, "
           "spec/14-findings.md):")


def main():
    print("== scenery: summary of `make` ==")
    vectors()
    crossval()
    cpp()
    bench()
    generator()
    return 0


if __name__ == "__main__":
    sys.exit(main())

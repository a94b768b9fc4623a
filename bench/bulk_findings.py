"""What the bulk checker finds in the project's own kernels on many fresh cases (spec/14).

    python -m bench.bulk_findings [--count 10000000] [--workers 2]
                                  [--json spec/figures/bulk/findings.json]
    python -m bench.bulk_findings --markdown      # the table spec/14 quotes, from the JSON

Every kernel of bench/bulk_kernels.py — the lab's quadratic, the stable formulation and the
rounds-once one (spec/05, spec/15) at binary32 and binary64, the stable plane — soaked on
`--count` fresh bulk cases of the random families (the lab's kernels on a tenth of them:
LAB_SHARE) (conformance/bulk/soak.py: a LocalCluster
of `--workers` processes, shards of 2^20 serials), each graded exactly.  The JSON keeps,
per run, the cases, the failures and acceptable answers, the failures per million, and the
errors in ulps of the answers measured (max, p99, median, as the report gives them); the
table in spec/14 is rendered from it (tests/test_bulk_findings.py checks that it is).  It
takes minutes per 10^7 cases on two cores: not part of `make`.
"""
import argparse
import json
import sys
import time
from pathlib import Path

from conformance.files import write_atomically

ROOT = Path(__file__).resolve().parent.parent
JSON = ROOT / "spec" / "figures" / "bulk" / "findings.json"
RUNS = (("sphere/random", "binary32", "lab32"), ("sphere/random", "binary32", "stable32"),
        ("sphere/random", "binary32", "rounded32"), ("sphere/random", "binary64", "lab64"),
        ("sphere/random", "binary64", "stable64"), ("sphere/random", "binary64", "rounded64"),
        ("plane/random", "binary32", "plane32"), ("plane/random", "binary64", "plane64"))
"""(family, precision, kernel of bench.bulk_kernels), in the table's order."""
SHARD = 1 << 20
LAB_SHARE = 10
"""The lab's kernels run on a tenth of the cases: they fail about one case in ten, and each
failure is graded by the runner itself (its hints in exact arithmetic, about a millisecond)."""
KERNELS = {"lab": "the lab's quadratic (Dr.Jit)", "stable": "stable (Dr.Jit)",
           "rounded": "rounds once (Dr.Jit)", "plane": "stable plane (numpy)"}


def run(family, precision, kernel, count, seed, workers):
    """One run's record: the soak's report of `kernel` on `count` cases, summarized."""
    from conformance.bulk import soak
    start = time.perf_counter()
    report = soak.soak(family, count, seed, f"bench.bulk_kernels:{kernel}", precision,
                       shards=max(1, count // SHARD), workers=workers, progress=False)
    seconds = time.perf_counter() - start
    row = report.as_dict()["families"][family]
    return {"family": family, "precision": precision, "kernel": kernel, "seed": seed,
            "cases": row["cases"], "failed": row["fail"], "acceptable": row["acceptable"],
            "failures_per_million": 1e6 * row["fail"] / row["cases"],
            "ulps": {k: row["ulps"][k] for k in ("answers", "max", "p99", "median")},
            "seconds": round(seconds, 1)}


def markdown(data):
    """The table spec/14 quotes: one row per run, from the JSON."""
    out = ["| family | precision | kernel | cases | failed | per million | acceptable | "
           "ulps max | p99 | median |", "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in data["runs"]:
        u = r["ulps"]
        kind = KERNELS[r["kernel"].rstrip("0123456789")]
        out.append(f"| `{r['family']}` | {r['precision']} | {kind} | {r['cases']:,} | "
                   f"{r['failed']:,} | {r['failures_per_million']:,.1f} | {r['acceptable']:,} | "
                   f"{_ulps(u['max'])} | {_ulps(u['p99'])} | {_ulps(u['median'])} |")
    return "\n".join(out)


def _ulps(x):
    return "–" if x is None else f"{x:.3g}"


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.bulk_findings",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=10_000_000, help="cases per run")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=JSON)
    parser.add_argument("--markdown", action="store_true",
                        help="print the table from the JSON, measuring nothing")
    args = parser.parse_args(argv)
    if args.markdown:
        print(markdown(json.loads(args.json.read_text())))
        return 0
    runs = []
    for family, precision, kernel in RUNS:
        count = args.count // LAB_SHARE if kernel.startswith("lab") else args.count
        runs.append(run(family, precision, kernel, count, args.seed, args.workers))
        r = runs[-1]
        print(f"{family} {precision} {kernel}: {r['cases']} cases, {r['failed']} failed, "
              f"{r['acceptable']} acceptable, {r['seconds']} s", flush=True)
    write_atomically(args.json, json.dumps({"count": args.count, "runs": runs}, indent=1) + "\n")
    print(markdown({"runs": runs}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

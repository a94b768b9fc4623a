"""What the bulk checker finds in the project's own kernels on many fresh cases (spec/14).

    python -m bench.bulk_findings [--count 100000000] [--workers 2] [--seed 2026]
                                  [--only FAMILY ...] [--kernels KERNEL ...]
                                  [--json spec/figures/bulk/findings.json]
    python -m bench.bulk_findings --markdown      # the table spec/14 quotes, from the JSON

RUNS is the table of what is graded: one row per (family, precision, kernel), a kernel a name
of bench/bulk_kernels.py or a "module:function"; SHARE gives each family's cases as a share of
`--count` (the random families all of it; the others draw a good part of their cases through
the exact generator, about a millisecond each, and scene/room has no fast path at all).  The
rows of one family and precision are soaked together (conformance/bulk/soak.py,
soak_kernels: each shard of 2^20 serials drawn once, on a LocalCluster of `--workers`
processes, then answered and graded by each kernel), their failures counted on arrays and
only the worst KEEP graded one by one by the runner (counted=True: the lab's kernels fail
about one case in ten).  The JSON keeps per row the cases, the failures and acceptable
answers, the failures per million, the errors in ulps of the answers measured (max, p99,
median, as the report gives them), the failures by how they fail (grade.failure_kinds: the
count, or a t, ...), the worst failures' reasons, and the seconds (the CPU
seconds the workers spent drawing the block and answering and grading it, and the block's
wall time); the table in
spec/14 is rendered from it (tests/test_bulk_findings.py checks that it is).

`--only` and `--kernels` run a subset of RUNS (families, kernels as RUNS names them); the rows
they run replace theirs in the JSON, the others are kept.  A --count of 10^8 takes about half
an hour to forty minutes on two quiet cores (projected from runs of 10^6): not part of
`make`.
"""
import argparse
import contextlib
import json
import sys
import time
from pathlib import Path

from conformance.files import write_atomically

ROOT = Path(__file__).resolve().parent.parent
JSON = ROOT / "spec" / "figures" / "bulk" / "findings.json"
RUNS = (
    ("sphere/random", "binary32", "lab32"),
    ("sphere/random", "binary32", "stable32"),
    ("sphere/random", "binary32", "rounded32"),
    ("sphere/random", "binary32", "mitsuba32"),
    ("sphere/random", "binary64", "lab64"),
    ("sphere/random", "binary64", "stable64"),
    ("sphere/random", "binary64", "rounded64"),
    ("plane/random", "binary32", "plane32"),
    ("plane/random", "binary64", "plane64"),
    ("plane/beam", "binary32", "plane32"),
    ("plane/beam", "binary32", "embree32"),
    ("sphere/far-sphere", "binary32", "lab32"),
    ("sphere/far-sphere", "binary32", "stable32"),
    ("sphere/far-sphere", "binary32", "rounded32"),
    ("sphere/far-sphere", "binary32", "mitsuba32"),
    ("sphere/far-sphere", "binary64", "lab64"),
    ("sphere/far-sphere", "binary64", "stable64"),
    ("sphere/far-sphere", "binary64", "rounded64"),
    ("sphere/grazing", "binary32", "lab32"),
    ("sphere/grazing", "binary32", "stable32"),
    ("sphere/grazing", "binary32", "rounded32"),
    ("sphere/grazing", "binary64", "lab64"),
    ("sphere/grazing", "binary64", "stable64"),
    ("sphere/grazing", "binary64", "rounded64"),
    ("sphere/just-missing", "binary32", "lab32"),
    ("sphere/just-missing", "binary32", "stable32"),
    ("sphere/just-missing", "binary32", "rounded32"),
    ("sphere/just-missing", "binary64", "lab64"),
    ("sphere/just-missing", "binary64", "stable64"),
    ("sphere/just-missing", "binary64", "rounded64"),
    ("scene/room", "binary32", "scene32"),
    ("scene/room", "binary64", "scene64"),
)
"""(family, precision, kernel: a name in bench.bulk_kernels or a "module:function"), in the
table's order; the rows of a family and precision share their cases.  A kernel more is a row
per family and precision it answers (and its table name in KERNELS); a family more, its
share in SHARE too."""
SHARE = {"sphere/random": 1, "plane/random": 1, "sphere/far-sphere": 250,
         "sphere/grazing": 250, "sphere/just-missing": 250, "scene/room": 10_000,
         "plane/beam": 100}
"""A family's cases are `--count` // SHARE[family]: the random families draw at a few
microseconds a case (the fast path), the other sphere families at a few hundred (a good part
of their cases is built by the exact generator), scene/room at a few milliseconds (no fast
path): at --count 10^8, each of those takes a few minutes."""
KERNELS = {"lab": "the lab's quadratic (Dr.Jit)", "stable": "stable (Dr.Jit)",
           "rounded": "rounds once (Dr.Jit)", "plane": "stable plane (numpy)",
           "scene": "stable scene (Dr.Jit, numpy)",
           "mitsuba": "Mitsuba 3 `llvm_ad_rgb` sphere, its own two-root step (Dr.Jit)",
           "embree": "Embree through trimesh (`ray_pyembree`)"}
"""The table's name of a kernel, by its name without the precision's digits."""
SHARD = 1 << 20
KEEP = 10
"""The worst failures graded one by one by the runner, per row (their reasons in the JSON)."""
REASONS = 3
"""The worst failures' reasons the JSON keeps per row."""


def kernel_name(kernel):
    """The "module:function" of a RUNS kernel."""
    return kernel if ":" in kernel else f"bench.bulk_kernels:{kernel}"


def blocks(runs):
    """{(family, precision): [kernel, ...]} of `runs`, in their order: what is soaked together."""
    out = {}
    for family, precision, kernel in runs:
        out.setdefault((family, precision), []).append(kernel)
    return out


def cases_of(family, count):
    """The cases a run of `family` grades at `--count` `count`."""
    if family not in SHARE:
        raise ValueError(f"family {family!r}: no share of --count in SHARE")
    return max(1, count // SHARE[family])


def soak_block(family, precision, kernels, count, seed, workers, client=None):
    """The rows of `kernels` soaked together on the cases of `family` at `precision` that a
    `--count` of `count` gives it (cases_of), on `client` (a distributed.Client; None: a
    LocalCluster of `workers`, 0 none)."""
    from conformance.bulk import soak
    start, cases = time.perf_counter(), cases_of(family, count)
    soaked = soak.soak_kernels(family, cases, seed, [kernel_name(k) for k in kernels], precision,
                               shards=max(2 * max(workers, 1), -(-cases // SHARD)),
                               scheduler=client, workers=workers, progress=True, keep=KEEP,
                               counted=True)   # the progress line: on a terminal alone
    wall = time.perf_counter() - start
    return [row(family, precision, kernel, count, seed, report, seconds, soaked.draw_seconds, wall,
                failed_as)
            for kernel, report, seconds, failed_as in zip(kernels, soaked.reports,
                                                         soaked.kernel_seconds, soaked.failed_as)]


def row(family, precision, kernel, count, seed, report, seconds, draw_seconds, wall, failed_as):
    """One row of the JSON: the report of `kernel`, summarized (`count`: the --count)."""
    data = report.as_dict()
    family_row = data["families"].get(family, {"cases": 0, "fail": 0, "acceptable": 0,
                                                "ulps": {"answers": 0, "max": None,
                                                         "p99": None, "median": None}})
    cases = family_row["cases"]
    return {"family": family, "precision": precision, "kernel": kernel, "seed": seed,
            "count": count, "cases": cases, "skipped": data["skipped"],
            "failed": family_row["fail"], "acceptable": family_row["acceptable"],
            "failures_per_million": 1e6 * family_row["fail"] / cases if cases else 0.0,
            "ulps": {k: family_row["ulps"][k] for k in ("answers", "max", "p99", "median")},
            "failed_as": failed_as,
            "worst": [{"id": f["id"], "reason": f["reason"]} for f in data["failures"][:REASONS]],
            "seconds": {"answer_and_grade_cpu": round(seconds, 1),
                        "draw_cpu": round(draw_seconds, 1), "wall": round(wall, 1)}}


@contextlib.contextmanager
def _cluster(workers):
    """A Client of one LocalCluster of `workers` processes for every block (its start, a few
    seconds, paid once); None for 0 workers (every shard in this process)."""
    if not workers:
        yield None
        return
    from distributed import Client

    from conformance.bulk import soak
    with soak.local_cluster(workers) as cluster, Client(cluster) as client:
        yield client


def markdown(data):
    """The table spec/14 quotes: one row per run, from the JSON."""
    out = ["| family | precision | kernel | cases | failed | per million | acceptable | "
           "ulps max | p99 | median |", "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in data["runs"]:
        u = r["ulps"]
        out.append(f"| `{r['family']}` | {r['precision']} | {label(r['kernel'])} | "
                   f"{r['cases']:,} | {r['failed']:,} | {r['failures_per_million']:,.1f} | "
                   f"{r['acceptable']:,} | {_ulps(u['max'])} | {_ulps(u['p99'])} | "
                   f"{_ulps(u['median'])} |")
    return "\n".join(out)


def label(kernel):
    """The table's name of a RUNS kernel (KERNELS), or the kernel's own name."""
    return KERNELS.get(kernel.rsplit(":", 1)[-1].rstrip("0123456789"), f"`{kernel}`")


def _ulps(x):
    return "–" if x is None else f"{x:.3g}"


def selected(only=None, kernels=None):
    """The rows of RUNS of the families `only` and the kernels `kernels` (None: all); a name
    that is in no row is a ValueError naming it."""
    for name, given, column in (("--only", only, 0), ("--kernels", kernels, 2)):
        unknown = sorted(set(given or ()) - {r[column] for r in RUNS})
        if unknown:
            raise ValueError(f"{name}: {', '.join(unknown)} in no row of RUNS "
                             f"(one of: {', '.join(dict.fromkeys(r[column] for r in RUNS))})")
    return [r for r in RUNS if (not only or r[0] in only) and (not kernels or r[2] in kernels)]


def merged(old, new):
    """The JSON's runs: `new` rows replacing theirs in `old`, in RUNS' order (a row of `old`
    no longer in RUNS is dropped)."""
    key = lambda r: (r["family"], r["precision"], r["kernel"])
    by_key = {key(r): r for r in old}
    by_key.update({key(r): r for r in new})
    return [by_key[k] for k in RUNS if k in by_key]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.bulk_findings",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=100_000_000,
                        help="cases of the random families (the others: SHARE of it)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--only", nargs="+", metavar="FAMILY", help="run these families' rows alone")
    parser.add_argument("--kernels", nargs="+", metavar="KERNEL",
                        help="run these kernels' rows alone (as RUNS names them)")
    parser.add_argument("--json", type=Path, default=JSON)
    parser.add_argument("--markdown", action="store_true",
                        help="print the table from the JSON, measuring nothing")
    args = parser.parse_args(argv)
    if args.markdown:
        print(markdown(json.loads(args.json.read_text())))
        return 0
    if args.count < 1:
        parser.error(f"--count: expected at least 1 case, got {args.count}")
    try:
        runs = selected(args.only, args.kernels)
    except ValueError as exc:
        parser.error(str(exc))
    done = []
    with _cluster(args.workers) as client:
        for (family, precision), kernels in blocks(runs).items():
            done += soak_block(family, precision, kernels, args.count, args.seed, args.workers,
                               client)
            for r in done[-len(kernels):]:
                seconds = r["seconds"]
                print(f"{family} {precision} {r['kernel']}: {r['cases']} cases, {r['failed']} "
                      f"failed, {r['acceptable']} acceptable, {seconds['answer_and_grade_cpu']} "
                      f"CPU s (the block: {seconds['draw_cpu']} CPU s drawing, "
                      f"{seconds['wall']} s wall)", flush=True)
    partial = args.only or args.kernels
    old = json.loads(args.json.read_text())["runs"] if partial and args.json.exists() else []
    data = {"runs": merged(old, done)}
    write_atomically(args.json, json.dumps(data, indent=1) + "\n")
    print(markdown(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())

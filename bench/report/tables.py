"""The report's tables, as Markdown."""
from .. import goals
from ..measure import number, per_second
from .front import FLOOR, fronts


def main_table(results):
    fams = list(next(iter(results["methods"]))["errors"])
    head = ("| method | engine | precision | rays/s | "
            + " | ".join(f"{f}<br>max / median / p99 ulp, within tol." for f in fams) + " |")
    rows = [head, "|" + "---|" * (4 + len(fams))]
    for m in results["methods"]:
        cells = []
        for f in fams:
            s = m["errors"][f]
            mark = " ✗" if s["wrong_verdict"] else ""
            within = f"{100 * s['within_tolerance']:.3g} %"
            cells.append(f"all wrong ✗, {within}" if s["max_ulps"] is None and s["wrong_verdict"]
                         else f"{number(s['max_ulps'])} / {number(s['median_ulps'])} / "
                              f"{number(s['p99_ulps'])}{mark}, {within}")
        rows.append(f"| `{m['name']}` | {m['engine']} | {m['precision']} | "
                    f"{per_second(m['rays_per_second'])} | " + " | ".join(cells) + " |")
    return "\n".join(rows) + (
        "\n\n✗: some hit/miss verdicts wrong; ulps are over the rays both the method and "
        "the exact roots call a hit.  Within tolerance: |t̂ − t| ≤ "
        f"({results['tolerance']['forward_bound_factor']} κ + 1) u |t| with κ the root's "
        "condition number, "
        "or both miss.\n")


def vectors_table(results):
    graded = [m for m in results["methods"] if m.get("vectors")]
    if not graded:
        return "(no conformance vectors were found)\n"
    fams = sorted(k for k in graded[0]["vectors"] if k != "all")
    rows = ["| method | cases | valid | acceptable | fail | max ulp (regular) | "
            + " | ".join(fams) + " |", "|" + "---|" * (6 + len(fams))]
    for m in graded:
        a = m["vectors"]["all"]
        cells = [f"{100 * m['vectors'][f]['fail']:.3g}" if f in m["vectors"] else ""
                 for f in fams]
        rows.append(f"| `{m['name']}` | {a['n']} | {100 * a['valid']:.1f}% | "
                    f"{100 * a['acceptable']:.1f}% | {100 * a['fail']:.1f}% | "
                    f"{number(a['max_ulps_regular'])} | " + " | ".join(cells) + " |")
    return ("Per family: % of cases failing.\n\n" + "\n".join(rows) + "\n")


def conditioning_table(results):
    stable = [m for m in results["methods"] if m.get("vectors")
              and m["formula"] in ("stable", "rounds-once")]
    if not stable or "by_condition" not in stable[0]["vectors"]["all"]:
        return "(no conformance vectors were found)\n"
    bins = stable[0]["vectors"]["all"]["by_condition"]
    label = [f"{b['kappa_from']}–{b['kappa_to']}" if b["kappa_to"] else f"> {b['kappa_from']}"
             for b in bins]
    rows = ["| method | " + " | ".join(f"κ/\\|t\\| {x}" for x in label) + " |",
            "|" + "---|" * (1 + len(bins))]
    for m in stable:
        cells = [f"{number(b['max_ulps'])} / {number(b['p99_ulps'])} ({b['n']}; "
                 f"{100 * b['within_1_ulp']:.3g} % ≤ 1 ulp)" if b["n"] else "–"
                 for b in m["vectors"]["all"]["by_condition"]]
        rows.append(f"| `{m['name']}` | " + " | ".join(cells) + " |")
    return ("Error of the closest root against the exact one, by its relative condition "
            "number κ/|t| (read back from each case's tolerance, K u κ + one ulp): "
            "max / p99 ulp (cases; share within 1 ulp), over the cases not flagged "
            "near-tangent or root-near-zero that both the method and the exact root "
            "call a hit.\n\n" + "\n".join(rows) + "\n")


def goals_table(results):
    rows = ["| measured | value | goal | met? |", "|---|---|---|---|"]
    for g in results.get("goals", []):
        value = number(g["value"])
        if g["range"]:
            value += f" (rounds: {number(g['range'][0])} … {number(g['range'][1])})"
        measured = g["measured"].replace("|", r"\|")      # |t| inside a table cell
        rows.append(f"| {measured} | {value} | {goals.bound(g)} | {goals.verdict(g) or ''} |")
    return "\n".join(rows) + "\n"


def ceiling(results):
    """The memory-bound ceilings measured in the run, as a sentence."""
    c = results.get("memory_ceiling")
    if not c:
        return ""
    parts = [f"{p}: {per_second(x['rays_per_second'])} rays/s ({x['bytes_per_ray']} bytes a "
             f"ray, {x['gigabytes_per_second']:.3g} GB/s)" for p, x in c.items()]
    return ("Memory-bound ceiling, timed in the same rounds, its fastest round (a Dr.Jit kernel "
            "that reads each ray's P and D and writes one number; every evaluator moves at least "
            "that much): "
            + "; ".join(parts) + ".\n")


def pareto_front(results):
    """The speed-against-error figure's Pareto fronts, as a sentence from the numbers: on
    each panel, the methods no other beats in both throughput and error, slowest first."""
    parts = []
    for label, front in fronts(results):
        cells = [f"`{m['name']}` ({per_second(m['rays_per_second'])} rays/s, "
                 f"{'none' if error < FLOOR else number(error)})" for m, error in front]
        parts.append(f"by {' '.join(label.split())}: " + ", ".join(cells))
    return ("Pareto front of the speed-against-error figure (no other method as fast and as "
            "accurate, and better in one): " + "; ".join(parts) + ".\n")


def fallback(results):
    """The rounds-once kernels' share of the timed rays answered by numpy."""
    shares = [(m["name"], m["fallback_share"]) for m in results["methods"]
              if m.get("fallback_share") is not None]
    if not shares:
        return ""
    return ("Rays of the timed run that the rounds-once kernels left to numpy's evaluator "
            "(conformance.bulk.kernels.rounds_once: the rounding test failed, or a flush could touch them): "
            + "; ".join(f"`{n}` {100 * x:.3g} %" for n, x in shares) + ".\n")


def profile_table(profile):
    """bench.profile's run: each variant of the stable kernel, rays/s and the lab's
    throughput over its (median of the per-round ratios, and their range)."""
    if not profile:
        return "(no profile: run `python -m bench.profile`, or `make report`)\n"
    rows = ["| kernel | binary32 | binary64 |", "|---|---|---|"]

    def cell(name):
        r = profile["lab_over"][name]
        return (f"{per_second(profile['rays_per_second'][name])} "
                f"(lab / this {number(r['median'])} [{number(r['min'])} … {number(r['max'])}])")
    for variant in profile["variants"] + ["lab"]:
        rows.append(f"| {variant} | {cell(f'{variant}, binary32')} | {cell(f'{variant}, binary64')} |")
    threads = profile.get("threads")
    return (f"`python -m bench.profile`, run by `make report` after the benchmark: "
            f"{profile['rays']:,} well-conditioned rays, {profile['rounds']} interleaved rounds"
            + (f", Dr.Jit on {threads} thread{'s' if threads != 1 else ''}" if threads else "")
            + "; "
            "rays/s (median), and the lab kernel's throughput over each (median of the "
            "per-round ratios [range]).\n\n" + "\n".join(rows) + "\n")


def machine(results):
    m = results["machine"]
    return (f"{m['cpu']}, {m['cores']} cores; Python {m['python']}, numpy {m['numpy']}, "
            f"Dr.Jit {m['drjit']}, Mitsuba {m['mitsuba']}; {m['date']}, commit {m['commit']}; "
            f"{results['rays']:,} rays per throughput run, median of {results['rounds']} "
            f"interleaved repeats; {results['family_rays']:,} rays per error family.")


def document(results, profile=None):
    return "\n".join([
        "# Benchmark tables", "",
        "Written by `make report` (`python -m bench.report`) from "
        "`build/bench/results.json`.", "",
        f"Machine: {machine(results)}", "",
        "## Throughput and error on the benchmark's rays", "", main_table(results),
        ceiling(results), pareto_front(results), fallback(results),
        "## Closest hit graded against the conformance vectors", "", vectors_table(results),
        "## Error by conditioning (the 1-ulp goal)", "", conditioning_table(results),
        "## Goals", "", goals_table(results),
        "## What the stable kernel's time goes to", "", profile_table(profile)])

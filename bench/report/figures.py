"""The report's figures, one function each, written as deterministic SVG."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from .front import FLOOR, PANELS, pareto, points  # noqa: E402

plt.rcParams.update({"svg.hashsalt": "scenery-report", "font.size": 9,
                     "axes.grid": True, "grid.alpha": 0.3})

STYLE = {  # engine -> marker; precision -> fill
    "reference": "s", "numpy": "o", "jit": "D", "mitsuba": "^", "embree": "v",
    "trimesh": "P",
}
FORMULA_COLOR = {"stable": "tab:blue", "lab": "tab:red", "Mitsuba's sphere": "tab:green",
                 "icosphere mesh": "tab:purple", "rounds-once": "tab:orange"}
CEILING_STYLE = {"binary32": ":", "binary64": "-."}


def save(fig, path):
    """SVG without a date, ids salted by a constant: the same results give the same bytes."""
    if str(path).endswith(".png"):          # for looking at, not for committing
        fig.savefig(path, dpi=110, metadata={"Software": None}, bbox_inches="tight")
    else:
        fig.savefig(path, format="svg", metadata={"Date": None, "Creator": None},
                    bbox_inches="tight")
    plt.close(fig)


def _marker(name):
    return STYLE.get(name.split("-")[0], "o")


def speed_error(results, path):
    """Throughput against error, log-log, one point per method and precision."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, (label, error) in zip(axes, PANELS):
        pts = []
        for m, (s, e) in points(results["methods"], error):
            filled = m["precision"] == "binary64"
            color = FORMULA_COLOR.get(m["formula"], "gray")
            ax.scatter(s, e, marker=_marker(m["name"]), s=46, color=color if filled else "white",
                       edgecolors=color, linewidths=1.4, zorder=3)
            ax.annotate(m["name"], (s, e), fontsize=6.5, xytext=(4, 3),
                        textcoords="offset points")
            pts.append((s, e))
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=0.8,
                zorder=2, label="Pareto front")
        for precision, c in sorted(results.get("memory_ceiling", {}).items()):
            ax.axvline(c["rays_per_second"], color="0.35", lw=1.0, ls=CEILING_STYLE[precision],
                       zorder=1, label=f"memory bound, {precision} inputs "
                       f"({c['bytes_per_ray']} B/ray, {c['gigabytes_per_second']:.3g} GB/s)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("throughput (rays/s, closest hit, one sphere)")
        ax.set_ylabel(label)
        ax.legend(loc="center left", fontsize=7)
    axes[1].text(0.01, 0.01, f"{FLOOR:g} = none", transform=axes[1].transAxes, ha="left",
                 va="bottom", fontsize=7)
    fig.suptitle("Speed against error (filled: binary64, open: binary32; blue stable, "
                 "orange rounds-once, red lab, green Mitsuba, purple meshes)", fontsize=9)
    save(fig, path)


def distance(sweeps, path):
    """Error and wrong verdicts against the distance of a unit sphere."""
    d = sweeps["distance"]
    x = np.array(d["distance"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.5, 4))
    for name, rows in d["methods"].items():
        style = "-" if "stable" in name else ("--" if "lab" in name else ":")
        width = 1.8 if "binary64" in name else 1.0
        med = np.array([r["median_ulps"] if r["median_ulps"] is not None else np.nan
                        for r in rows], dtype=float)
        wrong = np.array([r["wrong_verdict"] for r in rows]) * 100
        a1.plot(x, np.maximum(med, FLOOR), style, lw=width, marker=".", label=name)
        a2.plot(x, np.maximum(wrong, FLOOR), style, lw=width, marker=".", label=name)
    for ax in (a1, a2):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("distance to a unit sphere")
    a1.set_ylabel(f"median error of the closest hit (ulps; 0 drawn at {FLOOR:g})")
    a2.set_ylabel(f"rays with the wrong hit/miss verdict (%; 0 drawn at {FLOOR:g})")
    a1.legend(fontsize=7)
    fig.suptitle("Error against distance (Ray Tracing Gems ch. 7, measured against exact roots)",
                 fontsize=9)
    save(fig, path)


def picture(images, distance, path):
    """The far sphere through a grid of rays, each pixel coloured by its error in ulps."""
    order = ["lab binary32", "stable binary32", "lab binary64", "stable binary64"]
    fig, axes = plt.subplots(2, 2, figsize=(8, 8.4))
    norm = LogNorm(vmin=0.1, vmax=1e6)
    cmap = plt.get_cmap("viridis").with_extremes(bad="#f2f2f2")   # exact miss: background
    for ax, name in zip(axes.ravel(), order):
        e = np.array(images[name], dtype=float)
        wrong = np.isinf(e)
        shown = np.where(np.isnan(e) | wrong, np.nan, np.clip(e, 0.1, 1e6))
        im = ax.imshow(shown, cmap=cmap, norm=norm, interpolation="nearest")
        if wrong.any():
            overlay = np.zeros(e.shape + (4,))
            overlay[wrong] = (0.85, 0.1, 0.1, 1.0)
            ax.imshow(overlay, interpolation="nearest")
        hit = ~np.isnan(e) & ~wrong
        ax.set_title(f"{name}\nmedian {np.median(e[hit]) if hit.any() else 0:.3g} ulp, "
                     f"{wrong.sum()} wrong verdicts", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.grid(False)
    fig.colorbar(im, ax=axes, shrink=0.6, label="error of the closest hit (ulps, log scale)")
    fig.suptitle(f"A unit sphere {distance:g} away through {e.shape[0]}x{e.shape[1]} rays "
                 "(red: hit reported as miss or miss as hit)", fontsize=9, y=0.93)
    save(fig, path)


def growth(sweeps, path):
    """Closest-hit throughput against scene size, and generation time against cases."""
    g, gen = sweeps["growth"], sweeps["generation"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.5, 4))
    for name, rates in g["methods"].items():
        a1.plot(g["objects"], rates, marker="o", label=name)
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_xlabel("spheres in the scene")
    a1.set_ylabel("closest-hit throughput (rays/s)")
    a1.legend(fontsize=7)
    a2.plot(gen["cases"], gen["seconds"], marker="o", label="generator (exact, per case)")
    n = np.array(gen["cases"], dtype=float)
    per = gen["seconds"][-1] / gen["cases"][-1]
    a2.plot(n, n * per, "k:", lw=0.8, label=f"linear, {per * 1e3:.2g} ms/case")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.legend(fontsize=7)
    a2.set_xlabel("sphere cases generated")
    a2.set_ylabel("seconds")
    fig.suptitle("Cost growth", fontsize=9)
    save(fig, path)

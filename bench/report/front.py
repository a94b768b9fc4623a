"""The speed-against-error figure's two measures of error, and its Pareto fronts: one home
for the figure (bench.report.figures) and the sentence that states the fronts from the
numbers (bench.report.tables)."""

FLOOR = 1e-2
"""An error below this is drawn at it (log axes); "none" on the figure."""

PANELS = [
    ("p99 error (ulps at its precision),\nwell-conditioned rays",
     lambda m: m["errors"]["well-conditioned"]["p99_ulps"]),
    ("conformance cases failing (%)",
     lambda m: 100 * m["vectors"]["all"]["fail"] if m.get("vectors") else None),
]
"""(axis label, the error of a method's results) for each panel."""


def pareto(points):
    """Indices of the points no other point beats in both speed (higher) and error (lower)."""
    front = []
    for i, (s, e) in enumerate(points):
        if not any((s2 >= s and e2 <= e) and (s2 > s or e2 < e) for s2, e2 in points):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def points(methods, error):
    """[(method, (rays/s, error at least FLOOR))] of the methods that have the error."""
    out = []
    for m in methods:
        e = error(m)
        if e is not None:
            out.append((m, (m["rays_per_second"], max(e, FLOOR))))
    return out


def fronts(results):
    """[(panel label, [(method, its error) on the panel's front, slowest first])]."""
    out = []
    for label, error in PANELS:
        pts = points(results["methods"], error)
        out.append((label, [(pts[i][0], error(pts[i][0])) for i in pareto([p for _, p in pts])]))
    return out

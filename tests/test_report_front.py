"""The report's Pareto fronts, stated from the numbers (bench.report.front, .tables)."""
from bench.report import front, tables


def method(name, rate, p99, fail):
    return {"name": name, "rays_per_second": rate,
            "errors": {"well-conditioned": {"p99_ulps": p99}},
            "vectors": {"all": {"fail": fail}}}


RESULTS = {"methods": [method("fast-bad", 3e8, 14.6, 0.26), method("slow-good", 2e7, 0.5, 0.0),
                       method("slower-worse", 1e7, 2.0, 0.01), method("middle", 1e8, 2.2, 0.0)]}


def test_the_front_keeps_only_the_undominated_slowest_first():
    [(_, by_error), (_, by_fail)] = front.fronts(RESULTS)
    assert [m["name"] for m, _ in by_error] == ["slow-good", "middle", "fast-bad"]
    assert [m["name"] for m, _ in by_fail] == ["middle", "fast-bad"]   # none fail: the faster


def test_the_sentence_names_each_front_with_its_numbers():
    sentence = tables.pareto_front(RESULTS)
    assert "by p99 error (ulps at its precision), well-conditioned rays: `slow-good` (20 M " \
           "rays/s, 0.5), `middle` (100 M rays/s, 2.2), `fast-bad` (300 M rays/s, 14.6)" in sentence
    assert "by conformance cases failing (%): `middle` (100 M rays/s, none), `fast-bad` " \
           "(300 M rays/s, 26)" in sentence
    assert "slower-worse" not in sentence


def test_chapter_12_names_the_published_fronts():
    """Chapter 12's Pareto bullet names, in order, the methods of each front of the
    published tables.md's sentence."""
    import re
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    published = (root / "spec/figures/numerics/tables.md").read_text()
    sentence = published[published.index("Pareto front of the speed-against-error figure"):]
    sentence = sentence[:sentence.index("\n")]
    chapter = (root / "spec/12-numerics.md").read_text()
    bullet = chapter[chapter.index("* **On the Pareto front**"):]
    bullet = bullet[:bullet.index("\n* ")]
    by_error, by_fail = sentence.split("; by conformance cases failing")
    quoted_error, quoted_fail = bullet.split("By failing conformance cases")
    names = re.compile(r"`((?:jit|numpy|reference|mitsuba|embree|trimesh)-[\w-]+)`")
    assert names.findall(quoted_error) == names.findall(by_error)
    assert names.findall(quoted_fail)[:len(names.findall(by_fail))] == names.findall(by_fail)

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

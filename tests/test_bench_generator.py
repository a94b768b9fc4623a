"""bench.generator's code path on a few dozen soak draws (no timing is asserted): today's
whole case beside the part-by-part one, their identity required, the goal met or missed, the
stage costs; and the summary and the report showing the goal."""
import json

from bench import generator, goals


def test_the_run_times_both_paths_and_says_the_goal(tmp_path, capsys):
    out = tmp_path / "generator.json"
    assert generator.main(["--sizes", "30", "--rounds", "1", "--json", str(out)]) == 0
    console = capsys.readouterr().out
    result = json.loads(out.read_text())
    methods = {r["method"] for r in result["rows"]}
    assert {generator.WHOLE, "exact (count, t1, t2)", "Fraction + mpmath (baseline)"} <= methods
    whole = next(r for r in result["rows"] if r["method"] == generator.WHOLE)
    assert whole["rate"] > 0 and whole["rate_before"] > 0 and whole["ratio"]["median"] > 0
    goal, ratio = result["goals"]
    assert (goal["op"], goal["bound"]) == (">=", goals.GENERATOR_RATE) and ratio["op"] is None
    assert goal["value"] == whole["rate"]
    for line in goals.lines(result["goals"]):
        assert line in console
    assert goals.lines(result["goals"])[0].split()[0] == goals.verdict(goal)
    stages = [s["stage"] for s in result["stages"]]
    assert "points and normals" in stages and "the outcomes at each precision" in stages
    assert all(s["us"] >= 0 for s in result["stages"])
    assert "identical records" in console


def test_a_difference_from_the_part_by_part_definition_fails_the_run(tmp_path, monkeypatch, capsys):
    today = generator.whole_case

    def altered(c):
        case = today(c)
        case["expected"]["count"] += 1
        return case
    monkeypatch.setattr(generator, "whole_case", altered)
    out = tmp_path / "generator.json"
    assert generator.main(["--sizes", "5", "--rounds", "1", "--json", str(out)]) == 1
    assert "differs from the part-by-part definition's" in capsys.readouterr().err
    assert not out.exists()


def test_the_summary_prints_the_generators_goal(tmp_path, monkeypatch, capsys):
    from tools import summary
    measured = goals.generator({"median": 61_000.0, "min": 60_000.0, "max": 62_000.0},
                               {"median": 17.0, "min": 16.0, "max": 18.0}, 10_000)
    (tmp_path / "generator.json").write_text(json.dumps({"goals": measured}))
    monkeypatch.setattr(summary, "GENERATOR", tmp_path / "generator.json")
    summary.generator()
    printed = capsys.readouterr().out
    for line in goals.lines(measured):
        assert line in printed
    assert goals.verdict(measured[0]) == "met"
    assert goals.verdict(dict(measured[0], value=49_999.0)) == "missed"
    monkeypatch.setattr(summary, "GENERATOR", tmp_path / "absent.json")
    summary.generator()
    assert "no timing of the generator" in capsys.readouterr().out

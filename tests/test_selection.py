"""Grading an implementation on its contract: --operation, qualified --family, --unit-directions,
what the report says it left out, and the outcome each answer matched (issue 18, item 4)."""
import json
import subprocess
import sys
from fractions import Fraction

import pytest

import committed_vectors
from conformance.runner.selection import SelectionError, qualified, unit_direction

PY = sys.executable
REFERENCE = [PY, "-m", "conformance.clients.python"]


@pytest.fixture(autouse=True)
def vectors_needed():
    committed_vectors.require()


def cli(*args):
    done = subprocess.run([PY, "-m", "conformance", *args], capture_output=True, text=True, timeout=300)
    assert "Traceback" not in done.stdout + done.stderr, done.stdout + done.stderr
    return done.returncode, done.stdout, done.stderr


def test_a_bare_family_of_several_operations_is_an_error_naming_them(committed_suite):
    status, out, err = cli("run", "--precision", "binary64", "--family", "random", "--", *REFERENCE)
    assert status == 2 and not out
    assert ("error: --family random is a family of 4 operations: name one as normal_at/random or "
            "plane/random or point_at/random or sphere/random") in err, err
    groups = set(committed_suite.known_families())
    assert qualified(["far-sphere", "plane/random"], groups) == ["sphere/far-sphere", "plane/random"]
    with pytest.raises(SelectionError, match="no such family 'nope'"):
        qualified(["nope"], groups)


def test_a_sphere_only_driver_selects_its_operation_with_one_flag(committed_suite, tmp_path):
    report = tmp_path / "r.json"
    status, out, _ = cli("run", "--precision", "binary64", "--operation", "sphere", "--json", str(report),
                         "--", *REFERENCE)
    data = json.loads(report.read_text())
    sphere = [c for c in committed_suite.select("binary64") if c.operation == "sphere"]
    others = len(committed_suite.select("binary64")) - len(sphere)
    assert status == 0 and data["cases"] == len(sphere)
    assert {group.split("/")[0] for group in data["families"]} == {"sphere", "errors"}
    assert out.splitlines()[-1].startswith("PASS on the selected cases: ")
    assert out.splitlines()[-1].endswith(f"; {others} cases of the suite not graded ({others} of other "
                                         f"operations (--operation sphere)).")
    assert data["left_out"]["cases"] == others
    assert data["left_out"]["by_option"] == {"operation": {"cases": others, "options": "--operation sphere"}}


def test_the_whole_suite_passed_is_said_only_of_the_whole_suite(tmp_path):
    status, out, _ = cli("run", "--precision", "binary64", "--operation", "sphere", "--operation", "plane",
                         "--operation", "point_at", "--operation", "scene", "--operation", "normal_at",
                         "--", *REFERENCE)
    assert status == 0 and out.splitlines()[-1].startswith("PASS: "), out.splitlines()[-1]


def exact_unit(D):
    """|D| = 1 exactly; a direction with a NaN, an infinity or a word in it is none."""
    try:
        return sum(Fraction(x) ** 2 for x in D) == 1
    except (TypeError, ValueError, OverflowError):
        return False


def test_unit_directions_keep_the_normalized_rays_and_those_of_length_1(committed_suite, tmp_path):
    kept = [c for c in committed_suite.select("binary64") if unit_direction(c)]
    dropped = [c for c in committed_suite.select("binary64") if not unit_direction(c)]
    assert dropped and all(not c.input["ray"]["normalize"] and not exact_unit(c.input["ray"]["direction"])
                           for c in dropped)
    assert any(not c.input.get("ray", {"normalize": True})["normalize"] for c in kept)   # |D| = 1 given
    assert any("ray" not in c.input for c in kept)                                        # normal_at
    report = tmp_path / "r.json"
    status, out, _ = cli("run", "--precision", "binary64", "--unit-directions", "--operation", "sphere",
                         "--json", str(report), "--", *REFERENCE)
    data = json.loads(report.read_text())
    sphere_kept = [c for c in kept if c.operation == "sphere"]
    assert data["cases"] == len(sphere_kept)
    unit = sum(1 for c in dropped if c.operation == "sphere")
    assert data["left_out"]["by_option"]["unit-directions"]["cases"] == unit
    assert f"{unit} whose ray is not a unit direction (--unit-directions)" in out.splitlines()[-1]


def test_a_soak_narrowed_to_an_operation_says_so(tmp_path):
    status, out, _ = cli("run", "--soak", "200", "--precision", "binary64", "--operation", "plane",
                         "--unit-directions", "--", *REFERENCE)
    last = out.splitlines()[-1]
    assert status == 0 and last.startswith("PASS on the selected cases: "), out
    assert "fresh cases drawn not graded (" in last and "whose ray is not a unit direction" in last
    assert "families not drawn (--operation plane)" in last


def test_the_json_report_says_which_outcome_each_answer_matched(tmp_path, committed_suite):
    """The reference passes: every answer matches outcome 0 or an acceptable one, counted per
    family; a wrong driver's failures name the outcome they came closest to."""
    report = tmp_path / "r.json"
    cli("run", "--precision", "binary32", "--family", "sphere/grazing", "--json", str(report), "--", *REFERENCE)
    data = json.loads(report.read_text())
    matched = data["families"]["sphere/grazing"]["matched_outcomes"]
    assert sum(matched.values()) == data["families"]["sphere/grazing"]["cases"]
    assert int(matched["0"]) == data["families"]["sphere/grazing"]["pass"]
    script = tmp_path / "late.py"
    script.write_text(
        "import sys\nsys.path.insert(0, %r)\nfrom conformance.clients.python.adapter import answer\n"
        "for line in sys.stdin:\n"
        "    reply = answer(line)\n"
        "    if reply is None:\n"
        "        continue\n"
        "    w = reply.split()\n"
        "    print(' '.join(w[:2] + [repr(float(x) * 1.001) if float(x) > 0 else x for x in w[2:]]))\n"
        % str(committed_vectors.suite.DEFAULT_DIR.parent.parent))
    cli("run", "--precision", "binary64", "--family", "sphere/lab-examples", "--json", str(report),
        "--", PY, str(script))
    data = json.loads(report.read_text())
    assert data["failures"]
    for failure in data["failures"]:
        closest = failure["closest_outcome"]
        count = int(failure["answer"].split()[1])
        assert closest is None or failure["outcomes"][closest["index"]].get("count") == count
        if count == committed_suite.cases[failure["id"]].results["binary64"][0]["count"]:
            assert closest["index"] == 0 and closest["result"] == "valid"

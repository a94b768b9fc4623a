"""--junit FILE: the report as JUnit XML, checked against the form CI systems read.

No XML-schema validator is at hand with the standard library alone (nor lxml nor
xmlschema in the environment), so the schema is checked structurally here.  FORM is
the subset of Jenkins's JUnit schema that this writer uses, written out from the
xUnit plugin's junit-10.xsd (github.com/jenkinsci/xunit-plugin,
src/main/resources/org/jenkinsci/plugins/xunit/types/model/xsd/junit-10.xsd, the
Surefire form Jenkins, GitLab and the GitHub Actions JUnit-report actions read): for
each element, the attributes it must have, those it may have, and the elements it may
contain; `failure`, `error`, `skipped`, `system-out` and `system-err` hold text.
"""
import json
import os
import re
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.runner import session
from conformance.runner.junit import RUN_SUITE, junit_xml

PY = sys.executable
REFERENCE = [PY, "-m", "conformance.clients.python"]

TEXT = {"failure", "error", "skipped", "system-out", "system-err"}
FORM = {    # element: (required attributes, optional attributes, children allowed)
    "testsuites": (set(), {"name", "time", "tests", "failures", "errors"}, {"testsuite"}),
    "testsuite": ({"name", "tests", "failures", "errors"},
                  {"group", "time", "skipped", "timestamp", "hostname", "id", "package", "file",
                   "log", "url"},
                  {"testsuite", "properties", "testcase", "system-out", "system-err"}),
    "properties": (set(), set(), {"property"}),
    "property": ({"name", "value"}, set(), set()),
    "testcase": ({"name"}, {"time", "classname", "group"},
                 {"skipped", "error", "failure", "rerunFailure", "rerunError", "flakyFailure",
                  "flakyError", "system-out", "system-err"}),
    **{name: (set(), {"type", "message"} if name in {"failure", "error", "skipped"} else set(), set())
       for name in TEXT},
}
SUREFIRE_TIME = re.compile(r"(([0-9]{0,3},)*[0-9]{3}|[0-9]{0,3})*(\.[0-9]*)?")


def check_form(element):
    """Every element of the tree is of FORM: its attributes and children allowed, the required
    ones there, text only where text may be."""
    required, optional, children = FORM[element.tag]
    assert required <= set(element.attrib) <= required | optional, (element.tag, element.attrib)
    if "time" in element.attrib and element.tag in ("testsuite", "testsuites"):
        assert SUREFIRE_TIME.fullmatch(element.attrib["time"])
    for child in element:
        assert child.tag in children, (element.tag, child.tag)
        check_form(child)
    if element.tag not in TEXT:
        assert not (element.text or "").strip(), element.tag


def read(path):
    """The document, parsed by the standard library (which refuses what XML 1.0 cannot hold)."""
    root = ET.parse(path).getroot()
    assert root.tag == "testsuites"
    check_form(root)
    return root


@pytest.fixture(scope="module")
def vector_dir(tmp_path_factory):
    return runner_vectors.write(tmp_path_factory.mktemp("vectors"))


def reference_answers(vector_dir):
    text = (vector_dir / "cases.txt").read_text()
    done = subprocess.run(REFERENCE, input=text, capture_output=True, text=True, timeout=60, check=True)
    return dict(line.split(" ", 1) for line in done.stdout.splitlines())


def test_a_failing_run_is_one_testsuite_per_family_and_a_testcase_per_failure(vector_dir, tmp_path):
    """A driver wrong on sphere/chord (refuses all 5), malformed on plane/lab (a control
    character in its answer), silent on scene/ties and crashing at the end: each family a
    testsuite counting its cases, each failure a testcase whose text has the command that
    runs it again, the crash an error of the run's own testsuite."""
    answers = reference_answers(vector_dir)
    for case_id in answers:
        if case_id.startswith("sphere/chord/"):
            answers[case_id] = "error"
    answers["plane/lab/0000"] = "2\x01"
    del answers["scene/ties/0000"]
    driver = tmp_path / "driver.py"
    driver.write_text(textwrap.dedent(f"""
        import sys
        sys.stdin.read()
        for k, v in {json.dumps(answers)}.items():
            print(k, v)
        sys.stdout.flush()
        sys.stderr.write("bye\\n")
        sys.exit(3)
        """))
    junit, report = tmp_path / "junit.xml", tmp_path / "report.json"
    done = subprocess.run([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                           str(vector_dir), "--junit", str(junit), "--json", str(report), "--",
                           PY, str(driver)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1, done.stdout + done.stderr
    root = read(junit)
    data = json.loads(report.read_text())
    suites = {s.get("name"): s for s in root.findall("testsuite")}
    assert set(suites) == {RUN_SUITE} | set(data["families"])
    for group, row in data["families"].items():
        assert (suites[group].get("tests"), suites[group].get("failures")) == (str(row["cases"]), str(row["fail"]))
    assert root.get("failures") == str(data["failed"]) == "7"      # 5 + 1 + 1, by hand
    chord = suites["sphere/chord"]
    failing = [c for c in chord.findall("testcase") if c.find("failure") is not None]
    assert sorted(c.get("name") for c in failing) == [f"sphere/chord/{i:04d}" for i in range(5)]
    first = failing[0].find("failure")
    assert first.get("message") == "refused valid input (answered 'error')"
    assert (f"again:    python -m conformance run --case {failing[0].get('name')} --vectors "
            f"{vector_dir} --precision binary64 -- {PY} {driver}") in first.text
    lab = [c for c in suites["plane/lab"].findall("testcase") if c.find("failure") is not None]
    assert "2\\x01" in lab[0].find("failure").text          # escaped: XML 1.0 holds no \x01
    ties = suites["scene/ties"].findall("testcase")
    assert [c.get("name") for c in ties] == ["unanswered: 1 cases"]
    passing = suites["sphere/tangent"].findall("testcase")
    assert [(c.get("name"), c.find("failure")) for c in passing] == [("1 passed, 0 acceptable, of 1", None)]
    run = suites[RUN_SUITE]
    errors = [c.find("error") for c in run.findall("testcase")]
    assert run.get("errors") == str(len(data["run_problems"]) + len(data["output_problems"])) == str(len(errors))
    assert errors[0].get("message") == "exited with status 3 after answering 32 of 33 cases"
    assert run.find("system-err").text == "bye\n"
    props = {p.get("name"): p.get("value") for p in run.find("properties")}
    assert props["precision"] == "binary64" and props["interrupted"] == "false"


def test_a_clean_grade_and_a_soak_write_it_too(vector_dir, tmp_path):
    results = tmp_path / "answers.txt"
    results.write_text("".join(f"{k} {v}\n" for k, v in reference_answers(vector_dir).items()))
    junit = tmp_path / "grade.xml"
    done = subprocess.run([PY, "-m", "conformance", "grade", "--precision", "binary64", "--vectors",
                           str(vector_dir), "--junit", str(junit), str(results)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    root = read(junit)
    assert root.get("failures") == "0" and root.get("errors") == "0"
    assert [c.get("name") for c in root.find("testsuite").findall("testcase")] == ["clean run"]
    soaked = tmp_path / "soak.xml"
    done = subprocess.run([PY, "-m", "conformance", "run", "--soak", "60", "--seed", "1", "--precision",
                           "binary64", "--junit", str(soaked), "--", *REFERENCE],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    root = read(soaked)
    assert sum(int(s.get("tests")) for s in root.findall("testsuite") if s.get("name") != RUN_SUITE) == 60


def test_a_soak_that_keeps_the_worst_says_how_many_more_failed(vector_dir):
    """A report that keeps 2 failures of a family of 5 lists those 2 and counts the other 3."""
    suite = vectors.load(vector_dir)
    answers = reference_answers(vector_dir)
    text = "\n".join(f"{k} {'error' if k.startswith('sphere/chord/') else v}" for k, v in answers.items())
    report = session.grade_text(suite, suite.select("binary64"), "binary64", text, "test",
                                keep_verdicts=False)
    for row in report.families.values():     # as a soak's Report(keep=2) would have kept them
        row.kept = sorted(row.kept, key=lambda k: (-k[0], -k[1]))[:2]
    root = ET.fromstring(junit_xml(report))
    check_form(root)
    chord = next(s for s in root.findall("testsuite") if s.get("name") == "sphere/chord")
    names = [c.get("name") for c in chord.findall("testcase")]
    assert chord.get("failures") == "5" and len(names) == 3 and names[-1] == "more failures: 3 not listed"


def test_the_junit_file_is_written_atomically_and_a_bad_path_is_a_usage_error(vector_dir, tmp_path):
    done = subprocess.run([PY, "-m", "conformance", "run", "--precision", "binary64", "--vectors",
                           str(vector_dir), "--junit", str(tmp_path / "no" / "such.xml"), "--", *REFERENCE],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--junit" in done.stderr and "does not exist" in done.stderr
    assert not os.listdir(tmp_path)

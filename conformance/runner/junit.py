"""The report as JUnit XML (`--junit FILE`), the form CI systems and course autograders read.

The form is the one Jenkins's JUnit and xUnit plugins read (their schema,
junit-10.xsd, is Surefire's), which GitHub Actions' JUnit-report actions and
GitLab read too:

    <testsuites name=... tests=... failures=... errors=...>
      <testsuite name="scenery run" tests=... failures="0" errors=...>   the run itself
        <properties> precision, suite and vectors, interrupted </properties>
        <testcase name="clean run"/>, or one testcase per problem with <error>
        <system-err> the tail of the program's standard error </system-err>
      <testsuite name="sphere/far-sphere" tests=CASES failures=FAILED errors="0" skipped="0">
        <testcase classname="sphere/far-sphere" name="92 passed, 3 acceptable, of 100"/>
        <testcase classname="sphere/far-sphere" name="sphere/far-sphere/0042">
          <failure message=REASON type="wrong answer"> the report's lines for it, and the
            command that runs it alone again </failure>
        </testcase>
        <testcase ... name="unanswered: 2 cases"><failure .../></testcase>

One testsuite per family graded, its `tests` and `failures` attributes the
family's counts (the passes are counted, not listed one by one: one testcase
stands for them), one testcase per failure the report keeps (every one for
`run` and `grade`, the worst 100 of a family in a soak).  XML 1.0 cannot
carry most control characters, so every text is written as the report shows
it, with what a terminal would hide escaped (text.escape).
"""
import xml.etree.ElementTree as ET

from ..suite import ACCEPTABLE, FAIL, PASS
from .report import case_lines
from .text import escape

RUN_SUITE = "scenery run"


def junit_xml(report):
    """The JUnit XML document of `report` (a Report), as text."""
    rows = report.rows()
    suites = ET.Element("testsuites", name=f"scenery conformance at {report.precision}")
    problems = [*report.run_problems, *report.output_problems]
    run = ET.SubElement(suites, "testsuite", name=RUN_SUITE, tests=str(max(len(problems), 1)),
                        failures="0", errors=str(len(problems)), skipped="0")
    properties = ET.SubElement(run, "properties")
    for name, value in (("precision", report.precision), ("source", report.source),
                        ("suite_version", report.suite_version),
                        ("vectors_digest", report.vectors_digest),
                        ("generator_version", report.generator_version),
                        ("interrupted", str(report.interrupted).lower()),
                        ("max_ulps", "" if report.max_ulps is None else f"{report.max_ulps:g}")):
        ET.SubElement(properties, "property", name=name, value=clean(value))
    for problem in problems:
        case = ET.SubElement(run, "testcase", classname=RUN_SUITE, name=clean(problem.splitlines()[0]))
        ET.SubElement(case, "error", message=clean(problem.splitlines()[0]),
                      type="run problem").text = clean(problem)
    if not problems:
        ET.SubElement(run, "testcase", classname=RUN_SUITE, name="clean run")
    if report.stderr:
        ET.SubElement(run, "system-err").text = clean(report.stderr)

    for group, row in rows.items():
        family = report.families[group]
        suite = ET.SubElement(suites, "testsuite", name=group, tests=str(row["cases"]),
                              failures=str(row[FAIL]), errors="0", skipped="0")
        if row[PASS] + row[ACCEPTABLE]:
            ET.SubElement(suite, "testcase", classname=group,
                          name=f"{row[PASS]} passed, {row[ACCEPTABLE]} acceptable, of {row['cases']}")
        for verdict in family.ranked():
            case = ET.SubElement(suite, "testcase", classname=group, name=verdict.case.id)
            lines = case_lines(verdict, report.precision)
            if report.reproduce:
                lines.append(f"      again:    {report.reproduce(verdict.case.id)}")
            ET.SubElement(case, "failure", message=clean(verdict.reason),
                          type="wrong answer").text = clean("\n".join(lines))
        if row["unanswered"]:
            case = ET.SubElement(suite, "testcase", classname=group,
                                 name=f"unanswered: {row['unanswered']} cases")
            ET.SubElement(case, "failure", message=f"{row['unanswered']} cases got no answer",
                          type="unanswered")
        unlisted = family.answered_failures - len(family.kept)
        if unlisted > 0:    # a soak keeps the worst of a family: the rest are counted here
            case = ET.SubElement(suite, "testcase", classname=group,
                                 name=f"more failures: {unlisted} not listed")
            ET.SubElement(case, "failure", message=f"{unlisted} more failures, not kept (a soak "
                                                   f"keeps the worst of each family)",
                          type="wrong answer")
    total = sum(r["cases"] for r in rows.values())
    suites.set("tests", str(total + max(len(problems), 1)))
    suites.set("failures", str(sum(r[FAIL] for r in rows.values())))
    suites.set("errors", str(len(problems)))
    ET.indent(suites)
    return ET.tostring(suites, encoding="unicode", xml_declaration=True) + "\n"


def clean(text):
    """`text` as XML 1.0 can carry it: each line escaped as the report shows it."""
    return "\n".join(escape(line) for line in str(text).split("\n"))

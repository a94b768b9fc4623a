"""`spec`: the chapters travel with the checker, and every section a report or a flag cites
prints by its chapter and heading (the installed wheel and the zipapp: tests/test_dist.py)."""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import runner_vectors
from conformance.flags import FLAGS
from conformance.runner import cli
from conformance.runner.hints import TABLE
from conformance.runner.report import spec_command
from conformance.sections import Section, readable

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "spec"


def spec(capsys, *args):
    status = cli.main(["spec", *args])
    out, err = capsys.readouterr()
    return status, out, err


def test_with_no_chapter_it_lists_them_all(capsys):
    status, out, _ = spec(capsys)
    assert status == 0
    listed = [line.split()[0] for line in out.splitlines()]
    assert listed == [p.stem for p in sorted(SPEC.glob("[0-9][0-9]-*.md"))]


def test_a_chapter_prints_whole_by_any_of_its_names(capsys):
    whole = (SPEC / "07-scene.md").read_text()
    for ref in ("07-scene", "7", "spec/07-scene.md"):
        assert spec(capsys, ref)[:2] == (0, whole)


def test_a_heading_is_found_whatever_its_case(capsys):
    assert spec(capsys, "5", "the lab's quadratic")[:2] == spec(capsys, "5", "The lab's quadratic")[:2]


def test_a_terminal_that_cannot_show_the_spec_s_characters_gets_question_marks(tmp_path):
    done = subprocess.run([sys.executable, "-m", "conformance", "spec", "05-sphere"],
                          capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, "PYTHONIOENCODING": "ascii"})
    assert done.returncode == 0 and done.stdout.startswith("# ") and "?" in done.stdout, done.stderr


def test_a_section_runs_to_the_next_heading_of_its_level(capsys):
    lines = (SPEC / "05-sphere.md").read_text().splitlines()
    start = lines.index("## The lab's quadratic")
    end = next(i for i in range(start + 1, len(lines)) if lines[i].startswith("## "))
    status, out, _ = spec(capsys, "05-sphere", "The lab's quadratic")
    assert status == 0 and out == readable("\n".join(lines[start:end]).rstrip() + "\n")


def test_a_section_shows_its_links_as_their_text(capsys):
    """The spec's links between chapters are for GitHub; a terminal gets their text."""
    raw = (SPEC / "13-exact-values-and-tolerances.md").read_text()
    assert "[chapter 5](05-sphere.md)" in raw
    status, out, _ = spec(capsys, "13", "The value of K")
    assert readable('1. <a id="decision-1"></a>**A [decision 10](08-decisions.md#decision-10)**') \
        == "1. **A decision 10**"
    assert status == 0 and "](" not in out
    assert "formulation of chapter 5 —" in out


def test_every_section_a_hint_or_a_flag_cites_prints_by_the_command_the_report_gives(capsys):
    cited = {s for hint in TABLE for s in hint.sections} | {f.section for f in FLAGS.values()}
    for section in sorted(cited):
        args = shlex.split(spec_command(section))
        status, out, err = spec(capsys, *args)
        assert status == 0, (section, err)
        first = out.splitlines()[0]
        assert first.startswith("#") and (not section.heading or
                                          section.heading.replace("`", "") in first.replace("`", ""))


def test_a_heading_with_shell_characters_is_quoted_for_a_shell():
    assert spec_command(Section("spec/05-sphere.md", "The lab's quadratic")) == \
        "05-sphere \"The lab's quadratic\""
    assert shlex.split(spec_command(Section("spec/05-sphere.md", 'a "b" $c'))) == ["05-sphere", 'a "b" $c']
    assert spec_command(Section("spec/08-decisions.md")) == "08-decisions"


def test_no_such_chapter_or_heading_is_a_usage_error_that_says_what_to_do(capsys):
    for wrong in ("99", "05-plane", "5x", "1e3"):          # 05-plane: a number, another's name
        status, _, err = spec(capsys, wrong)
        assert status == 2 and f"no chapter '{wrong}'" in err and "spec' lists them" in err
    status, _, err = spec(capsys, "05-sphere", "The labs quadratic")
    assert status == 2 and "did you mean \"The lab's quadratic\"" in err


def test_the_report_ends_with_the_command_for_a_section_it_cites(tmp_path, capsys):
    """An answer of no hit to every case of the hand-made vectors fails their spheres, with
    hints, and the report's last lines say how to read the first section they cite."""
    vectors = runner_vectors.write(tmp_path / "vectors")
    driver = tmp_path / "misses.py"
    driver.write_text("import sys\nfor line in sys.stdin:\n    print(line.split()[1], 0)\n")
    status = cli.main(["run", "--precision", "binary64", "--vectors", str(vectors), "--",
                       sys.executable, str(driver)], prog="scenery")
    out = capsys.readouterr().out
    assert status == 1
    line = next(l for l in out.splitlines() if l.startswith("The spec travels with the checker: "))
    args = shlex.split(line.split("scenery spec ", 1)[1].split(" prints ", 1)[0])
    first_cited = next(l for l in out.splitlines() if l.startswith("        see "))
    assert f"spec/{args[0]}.md" in first_cited and (len(args) == 1 or args[1] in first_cited)


def test_a_chapter_prints_by_its_name_or_a_unique_start_of_it(capsys):
    whole = (SPEC / "05-sphere.md").read_text()
    for ref in ("sphere", "Sphere", "sph", "05-sphere.md"):
        assert spec(capsys, ref)[:2] == (0, whole), ref
    assert spec(capsys, "dec")[1] == (SPEC / "08-decisions.md").read_text()
    # a full name wins over the longer names it begins (15-rounding-once, 16-rounding-once-...)
    assert spec(capsys, "rounding-once")[1] == (SPEC / "15-rounding-once.md").read_text()


def test_an_ambiguous_start_of_a_name_is_an_error_listing_the_chapters_it_begins(capsys):
    status, out, err = spec(capsys, "round")
    assert status == 2 and out == ""
    assert "no chapter 'round' ('round' is the start of 15-rounding-once and " \
           "16-rounding-once-other-operations: say which)" in err
    status, _, err = spec(capsys, "nothing-like-it")
    assert status == 2 and "no chapter 'nothing-like-it';" in err


def test_a_decision_prints_alone_however_it_is_named(capsys):
    """'decision 10' is the list item with its anchor in chapter 8, down to decision 11."""
    text = (SPEC / "08-decisions.md").read_text()
    start = text.index('10. <a id="decision-10"></a>')
    item = readable(text[start:text.index('11. <a id="decision-11"></a>')].rstrip() + "\n")
    assert item.startswith("10. **A hit farther than the largest binary64 is no hit.**")
    for args in (("decision", "10"), ("decision 10",), ("08-decisions", "decision 10"),
                 ("8", "Decision 10"), ("decisions", "10")):
        assert spec(capsys, *args)[:2] == (0, item), args
    last = max(int(n) for n in re.findall(r'<a id="decision-(\d+)"></a>', text))
    status, out, _ = spec(capsys, "decision", str(last))
    assert status == 0 and out.startswith(f"{last}. ") and "\n#" not in out
    status, _, err = spec(capsys, "decision", str(last + 1))
    assert status == 2 and f"08-decisions.md has no decision {last + 1}" in err


def test_every_decision_a_hint_or_flag_cites_prints(capsys):
    """The hints and flags cite 'decision N' as a Section's detail: each prints by that name."""
    cited = {s.detail for hint in TABLE for s in hint.sections if s.detail.startswith("decision ")}
    cited |= {s.detail for flag in FLAGS.values() for s in getattr(flag, "sections", ())
              if s.detail.startswith("decision ")}
    assert cited
    for detail in sorted(cited):
        status, out, _ = spec(capsys, detail)
        assert status == 0 and out.startswith(detail.split()[1] + ". "), detail

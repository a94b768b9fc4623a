"""Every number the spec quotes from a run is the number a fresh run gives.

Each test here reads a table or a sentence of a chapter and recomputes it:
the family counts from the committed vectors, K from their headers, the
calibration of K and the lab formulas' failures from the committed vectors
(as `make calibrate` does), the C++ client's report by building and
grading it (as `make check-cpp` does), the reference's summary line by
running the runner, and the snapshot tables of chapters 10 and 12 against
the generated reports they copy (`conformance/crossval/report.json`,
`spec/figures/numerics/tables.md`).  A number that drifts fails here, with
the section it is in.
"""
import collections
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conformance.operations import OPERATIONS

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "spec"
VECTORS = ROOT / "conformance" / "vectors"
STEMS = tuple(OPERATIONS)


# -- reading the chapters -----------------------------------------------------

def section(chapter, heading):
    """The text under `heading` in spec/<chapter>*.md, up to the next heading of its level or above."""
    text = next(SPEC.glob(f"{chapter:02d}-*.md")).read_text()
    m = re.search(rf"^(#+) {re.escape(heading)}\n", text, re.M)
    assert m, f"spec/{chapter}: no heading {heading!r}"
    end = re.compile(rf"^#{{1,{len(m.group(1))}}} ", re.M).search(text, m.end())
    return text[m.end():end.start() if end else len(text)]


def prose(text):
    """`text` as a reader sees it: links as their text, block-quote markers dropped and every
    run of whitespace one space, so that a sentence is found however its paragraph is wrapped
    and whatever in it is a link."""
    text = re.sub(r"\[([^\[\]]*)\]\([^()\s]*\)", r"\1", text)
    return " ".join(re.sub(r"^[ \t]*>", " ", text, flags=re.M).split())


def quotes(text, phrase):
    """Whether `text` says `phrase`, however either is wrapped (prose)."""
    return prose(phrase) in prose(text)


def table(text, first_cell=None):
    """The body rows of the first Markdown table in `text` (optionally: whose header starts so)."""
    rows, inside = [], False
    for line in text.split("\n"):
        if line.startswith("|"):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            if not inside:
                if first_cell is None or cells[0] == first_cell:
                    inside, header = True, cells
                continue
            if not set("".join(cells)) <= set("-: "):
                rows.append(cells)
        elif inside:
            break
    assert rows, f"no table{' ' + repr(first_cell) if first_cell else ''} in the section"
    return rows


def plain(cell):
    return re.sub(r"[`*]", "", cell)


def number(text):
    """A printed number ('1,893', '6.3e5', '162 k', '1.5e+12') and half a unit of its last digit."""
    m = re.fullmatch(r"\s*([-+]?[\d,]*\.?\d+)(?:e([-+]?\d+))?\s*([kM])?\s*%?\s*", text)
    assert m, f"not a number: {text!r}"
    mantissa, exp, unit = m.group(1).replace(",", ""), int(m.group(2) or 0), m.group(3)
    scale = 10.0 ** exp * {"k": 1e3, "M": 1e6, None: 1}[unit]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return float(mantissa) * scale, 0.5 * 10.0 ** -decimals * scale


def same(quoted, value, value_half_unit=0.0):
    """The quoted number is `value` to the digits printed (both sides may be rounded)."""
    q, half = number(quoted)
    return abs(q - value) <= half + value_half_unit + 1e-12 * abs(value)


# -- the vectors: chapter 13, "The families" and "The value of K" --------------

@pytest.fixture(scope="module")
def files():
    return {stem: json.loads((VECTORS / f"{stem}.json").read_text()) for stem in STEMS}


def test_the_family_table_is_the_vectors(files):
    rows = table(section(13, "The families"), "file")
    quoted = {(plain(r[0]), plain(r[1])): r[2:] for r in rows}
    actual = {}
    for stem, data in files.items():
        by_family = collections.defaultdict(list)
        for case in data["cases"]:
            by_family[case["family"]].append(case)
        for family, cases in by_family.items():
            narrow = sum("binary32" in c["results"] for c in cases)
            if stem == "errors":
                acceptable = "—"
            else:
                acceptable = " / ".join(str(sum(len(c["results"].get(p, [])) > 1 for c in cases))
                                        for p in ("binary64", "binary32"))
            actual[(stem, family)] = [str(len(cases)), str(narrow), acceptable]
    assert quoted == actual


def test_the_total_and_the_version_are_the_vectors(files):
    total = sum(len(d["cases"]) for d in files.values())
    versions = {d["generator_version"] for d in files.values()}
    assert len(versions) == 1
    quoted = f"{total:,} cases in all (generator {versions.pop()})"
    assert quotes(section(13, "The families"), quoted), quoted
    assert quotes((ROOT / "README.md").read_text(), f"holds {total:,} cases"), total


def test_k_is_the_k_of_the_vectors(files):
    ks = {d["tolerance_model"]["K"] for d in files.values()}
    assert len(ks) == 1
    k = ks.pop()
    text = section(13, "The value of K")
    assert text.lstrip().startswith(f"$`K = {k}`$."), text[:40]
    assert quotes(text, f"failures at $`K = {k}`$"), k
    assert quotes(section(9, "Tolerances"), f"where $`K = {k}`$ (the header's `K`)"), k
    cited = {d["tolerance_model"]["reference"] for d in files.values()}
    assert cited == {"spec/09-conformance.md, 'Tolerances'"}   # the section above exists: section() found it


# -- the calibration: chapter 13, "The value of K"; chapter 14's first table ---

@pytest.fixture(scope="module")
def calibration(calibration_report, committed_suite):
    from bench import calibrate
    cases = [c for c in committed_suite.cases.values() if c.file == "sphere"]
    answers, narrow = calibrate.sphere_answers(cases)
    return calibrate, calibration_report, cases, answers, narrow


def failed(answer, case, precision):
    from conformance import suite
    return suite.grade(answer, case.results[precision], case)[0] == suite.FAIL


def test_the_calibration_table_is_a_fresh_calibration(calibration):
    calibrate, report, *_ = calibration
    rows = {(r[0], r[1]): r[2:] for r in table(section(13, "The value of K"))}
    expected = {
        ("stable sphere (reference)", "binary64"): ("sphere", "stable", "binary64"),
        ("stable sphere (`batch`, float32)", "binary32"): ("sphere", "stable", "binary32"),
        ("plane (reference)", "binary64"): ("plane", "lab", "binary64"),
        ("plane (`batch`, float32)", "binary32"): ("plane", "lab", "binary32"),
    }
    assert set(rows) == set(expected)
    for key, which in expected.items():
        row = report[which]
        fails = sum(c.get(calibrate.FAIL, 0) for c in row["families"].values())
        cases = sum(sum(c.values()) for c in row["families"].values())
        assert rows[key] == [f"{row['worst']:.2f}", f"{fails} of {cases:,}"], key


def test_the_largest_stable_multiple_is_quoted_as_measured(calibration):
    _, report, *_ = calibration
    worst = f"{report[('sphere', 'stable', 'binary64')]['worst']:.2f}"
    assert quotes(section(12, "Error by conditioning"), f"with $`c = {worst}`$ at binary64"), worst


def test_the_lab_formulas_spread_is_a_fresh_calibration(calibration):
    calibrate, _, cases, answers, narrow = calibration
    from conformance.precision import BINARY32, BINARY64
    words = []
    for name, precision, graded in (("binary64", BINARY64, cases), ("binary32", BINARY32, narrow)):
        worst = []
        for case, answer in zip(graded, answers[("lab", name)]):
            multiples = calibrate.multiples(case, precision, answer.count, answer.t)
            if multiples:
                worst.append(max(multiples))
        words.append(([sum(m > x for m in worst) for x in (2, 8, 64, 1000)], len(worst)))
    (a, n64), (b, n32) = words
    sentence = (f"exceeds $`2u\\kappa`$ in {a[0]:,} of {n64:,} at binary64, $`8u\\kappa`$ in {a[1]:,},\n"
                f"$`64u\\kappa`$ in {a[2]:,} and $`1000u\\kappa`$ in {a[3]:,}; at binary32, in "
                f"{b[0]:,}, {b[1]:,},\n{b[2]:,} and {b[3]:,} of {n32:,}.")
    assert quotes(section(13, "The value of K"), sentence), sentence


def test_the_lab_formulas_failures_are_a_fresh_grading(calibration):
    calibrate, _, cases, answers, narrow = calibration
    rows = table(section(14, "The lab's formulas against the vectors"), "family")
    columns = (("lab", "binary64", cases), ("lab", "binary32", narrow), ("stable", "binary32", narrow))
    counts = collections.defaultdict(lambda: [[0, 0, 0, 0] for _ in columns])   # cases, fail, wrong count
    for j, (name, precision, graded) in enumerate(columns):
        for case, answer in zip(graded, answers[(name, precision)]):
            cell = counts[case.family][j]
            cell[0] += 1
            if failed(answer, case, precision):
                cell[1] += 1
                cell[2] += answer.count != case.results[precision][0]["count"]

    def shown(fail, wrong, with_count):
        return str(fail) if not fail or not with_count else f"{fail} ({wrong})"

    def row(name, cells):
        return [name, f"{cells[0][0]} / {cells[1][0]}"] + [
            shown(c[1], c[2], j < 2) for j, c in enumerate(cells)]

    total = [[sum(counts[f][j][i] for f in counts) for i in range(4)] for j in range(len(columns))]
    expected = [row(f"`{f}`", counts[f]) for f in counts] + [row("all", total)]
    assert sorted(rows) == sorted(expected)


# -- the C++ client: chapter 14, "The two C++ builds"; chapter 11's excerpts --

@pytest.fixture(scope="module")
def cpp(cpp_reports):
    """{build: (the JSON report, the printed report)} as `make check-cpp` writes and prints them."""
    return {name: (report.as_dict(), report.render()) for name, report in cpp_reports.items()}


def test_the_cpp_table_is_a_fresh_grading(cpp):
    rows = table(section(14, "The two C++ builds"), "family")
    stable, lab = cpp["stable"][0]["families"], cpp["lab"][0]["families"]

    def cells(s, l, bold_zero=False):      # failures in bold where there are any, and in the total
        bold = lambda n: f"**{n}**" if n or bold_zero else "0"
        return [str(s["cases"]), str(s["pass"]), str(s["acceptable"]), bold(s["fail"]),
                str(l["pass"]), str(l["acceptable"]), bold(l["fail"])]

    def total(fams):
        return {k: sum(f[k] for f in fams.values()) for k in ("cases", "pass", "acceptable", "fail")}

    expected = [[f] + cells(stable[f], lab[f]) for f in sorted(stable)]
    expected.append(["**total**"] + cells(total(stable), total(lab), bold_zero=True))
    assert rows == expected
    assert quotes(section(14, "The two C++ builds"), f"binary32 ({total(stable)['cases']} cases apply)")


def test_the_cpp_lab_build_fails_as_the_numpy_lab_formulas_do(cpp, calibration):
    calibrate, _, _, answers, narrow = calibration
    numpy = collections.Counter(
        case.family for case, answer in zip(narrow, answers[("lab", "binary32")])
        if failed(answer, case, "binary32"))
    lab = {f.split("/", 1)[1]: c for f, c in cpp["lab"][0]["families"].items() if f.startswith("sphere/")}
    assert {f for f, c in lab.items() if c["fail"]} == set(numpy)
    for family, c in lab.items():
        if family == "direction-scale":
            assert 1.5 * numpy[family] < c["fail"] < 2 * numpy[family], (c["fail"], numpy[family])
        else:
            assert abs(c["fail"] - numpy[family]) <= 0.03 * c["cases"], (family, c["fail"], numpy[family])
    assert quotes(section(14, "The two C++ builds"), "as often to within 3 % of each family's cases")


def test_the_stable_builds_worst_answer_is_quoted_as_measured(cpp):
    fams = cpp["stable"][0]["families"]
    family = max(fams, key=lambda f: fams[f]["worst"])
    worst = f"{fams[family]['worst']:.2f}"
    assert quotes(section(14, "The two C++ builds"), f"its worst answer is {worst} × tolerance (in `{family}`)")
    assert quotes(section(11, "Reading the report"), f"the stable C++ build's worst is {worst})"), worst


def test_the_report_excerpts_are_what_the_runner_prints(cpp):
    printed = " ".join(cpp["lab"][1].split())
    blocks = re.findall(r"```text\n(.*?)```", section(11, "Reading the report"), re.S)[:2]
    for line in "".join(blocks).splitlines():
        if line.strip() and "..." not in line:
            assert " ".join(line.split()) in printed, line


def test_the_digits_overflow_and_normals_excerpts_are_what_the_runner_prints(tmp_path):
    """Chapter 11's excerpts of the report's digit count, overflow and normals: the hand-made
    vectors answered by the drivers of tests/runner_vectors.py."""
    import runner_vectors
    vectors_dir = runner_vectors.write(tmp_path / "vectors")
    printed = ""
    for i, (precision, transform) in enumerate(runner_vectors.SPEC_DRIVERS.values()):
        script = tmp_path / f"driver{i}.py"
        script.write_text(runner_vectors.driver_script(transform))
        printed += subprocess.run([sys.executable, "-m", "conformance", "run", "--precision", precision,
                                   "--vectors", str(vectors_dir), "--", sys.executable, str(script)],
                                  cwd=ROOT, capture_output=True, text=True).stdout
    printed = " ".join(printed.split())
    blocks = re.findall(r"```text\n(.*?)```", section(11, "Digits, overflow and normals"), re.S)
    assert len(blocks) == 2
    for line in "".join(blocks).splitlines():
        if line.strip() and "..." not in line:
            assert " ".join(line.split()) in printed, line


def test_the_run_problems_excerpt_is_what_the_runner_prints(tmp_path):
    """Chapter 11's excerpt of a run's problems: the hand-made vectors answered by the driver of
    tests/runner_vectors.py that answers badly and crashes."""
    import runner_vectors
    vectors_dir = runner_vectors.write(tmp_path / "vectors")
    script = tmp_path / "my_driver"
    script.write_text(runner_vectors.SPEC_CRASH_DRIVER)
    done = subprocess.run([sys.executable, "-m", "conformance", "run", "--precision", "binary64",
                           "--vectors", str(vectors_dir), "--", sys.executable, str(script)],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 1, done.stdout + done.stderr
    printed = " ".join(done.stdout.split())
    block, = [b for b in re.findall(r"```text\n(.*?)```", section(11, "Reading the report"), re.S)
              if "killed by SIGSEGV" in b]
    assert block.splitlines()[1] == done.stdout.splitlines()[1]      # the run's problem, below the title
    for line in block.splitlines():
        if line.strip() and "..." not in line:
            assert " ".join(line.split()) in printed, line


def test_the_strict_grade_excerpt_is_what_the_runner_prints(tmp_path):
    """Chapter 11's excerpt of --max-ulps: the hand-made vectors answered by the driver of
    tests/runner_vectors.py that moves two answers by whole binary32 numbers."""
    import runner_vectors
    vectors_dir = runner_vectors.write(tmp_path / "vectors")
    precision, options, transform = runner_vectors.STRICT_DRIVER
    script = tmp_path / "driver.py"
    script.write_text(runner_vectors.driver_script(transform))
    text = section(11, "A strict grade")
    assert quotes(text, f"`run --precision {precision} {' '.join(options)}`"), options
    done = subprocess.run([sys.executable, "-m", "conformance", "run", "--precision", precision,
                           "--vectors", str(vectors_dir), *options, "--", sys.executable, str(script)],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 1, done.stdout + done.stderr
    printed = " ".join(done.stdout.split())
    block, = re.findall(r"```text\n(.*?)```", text, re.S)
    for line in block.splitlines():
        if line.strip() and "..." not in line:
            assert " ".join(line.split()) in printed, line


def test_the_strict_grade_names_the_flags_it_leaves_out():
    from conformance.flags import CERTAIN, UNCERTAIN
    text = prose(section(11, "A strict grade"))
    listed = re.search(r"carries a flag that makes the outcome itself uncertain, so that no error in ulps "
                       r"is owed: (.*?) \(chapter 13", text).group(1)
    assert set(re.findall(r"`([a-z0-9-]+)`", listed)) == UNCERTAIN
    assert all(f"`{flag}`" in text for flag in CERTAIN)


# -- the reference through the runner: chapter 11, "One command" --------------

def test_the_references_summary_line_is_what_the_runner_prints(reference_report):
    line = next(l for l in reference_report.render().splitlines() if l.startswith(("PASS:", "FAIL:")))
    cases = sum(int(n) for n in re.findall(r"(\d+) (?:passed|acceptable|failed)", line))
    assert quotes(section(11, "One command"), f"ends in `{line}` ({cases} cases;"), line


# -- snapshots of generated reports: chapters 10 and 12 ------------------------

def test_the_cross_validation_table_is_the_committed_report():
    report = json.loads((ROOT / "conformance/crossval/report.json").read_text())
    sums = collections.defaultdict(collections.Counter)
    for family, oracles in report["families"].items():
        for oracle, cell in oracles.items():
            sums[(family.split("/")[0], oracle)].update(agreed=cell["agreed"], ambiguous=cell["ambiguous"])
    oracles = ["trimesh-embree", "trimesh-numpy", "mitsuba-scalar_rgb", "mitsuba-llvm_ad_rgb"]
    for row in table(section(10, "Results"), "file"):
        stem = row[0]
        assert row[1] == str(report["files"][f"{stem}.json"]), row
        for oracle, cell in zip(oracles, row[2:]):
            if (stem, oracle) not in sums:
                assert cell == "not applicable", row
            else:
                s = sums[(stem, oracle)]
                assert cell == f"{s['agreed']} / {s['ambiguous']}", (row, oracle)


def test_the_cross_validation_sentences_are_the_committed_report():
    report = json.loads((ROOT / "conformance/crossval/report.json").read_text())
    cells = [(family.split("/")[0], oracle, cell) for family, oracles in report["families"].items()
             for oracle, cell in oracles.items() if not oracle.startswith("reference~")]

    def total(key, oracle):
        return sum(c[key] for _, o, c in cells if o == oracle)

    def worst(stems, oracles):
        return max(c["worst_multiple"] or 0 for s, o, c in cells if s in stems and o in oracles)

    mitsuba = ("mitsuba-scalar_rgb", "mitsuba-llvm_ad_rgb")
    trimesh = ("trimesh-embree", "trimesh-numpy")
    text = prose(section(10, "Results"))
    m = re.search(r"\(([\d,]+) points and normals in `scalar_rgb`; (\d+) normals", text)
    assert m and number(m.group(1))[0] == total("checked", "mitsuba-scalar_rgb:point"), m
    assert int(m.group(2)) == total("ambiguous", "mitsuba-scalar_rgb:normal")
    m = re.search(r"Mitsuba (\S+) \(t\), (\S+) \(`point_at`\), (\S+) \(points\); "
                  r"trimesh (\S+) for spheres \(the shell bound, attained\) and (\S+) for planes", text)
    assert m, "the sentence on the worst multiples is not there"
    measured = [worst({"sphere", "plane", "scene"}, mitsuba), worst({"point_at"}, mitsuba),
                worst(set(STEMS), tuple(o + ":point" for o in mitsuba)),
                worst({"sphere"}, trimesh), worst({"plane"}, trimesh)]
    for quoted, value in zip(m.groups(), measured):
        assert same(quoted, value), (m.group(0), measured)


def tables_md():
    """{method: cells} of each table in spec/figures/numerics/tables.md, by its heading."""
    text = (SPEC / "figures/numerics/tables.md").read_text()
    out = {}
    for part in re.split(r"^## ", text, flags=re.M)[1:]:
        heading = part.split("\n", 1)[0]
        out[heading] = {plain(r[0]): r for r in table(part)}
    return text, out


def test_the_snapshot_is_the_published_one():
    text, _ = tables_md()
    m = re.search(r"(\d{4})-(\d\d)-(\d\d) (\d\d:\d\d) UTC, commit (\w+)", text)
    import calendar
    year, month, day, time, commit = m.groups()
    quoted = f"on {int(day)} {calendar.month_name[int(month)]} {year} at {time} UTC, commit `{commit}`"
    assert quotes((SPEC / "12-numerics.md").read_text(), quoted), quoted


def test_the_speed_table_is_the_published_one():
    _, tables = tables_md()
    speed = tables["Throughput and error on the benchmark's rays"]
    vectors = tables["Closest hit graded against the conformance vectors"]
    for row in table(section(12, "Speed against error"), "method"):
        method = plain(row[0])
        published = speed[method]
        value, half = number(published[3])
        assert same(row[1], value, half), (method, row[1], published[3])
        mx, _, p99 = [s.strip() for s in published[4].split(",")[0].split("/")]
        q_max, q_p99 = [s.strip() for s in row[2].split("/")]
        assert same(q_max, *number(mx)) and same(q_p99, *number(p99)), (method, row[2], published[4])
        shares = re.match(r"([\d.]+) / ([\d.]+) / ([\d.]+) %(?: \((\d+) sampled\))?$", row[3])
        assert shares, row[3]
        graded = vectors[method]
        for quoted, cell in zip(shares.groups()[:3], graded[2:5]):
            assert same(quoted, *number(cell)), (method, row[3], graded[1:5])
        assert shares.group(4) in (None, graded[1]), (method, row[3], graded[1])


def test_the_conditioning_table_is_the_published_one():
    _, tables = tables_md()
    published = tables["Error by conditioning (the 1-ulp goal)"]
    for row in table(section(12, "Error by conditioning"), "method"):
        methods = re.findall(r"`([^`]+)`", row[0])
        counts = re.search(r"\(([\d / ]+) cases\)", row[0])
        for method in methods:
            cells = published[method]
            assert (row[1] == "none") == (cells[1] == "–"), (method, row[1], cells[1])
            for quoted, cell in zip(row[2:], cells[2:]):
                mx, p99, n, share = re.match(r"(\S+) / (\S+) \((\d+); ([\d.]+) % ≤ 1 ulp\)", cell).groups()
                q = re.match(r"(\S+) / (\S+), ([\d.]+) %", quoted).groups()
                assert same(q[0], *number(mx)) and same(q[1], *number(p99)), (method, quoted, cell)
                assert same(q[2], *number(share)), (method, quoted, cell)
            if counts:
                assert counts.group(1).split(" / ") == [
                    re.search(r"\((\d+);", c).group(1) for c in cells[2:]], (method, counts.group(1))


def test_the_goal_ratios_are_the_published_ones():
    text, _ = tables_md()
    published = re.findall(r"([\d.]+) \(rounds: ([\d.]+) … ([\d.]+)\)", text.split("\n## Goals\n")[1])
    quoted = re.findall(r"([\d.]+) \[([\d.]+) … ([\d.]+)\]", section(12, "The goals, and how far we got"))
    assert quoted
    for triple in quoted:
        assert any(all(same(q, *number(p)) for q, p in zip(triple, row)) for row in published), triple


def test_the_profile_table_is_the_published_one():
    """Chapter 12's profile table ("What limits the speed") is the snapshot's, cell for
    cell, and every ratio the section's prose quotes is one of its cells'."""
    text, tables = tables_md()
    published = tables["What the stable kernel's time goes to"]
    limits = section(12, "What limits the speed")
    rows = table(limits, "kernel")
    assert rows
    for row in rows:
        assert plain(row[0]) in published, row[0]
        assert [plain(c) for c in row] == [plain(c) for c in published[plain(row[0])]], row
    cells = " ".join(" ".join(r) for r in published.values())
    after_the_table = limits.split("\n\n", 3)[-1]
    quoted = re.findall(r"[\d.]+ \[[\d.]+ … [\d.]+\]", prose(after_the_table))
    assert quoted
    for q in quoted:
        assert q in cells, q


def test_the_goals_accuracy_figures_are_the_published_ones():
    """The unbounded accuracy figures chapter 12's goals table quotes: the share of
    regular vector cases within 1 ulp and the worst bench-ray error, stable binary64."""
    text, _ = tables_md()
    goals = {plain(r[0]): r[1] for r in table(text.split("\n## Goals\n")[1])}
    share = goals["stable binary64 share within 1 ulp on vectors not flagged"]
    worst = goals["stable binary64 max ulps, bench rays with kappa <= 100"]
    chapter = prose(section(12, "The goals, and how far we got"))
    assert f"{100 * float(share):.1f} % of the regular vector cases within 1 ulp" in chapter
    assert f"{worst} ulps at most on the bench rays" in chapter


def test_the_ceilings_and_fallbacks_quoted_are_the_published_ones():
    """The memory-bound ceilings and the rounds-once kernels' share of rays left to
    numpy, wherever chapter 12 quotes them, are the snapshot's sentences' numbers."""
    text, _ = tables_md()
    chapter = prose((SPEC / "12-numerics.md").read_text())
    published = prose(text)
    ceilings = re.findall(r"binary(?:32|64): [\d.]+ [kM] rays/s \(\d+ bytes a ray, [\d.]+ GB/s\)", chapter)
    shares = re.findall(r"`jit-rounded-(?:32|64)` [\d.e+-]+ %", chapter)
    assert ceilings and shares
    for quoted in ceilings + shares:
        assert quoted in published, quoted


def test_a_quoted_sentence_is_found_however_its_paragraph_is_wrapped():
    """The matcher itself: a reflowed paragraph, a block quote's markers or a link do not
    hide a sentence, and a different sentence is not found."""
    wrapped = "The stable build's worst\nanswer is 0.51 × tolerance.\n> Measured on\n> 1 May."
    assert quotes(wrapped, "worst answer is 0.51 ×\ntolerance")
    assert quotes(wrapped, "tolerance. Measured on 1 May.")
    assert not quotes(wrapped, "worst answer is 0.52")
    assert not quotes(wrapped, "worstanswer")
    linked = ('as [chapter 13](13-exact-values-and-tolerances.md)\n'
              '("[Tolerances](13-exact-values-and-tolerances.md#tolerances)")')
    assert quotes(linked, 'as chapter 13 ("Tolerances")')

"""Diagnoses before formula hints: wrong drivers graded on the committed vectors, each told
its real cause first (issue 19, item 2).

Each driver is a real one with one thing wrong: the rounds-once client computing in binary32
graded at binary64, a driver printing a fixed six decimals (JavaScript's toFixed(6)), a driver
that normalizes the ray as D/√(D·D) without scaling, and a normal computed for the wrong
object.  The report must name the cause first and keep the formulas' hints out of what it
explains.
"""
import math
import subprocess
import sys

import pytest

import committed_vectors
import runner_vectors
from conformance.runner import diagnose

PY = sys.executable
ROUNDED32 = [PY, "-m", "conformance.clients.python", "--rounded", "binary32"]


@pytest.fixture(autouse=True)
def vectors_needed():
    committed_vectors.require()


def run(precision, families, command, *options):
    """(exit status, report text) of run on the committed vectors' `families`."""
    picked = [arg for family in families for arg in ("--family", family)]
    done = subprocess.run([PY, "-m", "conformance", "run", "--precision", precision, *picked,
                           *options, "--", *command], capture_output=True, text=True, timeout=300)
    assert "Traceback" not in done.stdout + done.stderr, done.stdout + done.stderr
    return done.returncode, done.stdout


def hints_of(out, group):
    """The hint lines of `group`'s block in the report."""
    block = out[out.index(f"\n{group}: "):].split("\n\n")[0].splitlines()
    return [line for line in block if line.startswith("  hint")]


def driver(tmp_path, transform=None, source=None):
    script = tmp_path / "driver.py"
    script.write_text(source if source is not None else runner_vectors.driver_script(transform))
    return [PY, str(script)]


def test_binary32_answers_at_binary64_are_told_the_precision(tmp_path):
    families = ["sphere/far-sphere", "sphere/random", "scene/room", "normal_at/random"]
    status, out = run("binary64", families, ROUNDED32)
    assert status == 1
    lines = out.splitlines()
    said = [i for i, line in enumerate(lines) if line.startswith("Diagnosis: ")]
    assert [lines[i] for i in said] == [
        "Diagnosis: every answer is a binary32 number (of those whose exact value is no binary32 "
        "number): did you mean --precision binary32?"], out
    failed = int(out.splitlines()[-1].split(" failed")[0].rsplit(", ", 1)[1])
    assert lines[said[0] + 1].startswith(f"  {failed} of the {failed} failures are explained by it")
    for group in families:
        hints = hints_of(out, group)
        assert hints[0].startswith("  hint ["), hints
        assert "the answers are binary32 numbers, graded at binary64" in hints[0]
        assert not [h for h in hints if "b² − 4ac" in h], hints     # chapter 5 is not blamed
    # the same driver at its own precision: no such diagnosis
    status, out = run("binary32", families[:2], ROUNDED32)
    assert status == 0 and "Diagnosis" not in out, out


def test_a_binary64_driver_is_not_told_it_computes_in_binary32(tmp_path):
    status, out = run("binary64", ["sphere/far-sphere"], driver(tmp_path, """
        def transform(case, words):     # every t moved by 2^-20 of itself: wrong, and binary64
            return words[:2] + [w if float(w) == -1 else repr(float(w) * (1 + 2.0 ** -20))
                                for w in words[2:]]
        """))
    assert status == 1 and "Diagnosis" not in out and "--precision binary32" not in out, out
    assert "binary32 number" not in out


def test_fixed_decimals_are_said_and_tiny_t_not_blamed_on_decisions(tmp_path):
    fixed = driver(tmp_path, """
        def transform(case, words):     # JavaScript's t.toFixed(6), the count as an integer
            head = 2 if words[0].startswith(('sphere/', 'scene/')) else 1
            return words[:head] + [w if w == 'error' else '%.6f' % float(w) for w in words[head:]]
        """)
    families = ["sphere/exact-tiny-t", "sphere/far-sphere", "plane/random"]
    status, out = run("binary64", families, fixed)
    assert status == 1
    assert "Digits:" not in out            # large values carry 17 digits and more
    lines = out.splitlines()
    first = next(line for line in lines if line.startswith("Diagnosis: "))
    assert first.startswith("Diagnosis: your answers are printed with a fixed 6 digits after the point"), first
    for group in families:
        hints = hints_of(out, group)
        assert "printed with a fixed number of decimals" in hints[0], hints
        assert not [h for h in hints if "b² − 4ac" in h or "t ≥ 0" in h or "decision" in h], hints
    tiny = out[out.index("\nsphere/exact-tiny-t: "):].split("\n\n")[0]
    assert "decision 1" not in tiny and "two different roots printed alike" in tiny, tiny


def test_a_driver_printing_digits_is_not_told_about_decimals(tmp_path):
    status, out = run("binary64", ["sphere/random"], driver(tmp_path, runner_vectors.printed_with("%.17g")))
    assert status == 0 and "decimals" not in out, out


NAIVE_NORMALIZATION = """\
import math
import sys
sys.path.insert(0, {root!r})
from conformance.clients.python.adapter import answer


def naive(line):
    # the ray normalized as D/sqrt(D.D) in binary64, unscaled; the reference then gets normalize=0
    w = line.split()
    if w[0] in ("sphere", "plane", "scene", "point_at") and w[2] == "1":
        D = [float.fromhex(x) for x in w[6:9]]
        n = math.sqrt(sum(x * x for x in D))
        w[2] = "0"
        w[6:9] = [(x / n).hex() if n and math.isfinite(n) else "0x1p+0" for x in D]
    return " ".join(w)


for line in sys.stdin:
    reply = answer(naive(line))
    if reply is not None:
        print(reply)
"""


def test_the_rays_normalization_out_of_range_is_said_before_sphere_hints(tmp_path):
    command = driver(tmp_path, source=NAIVE_NORMALIZATION.format(root=str(runner_vectors.ROOT)))
    families = ["sphere/direction-scale", "sphere/range-binary64"]
    status, out = run("binary64", families, command)
    assert status == 1
    lines = out.splitlines()
    said = [line for line in lines if line.startswith("Diagnosis: ")]
    assert said and said[0].startswith("Diagnosis: some rays have normalize=1 and D·D past the range of binary64")
    for group in families:
        hints = hints_of(out, group)
        assert "the ray has normalize=1 and D·D overflows or is subnormal" in hints[0], hints
        assert not [h for h in hints if "b² − 4ac" in h or "a = D·D" in h], hints


def test_the_rays_range_is_a_property_of_the_inputs(committed_suite):
    """D·D out of range with normalize=1, at the precision; with normalize=0 it is the
    sphere's problem (the family hint's), not the ray's."""
    by_precision = {"binary32": set(), "binary64": set()}
    for case in committed_suite.cases.values():
        for precision in case.results:
            if diagnose.RAY_RANGE in diagnose.input_problems(case, precision):
                assert case.input["ray"]["normalize"]
                by_precision[precision].add(case.group)
    assert {"sphere/huge-radius", "sphere/tiny-radius", "sphere/direction-scale"} <= by_precision["binary32"]
    assert {"sphere/range-binary64", "sphere/direction-scale"} <= by_precision["binary64"]
    assert "sphere/random" not in by_precision["binary32"] | by_precision["binary64"]


def turned(normal, angle=1e-3):
    """`normal` turned about the z axis by `angle` (its length kept): off in direction alone."""
    x, y, z = normal
    c, s = math.cos(angle), math.sin(angle)
    return [x * c - y * s, x * s + y * c, z] if abs(z) < 0.9 else [x, y * c - z * s, y * s + z * c]


NORMAL_WORDS = [
    # (object, the normal answered, what the first hint says, what it must not say)
    ("sphere", lambda n: [-x for x in n], "normal_at(X) of a sphere", "toward the ray"),
    ("sphere", lambda n: [2 * x for x in n], "normal_at(X) divides X − C", "plane"),
    ("sphere", turned, "there is no ray, t or hit point", "an inaccurate t"),
    ("plane", lambda n: [-x for x in n], "the plane's is N/|N|", "X − C"),
    ("plane", lambda n: [2 * x for x in n], "the plane's normal is N/|N|", "X − C"),
    ("plane", turned, "the plane's is N/|N| rounded", "X − C"),
]


@pytest.mark.parametrize("kind, change, says, not_said", NORMAL_WORDS)
def test_normal_hints_are_worded_for_normal_at_and_planes(committed_suite, kind, change, says, not_said):
    """normal_at has no t and no hit point, and a plane's normal is no chapter 5's."""
    from conformance.runner import answers, hints
    from conformance.runner.grading import grade
    case = next(c for c in committed_suite.cases.values()
                if c.group == "normal_at/random" and kind in c.input["object"])
    normal = change(case.expected["normal"])
    answer = answers.read(f"{case.id} " + " ".join(map(repr, normal)),
                          {case.id: case.operation}).by_id[case.id]
    verdict = grade(case, answer, "binary64")
    hint = hints.for_family(case.group, [verdict])[0][0]
    assert says in hint.text and not_said not in hint.text, hint.text
    chapter = "spec/04-plane.md" if kind == "plane" else "spec/05-sphere.md"
    assert hint.sections[0].file == chapter, hint


def test_a_scene_hit_on_a_plane_gets_the_planes_normal_hint(committed_suite):
    from conformance.runner import answers, hints
    from conformance.runner.grading import grade
    case = next(c for c in committed_suite.cases.values() if c.group == "scene/room"
                and c.expected.get("index", -1) >= 0
                and "plane" in c.input["scene"]["objects"][c.expected["index"]])
    n = case.expected["normal"]
    text = f"{case.id} {case.expected['index']} {case.expected['t']!r} " + " ".join(repr(-x) for x in n)
    verdict = grade(case, answers.read(text, {case.id: "scene"}).by_id[case.id], "binary64")
    assert "plane-normal-flipped" in verdict.tags, verdict
    hint = hints.for_family(case.group, [verdict])[0][0]
    assert hint.sections[0].file == "spec/04-plane.md" and "the plane's" in hint.text, hint


# -- hints that read the answer (issue 18, item 4) -------------------------------------------

def variant(name, precision="binary64"):
    return [PY, "-m", "conformance.variants.client", "--precision", precision, name]


def test_a_dropped_zero_root_is_told_the_missing_root_is_exactly_0():
    """A driver that counts only t > 0 (the mutant sphere-t-gt-0, on the stable formulation,
    which already computes the roots as q/a, c/q) is told what its answer shows — the missing
    root is exactly 0 — not to use the cure it has."""
    families = ["sphere/zero-root"]
    status, out = run("binary64", families, variant("sphere-t-gt-0"))
    assert status == 1
    for group in families:
        hints = hints_of(out, group)
        assert hints[0].startswith("  hint [") and "the missing root is exactly 0" in hints[0], hints
        assert not [h for h in hints if "q/a, c/q" in h or "b² − 4ac cancels" in h], hints
    assert ": the missing root is exactly 0" in out


def test_a_missed_exact_tangent_is_told_the_tangent_is_exact():
    """A zero discriminant taken as a miss (the mutant tangent-miss) is told that the tangent
    is exact, not that b² − 4ac cancels or that the ray is nearly tangent."""
    status, out = run("binary64", ["sphere/tangent"], variant("tangent-miss"))
    assert status == 1
    hints = hints_of(out, "sphere/tangent")
    assert any("count 0 where the tangent is exact" in h for h in hints), hints
    assert not [h for h in hints if "b² − 4ac cancels" in h or "nearly tangent" in h], hints


def test_the_correct_formulations_pass_where_they_once_were_told_otherwise():
    """Mitsuba's origin shift and the unit sphere in object space, once failed here (issue 18),
    now pass: the one right answer is claimed only where every formulation gives it."""
    for name, families in (("origin-shift", ["sphere/far-sphere", "sphere/origin-on-surface"]),
                           ("object-space", ["sphere/tangent"])):
        status, out = run("binary64", families, variant(name))
        assert status == 0, out[-3000:]


def test_a_zero_root_answered_one_ulp_below_0_is_said_so(tmp_path):
    """A driver whose exact root 0 comes out one ulp below 0 (of the radius or the other root)
    and is reported: not 'a negative t was reported as a hit' (a logic error), but a rounding
    of an exact 0."""
    status, out = run("binary64", ["sphere/origin-on-surface"], driver(tmp_path, """
        def transform(case, words):
            D = [float.fromhex(x) for x in case[6:9]]
            length = 1.0 if case[2] == '1' else math.hypot(*D)      # t in units of |D|
            roots = words[2:2 + int(words[1])]                          # not the absent -1
            scale = max([float.fromhex(case[12]) / length] + [abs(float(w)) for w in roots])
            return [w if i < 2 or float(w) != 0 else repr(-math.ulp(scale)) for i, w in enumerate(words)]
        """))
    assert status == 1
    hints = hints_of(out, "sphere/origin-on-surface")
    assert "a root a few ulps below 0 where the exact root is 0" in hints[0], hints
    assert not [h for h in hints if "a negative t was reported" in h or "q/a, c/q" in h], hints


def test_a_root_far_behind_the_origin_is_still_a_negative_t(tmp_path):
    status, out = run("binary64", ["sphere/origin-inside"], driver(tmp_path, """
        def transform(case, words):     # the root behind the origin kept: (2, t0 < 0, t1)
            return words
        """), "--worst", "1")
    assert status == 0      # the reference itself passes; now the wrong one
    status, out = run("binary64", ["sphere/origin-inside"], driver(tmp_path, """
        def transform(case, words):
            return [words[0], '2', '-1.5', words[2]] if words[1] == '1' else words
        """))
    hints = hints_of(out, "sphere/origin-inside")
    assert "a negative t was reported as a hit" in hints[0], hints


def test_fixed_decimals_are_told_from_significant_digits():
    """Ten numbers with six decimals are fixed printing, whatever their size (toFixed writes
    1e+21 and above with an exponent); a %g or %.17g mix is not; hex floats never are."""
    from conformance.runner.digits import Carried

    def fixed(lines):
        carried = Carried()
        for line in lines:
            carried.see(line.split())
        return carried.fixed

    toFixed = [f"sphere/x/{i:04d} 2 {0.5 + i:.6f} {123456789.25 * 10 ** i:.6f}" for i in range(5)]
    assert fixed(toFixed) == 6
    assert fixed(toFixed + ["plane/x/0009 1e+21"]) == 6
    assert fixed(toFixed + ["plane/x/0009 1e-07"]) is None
    assert fixed(toFixed + ["plane/x/0009 0.5"]) is None
    assert fixed(toFixed[:4]) is None                    # eight numbers: too few to say
    assert fixed([f"plane/x/{i:04d} {0.1 * (i + 1)!r}" for i in range(12)]) is None
    assert fixed(toFixed + ["plane/x/0009 0x1.8p+1"]) is None

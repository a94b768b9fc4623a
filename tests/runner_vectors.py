"""Hand-made vectors in the spec/09 format, for testing the runner without the generated suite.

The expected values are worked out by hand (simple axis-aligned cases, whose
roots are exact small numbers); the tolerances are a plain relative width,
enough to test grading, not the suite's derived tolerances.
"""
import json
import textwrap
from decimal import Decimal, getcontext
from pathlib import Path

from conformance.suite import BINARY64_ONLY, FLAT_HEADER, FORMAT_VERSION

WIDTH = {"binary32": 1e-5, "binary64": 1e-12}
TIGHT = {"binary32": 4 * 2.0 ** -24, "binary64": 4 * 2.0 ** -53}
MODEL = {"K": 8, "u": {"binary32": 2.0 ** -24, "binary64": 2.0 ** -53}}
"""The fixture's tolerance model as its headers write it: the constants a normal's length is
graded with (| |n| - 1 | <= K u)."""
"""Four units of roundoff: a tolerance as narrow as the suite's well-conditioned cases'."""


def interval(t, precision, width=WIDTH):
    w = width[precision] * max(abs(t), 1.0)
    return [t - w, t + w]


def hits(count, ts, precisions=("binary32", "binary64"), acceptable=(), width=WIDTH):
    """results for a sphere or plane case: valid, then (count, ts, flags) acceptables."""
    out = {}
    for p in precisions:
        out[p] = [{"result": "valid", "count": count, "t": [interval(t, p, width) for t in ts]}]
        for c, extra, flags in acceptable:
            out[p].append({"result": "acceptable", "count": c,
                           "t": [interval(t, p, width) for t in extra], "flags": flags})
    return out


def chord(cx, cy):
    """The roots cx -+ sqrt(1 - cy^2) of the ray from the origin along +x and the unit sphere at
    (cx, cy, 0), each rounded once to binary64 (worked out in 40 decimal digits)."""
    getcontext().prec = 40
    half = (1 - Decimal(cy) ** 2).sqrt()
    return [float(Decimal(cx) - half), float(Decimal(cx) + half)]


def ray(P, D, normalize=True):
    return {"origin": list(map(float, P)), "direction": list(map(float, D)), "normalize": normalize}


def hexes(tree):
    if isinstance(tree, dict):
        return {k: hexes(v) for k, v in tree.items()}
    if isinstance(tree, list):
        return [hexes(v) for v in tree]
    if isinstance(tree, bool) or not isinstance(tree, (int, float)):
        return tree
    return float(tree).hex()


def sphere_case(id_, family, P, D, C, r, count, ts, normalize=True, flags=(), **kw):
    case = {"id": id_, "family": family, "flags": list(flags), "comment": kw.get("comment", ""),
            "input": {"ray": ray(P, D, normalize), "sphere": {"center": list(map(float, C)), "radius": float(r)}},
            "expected": {"count": count, "t": [float(t) for t in ts]},
            "results": kw.get("results") or hits(count, ts, kw.get("precisions", ("binary32", "binary64")),
                                                  kw.get("acceptable", ()), kw.get("width", WIDTH))}
    line = ["sphere", id_, "1" if normalize else "0", *[float(x).hex() for x in (*P, *D, *C, r)]]
    return case, line


def plane_case(id_, family, P, D, N, d, count, ts, normalize=True, flags=(), precisions=("binary32", "binary64")):
    case = {"id": id_, "family": family, "flags": list(flags), "comment": "",
            "input": {"ray": ray(P, D, normalize), "plane": {"normal": list(map(float, N)), "distance": float(d)}},
            "expected": {"count": count, "t": [float(t) for t in ts]}, "results": hits(count, ts, precisions)}
    line = ["plane", id_, "1" if normalize else "0", *[float(x).hex() for x in (*P, *D, *N, d)]]
    return case, line


def _object(kind, vec, scalar):
    if kind == "sphere":
        return {"sphere": {"center": list(map(float, vec)), "radius": float(scalar)}}
    return {"plane": {"normal": list(map(float, vec)), "distance": float(scalar)}}


def scene_case(id_, family, P, D, objects, index, t, normal, flags=()):
    """A scene case; the outcome carries the exact unit normal's intervals (format version 2)."""
    results = {p: [{"result": "valid", "index": index, "t": interval(t, p) if index >= 0 else []}]
               for p in ("binary32", "binary64")}
    if index >= 0:
        for p, outcomes in results.items():
            outcomes[0]["normal"] = [interval(n, p) for n in normal]
    expected = {"index": index} if index < 0 else {"index": index, "t": float(t), "normal": normal}
    case = {"id": id_, "family": family, "flags": list(flags), "comment": "",
            "input": {"ray": ray(P, D), "scene": {"objects": [_object(*o) for o in objects], "lights": []}},
            "expected": expected, "results": results}
    line = ["scene", id_, "1", *[float(x).hex() for x in (*P, *D)], str(len(objects))]
    for kind, vec, scalar in objects:
        line += [kind, *[float(x).hex() for x in (*vec, scalar)]]
    return case, line


def normal_case(id_, family, obj, X, normal):
    """A normal_at case of `obj` (kind, vector, scalar) at the point X; normal None: an error."""
    results = {p: [{"result": "valid", "error": True} if normal is None else
                   {"result": "valid", "normal": [interval(n, p) for n in normal]}]
               for p in ("binary32", "binary64")}
    expected = ({"error": "invalid-argument", "argument": "point"} if normal is None
                else {"normal": [float(n) for n in normal]})
    case = {"id": id_, "family": family, "flags": [], "comment": "",
            "input": {"object": _object(*obj), "point": list(map(float, X))},
            "expected": expected, "results": results}
    kind, vec, scalar = obj
    return case, ["normal_at", id_, kind, *[float(x).hex() for x in (*vec, scalar, *X)]]


def error_case(id_, operation, words, argument):
    case = {"id": id_, "family": argument, "flags": [], "comment": "",
            "input": {"line": " ".join(words)},
            "expected": {"error": "invalid-argument", "argument": argument},
            "results": {p: [{"result": "valid", "error": True}] for p in ("binary32", "binary64")}}
    return case, [operation, id_, *words]


def build():
    """{operation: [(case, flat words)]}."""
    o, x, y, z = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    return {
        "sphere": [
            sphere_case("sphere/lab-example/0000", "lab-example", o, x, (2, 0, 0), 1, 2, [1, 3]),
            sphere_case("sphere/tangent/0000", "tangent", y, x, (5, 0, 0), 1, 1, [5],
                        acceptable=[(0, [], ["near-tangent"]), (2, [5, 5], ["near-tangent"])]),
            sphere_case("sphere/behind/0000", "behind", o, x, (-5, 0, 0), 1, 0, []),
            sphere_case("sphere/inside/0000", "inside", (2, 0, 0), x, (2, 0, 0), 1, 1, [1]),
            sphere_case("sphere/normalize/0000", "normalize", o, (2, 0, 0), (4, 0, 0), 1, 2, [3, 5]),
            sphere_case("sphere/normalize/0001", "normalize", o, (2, 0, 0), (4, 0, 0), 1, 2, [1.5, 2.5],
                        normalize=False),
            # t = 65536 -+ sqrt(7/16); binary32's lab formula sees a tangent ray here.
            sphere_case("sphere/far-sphere/0000", "far-sphere", o, x, (65536, 0.75, 0), 1, 2,
                        [65535.338562172234, 65536.661437827766],
                        results={p: [{"result": "valid", "count": 2,
                                      "t": [[65535.33, 65535.35], [65536.65, 65536.67]]}]
                                 for p in ("binary32", "binary64")}),
            sphere_case("sphere/binary64-range/0000", "binary64-range", o, x, (1e100, 0, 0), 1e99, 2,
                        [9e99, 1.1e100], flags=["binary64-range"], precisions=("binary64",)),
            # D·D = 2^-1340 underflows to 0 in binary64; L/r = 10 (the cancellation is no excuse)
            sphere_case("sphere/binary64-range/0001", "binary64-range", o, (2.0 ** -670, 0, 0), (10, 0, 0), 1,
                        2, [9 * 2.0 ** 670, 11 * 2.0 ** 670], normalize=False, flags=["binary64-range"],
                        precisions=("binary64",)),
            # roots 2.7e-6 apart: one intersection at binary32 (the valid outcome), two exactly
            sphere_case("sphere/merged/0000", "merged", o, x, (5, 1 - 2.0 ** -40, 0), 1, 2, chord(5, 1 - 2.0 ** -40),
                        results={"binary32": [{"result": "valid", "count": 1, "t": [interval(5, "binary32")]},
                                              {"result": "acceptable", "count": 2, "flags": ["close-roots"],
                                               "t": [interval(t, "binary32") for t in chord(5, 1 - 2.0 ** -40)]}],
                                 "binary64": hits(2, chord(5, 1 - 2.0 ** -40), ("binary64",))["binary64"]}),
            # roots that need every digit: a tolerance of four units of roundoff
            *[sphere_case(f"sphere/chord/{i:04d}", "chord", o, x, (cx, cy, 0), 1, 2, chord(cx, cy), width=TIGHT)
              for i, (cx, cy) in enumerate([(3, 0.5), (4, 0.25), (5, 0.75), (6, 0.375), (7, 0.625)])],
        ],
        "plane": [
            plane_case("plane/lab/0000", "lab", o, z, z, -2, 1, [2]),
            plane_case("plane/parallel/0000", "parallel", o, x, z, -2, 0, []),
            plane_case("plane/in-plane/0000", "in-plane", (0, 0, 2), x, z, -2, 0, []),
            plane_case("plane/behind/0000", "behind", (0, 0, 5), z, z, -2, 0, []),
            # N·N = 2^2000 would overflow binary64; D·N = 2^1001 and t = 10 do not
            plane_case("plane/binary64-range/0000", "binary64-range", o, (2, 0, 0), (2.0 ** 1000, 0, 0),
                       -10 * 2.0 ** 1000, 1, [10], flags=["binary64-range"], precisions=("binary64",)),
        ],
        "point_at": [
            ({"id": "point_at/basic/0000", "family": "basic", "flags": [], "comment": "",
              "input": {"ray": ray((1, 2, 3), (0, 3, 4)), "t": 5.0},
              "expected": {"point": [1.0, 5.0, 7.0]},
              "results": {p: [{"result": "valid", "point": [interval(v, p) for v in (1, 5, 7)]}]
                          for p in ("binary32", "binary64")}},
             ["point_at", "point_at/basic/0000", "1", *[float(v).hex() for v in (1, 2, 3, 0, 3, 4, 5)]]),
            # 1.75·2^127 + 2^126 = 2.25·2^127 is past the largest binary32: an error there alone
            ({"id": "point_at/range/0000", "family": "range", "flags": [], "comment": "",
              "input": {"ray": ray((1.75 * 2.0 ** 127, 0, 0), (1, 0, 0)), "t": 2.0 ** 126},
              "expected": {"point": [2.25 * 2.0 ** 127, 0.0, 0.0]},
              "results": {"binary32": [{"result": "valid", "error": True}],
                          "binary64": [{"result": "valid", "point": [interval(v, "binary64")
                                                                     for v in (2.25 * 2.0 ** 127, 0, 0)]}]}},
             ["point_at", "point_at/range/0000", "1",
              *[float(v).hex() for v in (1.75 * 2.0 ** 127, 0, 0, 1, 0, 0, 2.0 ** 126)]]),
        ],
        "scene": [
            scene_case("scene/basic/0000", "basic", o, z, [("sphere", (0, 0, 5), 1), ("plane", z, -10)],
                       0, 4, [0.0, 0.0, -1.0]),
            scene_case("scene/miss-first/0000", "miss-first", o, z,
                       [("sphere", (0, 5, 0), 1), ("sphere", (0, 0, 5), 1)], 1, 4, [0.0, 0.0, -1.0]),
            scene_case("scene/ties/0000", "ties", (0, 0, -5), z, [("plane", z, 0), ("sphere", (0, 0, 1), 1)],
                       0, 5, [0.0, 0.0, 1.0], flags=["exact-tie"]),
            # the plane 2z - 20 = 0 from below: its normal is N/|N| = (0, 0, 1), away from the ray
            scene_case("scene/plane-normal/0000", "plane-normal", o, z,
                       [("plane", (0, 0, 2), -20), ("sphere", (0, 5, 0), 1)], 0, 10, [0.0, 0.0, 1.0]),
            scene_case("scene/miss/0000", "miss", o, z, [("sphere", (0, 5, 0), 1)], -1, 0, None),
        ],
        "normal_at": normal_cases(),
        "errors": [
            error_case("errors/radius/0000", "sphere", ["1", *["0x0p+0"] * 3, "0x1p+0", "0x0p+0", "0x0p+0",
                                                        "0x1p+1", "0x0p+0", "0x0p+0", "0x0p+0"], "radius"),
            error_case("errors/nan/0000", "sphere", ["1", "nan", *["0x0p+0"] * 2, "0x1p+0", "0x0p+0", "0x0p+0",
                                                     "0x1p+1", "0x0p+0", "0x0p+0", "0x1p+0"], "origin"),
            error_case("errors/t/0000", "point_at", ["1", *["0x0p+0"] * 3, "0x1p+0", "0x0p+0", "0x0p+0",
                                                     "-0x1p+0"], "t"),
        ],
    }


def normal_cases():
    """normal_at cases, [(case, flat words)]: a sphere's outward normal, a plane's N/|N| (N not
    unit), and a sphere's center, which has no normal."""
    return [
        normal_case("normal_at/sphere/0000", "sphere", ("sphere", (1, 2, 3), 5), (4, 6, 3), [0.6, 0.8, 0.0]),
        normal_case("normal_at/plane/0000", "plane", ("plane", (0, 3, 4), -1), (7, 0, 0.25), [0.0, 0.6, 0.8]),
        normal_case("normal_at/center/0000", "center", ("sphere", (1, 2, 3), 5), (1, 2, 3), None),
    ]


ROOT = Path(__file__).resolve().parent.parent


def driver_script(transform):
    """A driver: the reference behind the protocol, each answer's words passed through
    `transform` — Python source defining transform(case words, answer words) -> answer words."""
    return textwrap.dedent(f"""\
        import math
        import sys
        sys.path.insert(0, {str(ROOT)!r})
        from conformance.clients.python.adapter import answer
        """) + textwrap.dedent(transform).strip() + textwrap.dedent("""

        for line in sys.stdin:
            reply = answer(line)
            if reply is not None:
                print(' '.join(transform(line.split(), reply.split())))
        """)


def printed_with(fmt):
    """The transform of a driver that prints every number with the C format `fmt`."""
    return f"""
        def transform(case, words):
            return words[:1] + [w if w == 'error' else {fmt!r} % float(w) for w in words[1:]]
        """


def off_by_ulps(precision, offsets):
    """The transform of a driver that moves chosen numbers of chosen answers by whole ulps:
    `offsets` maps a case id to {the answer word's index (1: the first after the id): k}; the
    reference's value is rounded to `precision`, then moved k of its numbers up (k < 0: down),
    and printed exactly."""
    return f"""
        import struct

        OFFSETS = {offsets!r}

        def step(x, k):
            if {precision!r} == 'binary64':
                for _ in range(abs(k)):
                    x = math.nextafter(x, math.copysign(math.inf, k))
                return x
            bits = struct.unpack('<i', struct.pack('<f', x))[0]      # x > 0: bits count up
            return struct.unpack('<f', struct.pack('<i', bits + k))[0]

        def transform(case, words):
            moved = OFFSETS.get(words[0], {{}})
            return [repr(step(float(w), moved[i])) if i in moved else w for i, w in enumerate(words)]
        """


def answering(table):
    """The transform of a driver that answers the cases of `table` (id -> answer words after
    the id) as given, and the others as the reference does."""
    return f"""
        TABLE = {table!r}

        def transform(case, words):
            return [words[0], *TABLE[words[0]]] if words[0] in TABLE else words
        """


STRICT_DRIVER = ("binary32", ["--max-ulps", "0.5", "--family", "sphere/lab-example", "--family", "sphere/chord",
                              "--family", "point_at/basic"],
                 off_by_ulps("binary32", {"sphere/lab-example/0000": {3: 1}, "point_at/basic/0000": {2: -2}}))
"""Chapter 11's excerpt of the strict grade (tests/test_spec_numbers.py runs it): the lab's
sphere answered with t2 one binary32 number up, the point_at's y two down."""

SPEC_DRIVERS = {
    # chapter 11's excerpts of the report's new parts (tests/test_spec_numbers.py runs them)
    "printed with %g": ("binary32", printed_with("%g")),
    "an overflow, a flipped normal, a plane's N as given": ("binary64", """
        def transform(case, words):
            if words[0] == 'plane/binary64-range/0000':
                return [words[0], 'inf']
            if words[0] == 'scene/basic/0000':
                return words[:3] + ['0', '0', '1']
            if words[0] == 'scene/plane-normal/0000':
                return words[:3] + ['0', '0', '2']
            return words
        """),
}

SPEC_CRASH_DRIVER = textwrap.dedent("""\
    import os, signal, sys
    sys.stdin.read()
    print('sphere/lab-example/0000 two 1 3')
    print('sphere/nope/0000 0 -1 -1')
    print('sphere/tangent/0000 1 5 -1')
    print('sphere/tangent/0000 1 5 -1')
    print('plane/lab/0000 nan', flush=True)
    sys.stderr.write('reading scene 2\\nsegmentation fault in Sphere::intersect\\n')
    sys.stderr.flush()
    os.kill(os.getpid(), signal.SIGSEGV)
    """)
"""Chapter 11's excerpt of the run's problems: a driver that answers badly, then crashes."""


def write(directory):
    """Write the fixture suite (JSON files and cases.txt) into `directory`; return it."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    lines, only64 = [FLAT_HEADER, "# hand-made fixture for tests/test_runner*.py"], [BINARY64_ONLY]
    for operation, cases in build().items():
        for case, _ in cases:
            case["input_hex"], case["expected_hex"] = hexes(case["input"]), hexes(case["expected"])
        document = {"format": "scenery-vectors", "format_version": FORMAT_VERSION, "generator_version": "fixture",
                    "operation": operation, "tolerance_model": MODEL, "families": {},
                    "flags": {name: {"description": text, "effect": "", "section": ""} for name, text in (
                        ("near-tangent", "the count may flip"), ("binary64-range", "binary64 only"),
                        ("exact-tie", "two objects at exactly the same t"),
                        ("close-roots", "one intersection or two"))},
                    "number_of_cases": len(cases), "cases": [c for c, _ in cases]}
        (directory / f"{operation}.json").write_text(json.dumps(document, indent=1))
        for case, words in cases:
            (lines if "binary32" in case["results"] else only64).append(" ".join(words))
    (directory / "cases.txt").write_text("\n".join(lines + only64) + "\n")
    return directory


def answer_bits(line):
    """An answer line's id and its words, each number as its hex float (which keeps the sign of
    zero; NaN as 'nan'), 'error' as it is: what two answers must share to be bit for bit alike."""
    from conformance.runner.numbers import parse_number
    words = line.split()

    def bits(word):
        x = parse_number(word)
        return "nan" if x is None or x != x else x.hex()
    return words[0], [w if w == "error" else bits(w) for w in words[1:]]


def bit_differences(output, cases, reference_answers, name):
    """(how many answers `output` holds, the lines where its answer to one of `cases` is not
    bit for bit the reference's) — a client held to the reference's own arithmetic."""
    answered = dict(answer_bits(line) for line in output.splitlines())
    differ = []
    for case in cases:
        _, expected = answer_bits(reference_answers[case.id])
        if answered.get(case.id) != expected:
            differ.append(f"{case.id}: {name} {answered.get(case.id)}, reference {expected}")
    return len(answered), differ

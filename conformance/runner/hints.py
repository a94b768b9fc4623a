"""Where the spec explains a failure: one table from families, flags and failure patterns to sections.

A key is `family:FILE/NAME` (a vector family), `flag:NAME` (a case flag,
its hint built from its record in conformance/flags.py), `tag:NAME` (a
pattern the grader saw in the answers, conformance/runner/grading.py) or
`operation:NAME` (the fallback for an operation).  The report prints, for
each failing family, the hint of the family, of the patterns its failures
show, and — if neither says anything — of its flags or operation.  Every
place is a Section (conformance/sections.py): a heading that exists.
"""
from typing import NamedTuple

from ..flags import FLAGS
from ..sections import Section, cite
from . import diagnose


class Hint(NamedTuple):
    key: str
    sections: tuple   # the Sections of the spec that explain it
    text: str

    @property
    def where(self):
        return cite(*self.sections)


def _loses(problem):
    return Section("spec/05-sphere.md", "Where the lab's formulas lose accuracy", problem)


def _stable(step="A formulation that keeps its accuracy"):
    return Section("spec/05-sphere.md", step, lead="the cure")


def _decision(n):
    return Section("spec/08-decisions.md", detail=f"decision {n}")


QUADRATIC = Section("spec/05-sphere.md", "The lab's quadratic")
PLANE_ACCURACY = Section("spec/04-plane.md", "Where it loses accuracy, and where it does not")
PLANE_INTERSECTION = Section("spec/04-plane.md", "Intersection")
CLOSEST_HIT = Section("spec/07-scene.md", "The closest hit")
TIES = Section("spec/07-scene.md", "Ties")
POINT_AT = Section("spec/02-ray.md", "The point at t")
T_MEASURES = Section("spec/02-ray.md", "What t measures")
ACCURACY = Section("spec/05-sphere.md", "How accurate is it?")
SPHERE_NORMAL = Section("spec/05-sphere.md", "The normal")
PLANE_NORMAL = Section("spec/04-plane.md")
NORMALIZING = Section("spec/02-ray.md", "Normalizing")
PROTOCOL = Section("spec/09-conformance.md", "The answer protocol")
SCALING = Section("spec/01-conventions.md", "Scaling by a power of two")
TOP_OF_RANGE = Section("spec/05-sphere.md", "The top of the range")
DIGITS = Section("spec/11-checking-an-implementation.md", "Digits, overflow and normals")
STRICT = Section("spec/11-checking-an-implementation.md", "A strict grade")
ROUNDING_ONCE = Section("spec/15-rounding-once.md", "Which formulation to pick", lead="answers that round once")

RANGE_CURE = ("the roots are representable: scale by powers of two, which is exact — D (spec/01-"
              "conventions.md, 'Scaling by a power of two'), and f = P − C with r together, since t "
              "scales with them")

TABLE = [
    # diagnoses: what the answers as a whole, or the ray, show (diagnose.DIAGNOSES), said first
    Hint("tag:binary32-answers", (Section("spec/09-conformance.md"),),
         "the answers are binary32 numbers, graded at binary64: the implementation computes in "
         "binary32 (the lab's float); grade it with --precision binary32, or compute in double"),
    Hint("tag:fixed-decimals", (DIGITS,),
         "answers printed with a fixed number of decimals (%.6f, toFixed(6)): an outcome matches "
         "within the rounding of the last decimal printed; print significant digits (%.17g, %.9g "
         "in binary32, %a; String(x) in JavaScript)"),
    Hint("tag:ray-out-of-range", (NORMALIZING, SCALING),
         "the ray has normalize=1 and D·D overflows or is subnormal at this precision: D/√(D·D) is "
         "then no unit vector, and every t built on it is wrong whatever the object; compute |D| "
         "with D scaled by a power of two first (or hypot)"),
    # what the inputs of a failing sphere case provoke (conformance/runner/diagnose.py)
    Hint("tag:discriminant-cancels", (_loses("problem 1"), _stable()),
         "the sphere is far away or small (L/r ≥ 5): b² − 4ac cancels, its relative error grows "
         "like u·(L/r)² (all digits gone at L/r ≈ 4·10³ in binary32, 10⁸ in binary64); compute it as "
         "4a(r − |l|)(r + |l|) with l = f − (b/2a)D"),
    Hint("tag:far-from-origin", (_loses("problem 2"), _stable("Work relative to the center")),
         "the ray origin and the sphere are far from the world origin: c = P·P + C·C − 2P·C − r² and "
         "P·D − D·C cancel; form f = P − C first"),
    Hint("tag:near-surface", (_loses("problem 3"), _stable("The roots without −b + √·")),
         "the origin is near the surface: −b + √(b² − 4ac) cancels for the small root; "
         "use q = −(b + sign(b)√disc)/2 and the roots q/a, c/q"),
    Hint("tag:out-of-range", (_loses("problem 4, range"), TOP_OF_RANGE),
         "a = D·D, b², 4ac, f·f or r² overflows or underflows the precision, or f = P − C itself "
         "overflows (P and C large with opposite signs): " + RANGE_CURE + "; where P − C overflows, "
         "P and C are halved first and the root found is half the true one"),
    # families and flags: what the cases stress
    Hint("family:sphere/far-sphere", (_loses("problem 1"), _stable()),
         "a unit sphere far away: b² − 4ac cancels"),
    Hint("family:sphere/far-from-origin", (_loses("problem 2"),), "the scene far from the world origin"),
    Hint("family:sphere/origin-near-surface", (_loses("problem 3"), _stable("The roots without −b + √·")),
         "origin close to the surface: −b + √(b² − 4ac) cancels for the small root; "
         "use q = −(b + sign(b)√disc)/2 and the roots q/a, c/q"),
    Hint("family:sphere/origin-on-surface", (_decision(2), QUADRATIC),
         "origin on the surface: one root is t = 0 (a hit) or within its tolerance of it"),
    Hint("family:sphere/direction-scale", (_loses("problem 4, range"), SCALING),
         "normalize=False with |D| huge or tiny: a = D·D overflows or underflows although the roots "
         "are representable; scale D by a power of two first"),
    Hint("family:sphere/huge-radius", (_loses("problem 4, range"),),
         "the whole scene scaled up: f·f and r² overflow past |f| ≈ 1.8·10¹⁹ in binary32; " + RANGE_CURE),
    Hint("family:sphere/tiny-radius", (_loses("problem 4, range"),),
         "the whole scene scaled down: f·f and r² underflow below about 10⁻¹⁹ in binary32; " + RANGE_CURE),
    Hint("family:sphere/origin-inside", (QUADRATIC,),
         "origin inside: one root behind the origin (dropped), one ahead"),
    Hint("family:sphere/sphere-behind", (QUADRATIC,),
         "the sphere behind the ray: two negative roots, no intersection"),
    Hint("family:sphere/tangent", (_decision(1),),
         "an exactly tangent ray is one intersection, (1, t, NO_HIT)"),
    Hint("family:sphere/grazing", (ACCURACY,),
         "a nearly tangent chord: t is ill-conditioned and the count may flip; the outcomes list what is acceptable"),
    Hint("family:sphere/just-missing", (ACCURACY,),
         "a miss by a hair: near tangency the count may flip; the outcomes list what is acceptable"),
    Hint("family:plane/near-parallel", (PLANE_ACCURACY,),
         "a ray nearly parallel to the plane: t is large and ill-conditioned; the tolerance follows "
         "the conditioning, so a failure is a real error in D·N or the division"),
    Hint("family:plane/ray-in-plane", (_decision(8),), "a ray lying in the plane does not hit it"),
    Hint("family:plane/parallel", (PLANE_INTERSECTION, _decision(8)),
         "D·N = 0: no intersection, whichever side the origin is on (test D·N before dividing)"),
    Hint("family:plane/direction-scale", (PLANE_ACCURACY,),
         "normalize=False with |D| huge or tiny: D·N overflows or loses digits to underflow; scale D by a power of two"),
    Hint("family:plane/far-plane", (PLANE_ACCURACY,),
         "a far plane: t is large but well conditioned; the formula is backward stable"),
    Hint("family:plane/non-unit-normal", (Section("spec/04-plane.md"), _decision(4)),
         "N need not be unit: X·N + d = 0 as given; do not normalize N (it moves the plane)"),
    Hint("family:plane/origin-on-plane", (_decision(2),), "origin on the plane: t = 0 is a hit"),
    Hint("family:scene/sphere-on-plane", (TIES, _decision(6)),
         "the contact point: both objects at the same t; the first added wins"),
    Hint("family:scene/coincident-spheres", (TIES, _decision(6)),
         "identical spheres: the first added wins every tie"),
    Hint("family:scene/far-room", (_loses("problem 2"),),
         "the room far from the world origin: the lab's sphere coefficients cancel"),
    Hint("family:scene/nested-spheres", (CLOSEST_HIT,),
         "a sphere inside another: from inside, the first hit is the far root of the outer one"),
    Hint("family:point_at/far", (POINT_AT,), "P + D t far away: each coordinate rounded twice"),
    Hint("family:errors/point-overflow", (POINT_AT,),
         "a point past the largest finite number is an error, not an infinity"),
    Hint("operation:errors", (_decision(9), Section("spec/01-conventions.md")),
         "bad input (NaN, ±inf, a zero direction or normal, radius ≤ 0, t < 0 in point_at) must be "
         "refused with an error naming the argument — never NaN or a silent NO_HIT"),
    Hint("operation:point_at", (POINT_AT,), "P + D t, each coordinate rounded twice"),
    Hint("operation:scene", (CLOSEST_HIT,),
         "the closest hit is the smallest valid t over the objects, NO_HIT skipped"),
    Hint("operation:plane", (PLANE_INTERSECTION,), "t = −(P·N + d)/(D·N), a hit when t ≥ 0"),
    Hint("operation:sphere", (Section("spec/05-sphere.md"),), "the lab's quadratic and its stable form"),
    # patterns in the answers
    Hint("tag:negative-t", (QUADRATIC, PLANE_INTERSECTION),
         "a negative t was reported as a hit: only t ≥ 0 count"),
    Hint("tag:zero-root-dropped", (_decision(2), QUADRATIC),
         "the missing root is exactly 0: the origin is on the surface (c = 0 exactly) and t = 0 is "
         "a hit, which every formulation of the catalogue computes as exactly 0 on this case "
         "(spec/13, 'Cases with one right answer'); a test t > 0, or an epsilon, drops it — only "
         "t < 0 is no hit"),
    Hint("tag:tangent-missed", (_decision(1), _stable("The discriminant without b² − 4ac")),
         "count 0 where the tangent is exact (the ray's line at distance exactly r from the "
         "center): the discriminant is exactly 0 in every formulation of the catalogue here, and "
         "a zero discriminant is one intersection, (1, t, NO_HIT), not a miss; a test disc > 0, an "
         "epsilon, or a test that reports only the hits it can prove misses it"),
    Hint("tag:tangent-split", (_decision(1), _stable("The discriminant without b² − 4ac")),
         "count 2 where the tangent is exact: the discriminant is exactly 0 in every formulation "
         "of the catalogue here and came out positive — a tangent is one intersection, "
         "(1, t, NO_HIT)"),
    Hint("tag:negative-by-ulps", (_decision(2), QUADRATIC),
         "a root a few ulps below 0 where the exact root is 0 or tiny: rounding moved it below 0, "
         "and a negative t is no hit; form the small root so that an exact 0 stays 0 (c/q)"),
    Hint("tag:tangent-twice", (_decision(1),),
         "two equal t were counted as two intersections; a tangent ray, or two roots that round "
         "to the same t, is one: (1, t, NO_HIT)"),
    Hint("tag:unnormalized", (T_MEASURES,),
         "t is off by the factor |D|: the direction was not normalized although normalize was 1"),
    Hint("tag:normalized-anyway", (T_MEASURES,),
         "t is off by the factor |D|: the direction was normalized although normalize was 0"),
    Hint("tag:parallel-hit", (PLANE_INTERSECTION, _decision(8)),
         "a hit was reported where D·N = 0: a ray parallel to the plane (or in it) has no intersection"),
    Hint("tag:no-hit-as-t", (Section("spec/01-conventions.md", "NO_HIT"), CLOSEST_HIT),
         "NO_HIT (−1) was taken for the closest t: the minimum must skip misses, not compare them"),
    Hint("tag:tie", (TIES, _decision(6)),
         "the right t from the wrong object of a tie: on ties the object added first wins (strict <)"),
    Hint("tag:normal-flipped", (SPHERE_NORMAL, _decision(3)),
         "the normal is flipped: the sphere's at a hit is (X − C)/|X − C|, outward, never turned "
         "toward the ray"),
    Hint("tag:normal-not-unit", (SPHERE_NORMAL, _decision(4)),
         "the normal is not unit length: divide X − C by its length |X − C|"),
    Hint("tag:normal-off", (SPHERE_NORMAL,),
         "the normal's direction is off by more than its tolerance: it is the exact one at the hit "
         "point, rounded; an inaccurate t or hit point moves it"),
    Hint("tag:point-normal-flipped", (SPHERE_NORMAL, _decision(3)),
         "the normal is flipped: normal_at(X) of a sphere is (X − C)/|X − C|, outward, at the X given"),
    Hint("tag:point-normal-not-unit", (SPHERE_NORMAL, _decision(4)),
         "the normal is not unit length: normal_at(X) divides X − C by its length |X − C|"),
    Hint("tag:point-normal-off", (SPHERE_NORMAL, _decision(7)),
         "the normal's direction is off by more than its tolerance: normal_at(X) is (X − C)/|X − C| "
         "at the X given, rounded — there is no ray, t or hit point here, so the error is in X − C, "
         "in its length or in the division"),
    Hint("tag:plane-normal-flipped", (PLANE_NORMAL, _decision(4)),
         "the normal is flipped: the plane's is N/|N| with N as given, never turned toward the ray "
         "or the point"),
    Hint("tag:plane-normal-not-unit", (PLANE_NORMAL, _decision(4)),
         "the normal is not unit length: the plane's normal is N/|N|, although the plane's N need "
         "not be unit (it is kept as given for the intersection)"),
    Hint("tag:plane-normal-off", (PLANE_NORMAL,),
         "the normal's direction is off by more than its tolerance: the plane's is N/|N| rounded, the "
         "same at every point, whatever t or the hit point"),
    Hint("tag:overflow", (SCALING, _loses("problem 4, range"), PLANE_ACCURACY),
         "an infinity (or a number at the edge of the range) where the exact value is finite: an "
         "intermediate overflowed; scale by a power of two, which is exact"),
    Hint("tag:beyond-range", (_decision(10),),
         "a hit past the largest finite number of the precision was reported: it is no hit"),
    Hint("tag:past-range-not-error", (POINT_AT,),
         "a value past the largest finite number of the precision is an error ('ID error'), "
         "not an infinity or a number the precision does not have"),
    Hint("tag:plane-out-of-range", (Section("spec/04-plane.md", "Range"), SCALING),
         "D·N or P·N + d overflows or is subnormal at this precision: form each product D_i N_i, "
         "P_i N_i from frexp mantissas and sum them scaled (scaling D itself can flush the "
         "component that is all of D·N)"),
    Hint("tag:digits", (DIGITS,),
         "answers printed with too few significant digits (the digit count above): an outcome "
         "matches within the rounding of the printed digits"),
    Hint("tag:ulps", (STRICT, ROUNDING_ONCE),
         "within the tolerance but more ulps from the exact value than --max-ulps allows: the "
         "formulas are right, their roundings too many"),
    Hint("tag:t-order", (QUADRATIC,),
         "with two roots the smaller is t1, the larger t2"),
    Hint("tag:absent-not-no-hit", (QUADRATIC,),
         "a root that is not there is written as NO_HIT (−1)"),
    Hint("tag:refused-valid-input", (_decision(9),),
         "valid inputs were refused; only NaN, ±inf, zero vectors, radius ≤ 0 and t < 0 are errors"),
    Hint("tag:accepted-bad-input", (_decision(9),),
         "bad input was accepted: answer 'ID error' (in C++, throw std::invalid_argument naming the argument)"),
    Hint("tag:nan", (Section("spec/01-conventions.md", "Numbers"),), "NaN was answered: nothing may return NaN"),
    Hint("tag:malformed", (PROTOCOL,),
         "answer lines must have the documented shape"),
    Hint("tag:unanswered", (PROTOCOL,),
         "every case line needs one answer line"),
]

# the flags' hints: what each does to grading, and where the spec explains it
TABLE += [Hint(f"flag:{flag.name}", (flag.section,), flag.effect) for flag in FLAGS.values()]

BY_KEY = {hint.key: hint for hint in TABLE}


def for_family(group, failures):
    """The hints for a failing family: `group` is 'file/family', `failures` its failed Verdicts
    (for_counts on what they show)."""
    counts, unexplained = {}, 0
    for v in failures:
        diagnosis = next((d for d in diagnose.DIAGNOSES if d in v.tags), None)
        tags = {diagnosis} if diagnosis else v.tags
        for tag in tags:
            counts[tag] = counts.get(tag, 0) + 1
        unexplained += not any(f"tag:{t}" in BY_KEY for t in tags)
    return for_counts(group, counts, unexplained, len(failures),
                      {f for v in failures for f in v.case.flags}, failures[0].case.operation)


def for_counts(group, counts, unexplained, failures, flags, operation):
    """The hints for a failing family from what its `failures` answered failures show: `group`
    is 'file/family', `counts` how many show each tag (a failure a diagnosis explains
    counting for that one alone: report.Family.hint_counts), `unexplained` how many show no
    tag with a hint, `flags` their cases' flags, `operation` their operation.

    Each as (Hint, how many of the failures it explains).  The diagnoses
    (diagnose.DIAGNOSES: binary32 answers, fixed decimals, the ray's range,
    too few digits) come first, in that order, whatever the rest explain.
    Then most first.  What the answers show comes before what the inputs provoke (diagnose.py),
    which is left out when one pattern in the answers explains half of the
    failures: a negative t in a far-sphere case is a logic error first,
    whatever the distance.  The failures no tag's hint explains get the
    family's hint, sorted in with the tags' by how many it explains; a
    family with no other hint gets its flags', else its operation's.
    """
    file, family = group.split("/", 1)
    counts = {t: n for t, n in counts.items() if n}
    diagnosed = [(BY_KEY[f"tag:{t}"], counts.pop(t)) for t in diagnose.DIAGNOSES if t in counts]
    patterns = [t for t in counts if t not in diagnose.TAGS and f"tag:{t}" in BY_KEY]
    provoked = [t for t in counts if t in diagnose.TAGS and f"tag:{t}" in BY_KEY]
    if patterns and max(counts[t] for t in patterns) * 2 >= failures:
        provoked = []
    chosen = [(BY_KEY[f"tag:{t}"], counts[t]) for t in
              sorted(patterns + provoked, key=lambda t: (-counts[t], t in diagnose.TAGS, t))]
    if diagnosed and not chosen and not unexplained:
        return diagnosed    # no general hint beside a diagnosis that explains every failure
    return diagnosed + _others(chosen, group, unexplained, flags, file, operation)


def _others(chosen, group, unexplained, flags, file, operation):
    """The hints `chosen` from the patterns and problems, with the family's for the failures
    they leave `unexplained`, else the flags' or the operation's (for_counts)."""
    if unexplained and f"family:{group}" in BY_KEY:
        if chosen:      # sorted in with the tags' hints, after those explaining as many
            at = next((i for i, (_, count) in enumerate(chosen) if count < unexplained), len(chosen))
            chosen.insert(at, (BY_KEY[f"family:{group}"], unexplained))
        else:
            chosen.append((BY_KEY[f"family:{group}"], None))
    if not chosen:      # the general hints only where nothing more particular is said
        chosen = [(BY_KEY[f"flag:{f}"], None) for f in sorted(flags) if f"flag:{f}" in BY_KEY]
    if not chosen:
        keys = (f"operation:{file}", f"operation:{operation}")
        chosen = [(BY_KEY[k], None) for k in keys if k in BY_KEY][:1]
    return chosen

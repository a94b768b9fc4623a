"""The must-fail table: deliberately wrong variants of the reference — a catalogue of implementers'
mistakes — that the suite must catch, at binary32 and at binary64.

Each mutant is one change to one line of the reference's source (the
tangled reference/, never edited) or of the Python client's adapter that
turns a case line into calls; `compiled.build` makes the change and
compiles the whole reference for a precision, so each mutant is the same
change evaluated in binary64 and in binary32.  A line that is no longer in
the reference exactly once makes building the mutant fail loudly, so a
change to the spec cannot silently turn a mutant into the reference.

`python -m conformance.variants` grades the reference and every mutant on
every case at both precisions and records the cases that catch each in
catching.json, the table tests/test_variants.py checks.  A mutant no case
can catch at a precision says why in `equivalent`.
"""
from typing import NamedTuple

from .compiled import ADAPTER, Change, build


class Mutant(NamedTuple):
    name: str
    description: str
    change: Change
    equivalent: dict = {}   # precision -> why no answer of this mutant can differ from the reference's

    def build(self, precision):
        """This mutant compiled for `precision`: a compiled.Build."""
        return build(precision, self.change)

    def answer(self, precision):
        """This mutant's answer function at `precision` (case line -> answer line)."""
        return self.build(precision).answer


def _m(name, description, module, function, old, new, **equivalent):
    return Mutant(name, description, Change(module, function, old, new), equivalent)


def _t_rule(surface, what, function):
    """The four ways to get the rule t >= 0 (decision 2) and t finite (decision 10) wrong."""
    rule = "if 0 <= t < math.inf"
    return [
        _m(f"{surface}-t-gt-0", f"t > 0 instead of t >= 0: a {what} at t = 0 dropped",
           surface, function, rule, "if 0 < t < math.inf"),
        _m(f"{surface}-t-epsilon", f"a {what} at t <= 1e-4 dropped (a shadow-acne cut-off)",
           surface, function, rule, "if 1e-4 < t < math.inf"),
        _m(f"{surface}-negative-t", f"a {what} at t < 0 reported", surface, function, rule,
           "if t < math.inf"),
        _m(f"{surface}-infinite-t", f"a {what} past the largest finite number reported as inf",
           surface, function, rule, "if 0 <= t"),
    ]


_NORMAL = 'return normalized(difference(X, self._center)[0], "point - center")'
MUTANTS = {m.name: m for m in [
    # -- the sphere: which roots count (reference/sphere.py, lab_convention) --
    *_t_rule("sphere", "root", "lab_convention"),
    _m("origin-inside-miss", "no hit unless the near root is >= 0: an origin inside the sphere misses",
       "sphere", "lab_convention", "for t in roots if 0 <= t", "for t in roots if 0 <= roots[0] and t"),
    _m("equal-roots-twice", "two roots that round to the same t reported as (2, t, t) (decision 1)",
       "sphere", "lab_convention", "if len(valid) == 2 and valid[0] == valid[1]:", "if False:"),
    # -- the sphere: the stable formulation (intersections_stable) --
    _m("tangent-miss", "a zero discriminant taken as a miss (decision 1)",
       "sphere", "intersections_stable", "if discrim < 0:", "if discrim <= 0:"),
    _m("tangent-twice", "a zero discriminant reported as two hits (2, t, t) (decision 1)",
       "sphere", "intersections_stable", "roots = (-b / (2 * a),)",
       "return 2, unscale(-b / (2 * a), e - s), unscale(-b / (2 * a), e - s)"),
    _m("discriminant-epsilon", "a discriminant below 1e-6 (of the scaled sphere) taken as 0: one root",
       "sphere", "intersections_stable", "if discrim == 0:", "if discrim < 1e-6:"),
    _m("roots-unsorted", "the two roots not sorted: t1 may be the far one",
       "sphere", "intersections_stable", "roots = tuple(sorted((q / a, c / q)))",
       "roots = (q / a, c / q)"),
    _m("lab-discriminant", "the discriminant as b*b - 4ac (cancels near a tangent)",
       "sphere", "intersections_stable", "discrim = 4 * a * (r + l_len) * (r - l_len)",
       "discrim = b * b - 4 * a * c"),
    # Within the tolerance wherever a root is not exactly 0 (its cancellation costs about
    # what an ulp of P, C or r moves the small root); but with c exactly 0 the stable
    # discriminant is not exactly b*b, so -b + sqrt(disc) is not 0 and t = 0 may be lost.
    _m("textbook-roots", "the roots as (-b -+ sqrt(disc)) / 2a (the small one cancels)",
       "sphere", "intersections_stable", "roots = tuple(sorted((q / a, c / q)))",
       "roots = ((-b - math.sqrt(discrim)) / (2 * a), (-b + math.sqrt(discrim)) / (2 * a))"),
    _m("no-copysign", "q = -(b + sqrt(disc))/2 whatever the sign of b (cancels for b < 0)",
       "sphere", "intersections_stable", "math.copysign(math.sqrt(discrim), b)", "math.sqrt(discrim)"),
    _m("no-direction-scaling", "the direction not scaled by a power of two before a, b, c",
       "sphere", "intersections_stable", "D, e = split_exponent(ray.direction)",
       "D, e = ray.direction, 0"),
    _m("no-sphere-scaling", "f = P - C and r not scaled by a power of two before f.f and r*r",
       "sphere", "intersections_stable", "s = exponent(f[0], f[1], f[2], math.ldexp(r, -p))", "s = 0"),
    _m("no-halving", "P - C not halved where it overflows (chapter 5, range)",
       "sphere", "difference", "if all(math.isfinite(x) for x in f):", "if True:"),
    # -- the sphere: its object --
    _m("t2-for-t1", "Sphere.intersection returns t2 instead of t1",
       "sphere", "Sphere.intersection", "self.intersections(ray)[1]", "self.intersections(ray)[2]"),
    _m("zero-radius", "a sphere of radius 0 accepted (decision 5)",
       "sphere", "Sphere.__init__", "if self._radius <= 0:", "if self._radius < 0:"),
    _m("sphere-inward-normal", "the sphere's normal C - X instead of X - C (decision 3)",
       "sphere", "Sphere.normal_at", "difference(X, self._center)", "difference(self._center, X)"),
    _m("sphere-normal-not-unit", "the sphere's normal X - C, not normalized",
       "sphere", "Sphere.normal_at", _NORMAL, "return X - self._center"),
    _m("sphere-normal-over-r", "the sphere's normal (X - C)/r: unit only on the surface (decision 7)",
       "sphere", "Sphere.normal_at", _NORMAL, "return (X - self._center) / self._radius"),
    # -- the plane (reference/plane.py) --
    *_t_rule("plane", "hit", "Plane.intersection"),
    _m("plane-sign", "t = (P.N + d)/(D.N): the minus sign lost",
       "plane", "Plane.intersection", "-n / m", "n / m"),
    _m("plane-d-subtracted", "the plane taken as X.N - d = 0", "plane", "Plane.intersection",
       "scaled_dot(P, N, d)", "scaled_dot(P, N, -d)"),
    _m("plane-unit-normal-d", "t from N/|N| with d as given: another plane unless |N| = 1 (decision 4)",
       "plane", "Plane.intersection", "self._normal, self._distance", "self._unit_normal, self._distance"),
    # C without the D.N = 0 test: -n/0 is +inf when -n > 0 (kept by t >= 0), -inf or NaN otherwise.
    _m("parallel-infinite-t", "no D.N = 0 test: a parallel plane hit at t = -n/0 = +inf (decision 8)",
       "plane", "Plane.intersection", "return NO_HIT", "return math.inf if -(P.dot(N) + d) > 0 else NO_HIT"),
    _m("no-plane-scaling", "the plane's products D_i N_i, P_i N_i not formed from frexp mantissas "
       "(they overflow or underflow; chapter 4, range)",
       "plane", "scaled_dot", "terms.append((mx * my, ex + ey))", "terms.append((x * y, 0))"),
    _m("parallel-epsilon", "|D.N| < 1e-6 taken as parallel: a grazing plane missed",
       "plane", "Plane.intersection", "if m == 0:", "if abs(math.ldexp(m, e_m)) < 1e-6:"),
    _m("plane-normal-not-unit", "the plane's normal N as given, not N/|N| (decision 4)",
       "plane", "Plane.normal_at", "return self._unit_normal", "return self._normal"),
    _m("plane-normal-reversed", "the plane's normal -N/|N|", "plane", "Plane.normal_at",
       "return self._unit_normal", "return -self._unit_normal"),
    # -- the conventions, the ray and its inputs (reference/constants.py, ray.py, vector.py) --
    _m("no-hit-zero", "no hit reported as t = 0 (NO_HIT = 0.0, decision 11)",
       "constants", "", "NO_HIT = -1.0", "NO_HIT = 0.0"),
    _m("unnormalized", "the direction not normalized when normalize is true",
       "ray", "Ray.__init__", 'normalized(D, "direction") if normalize else D', "D"),
    _m("point-at-negative-t", "point_at accepts t < 0 (decision 9)", "ray", "Ray.point_at",
       "if t < 0:", "if False:"),
    _m("point-at-overflow", "a point_at that overflows answers inf instead of an error",
       "ray", "Ray.point_at", "if not all(math.isfinite(c) for c in X):", "if False:"),
    _m("no-finiteness-check", "inf and NaN inputs accepted (decision 9)", "vector", "real",
       "if not math.isfinite(x):", "if False:"),
    _m("zero-direction", "a zero direction accepted when normalize is false (decision 9)",
       "ray", "Ray.__init__", "if D == (0.0, 0.0, 0.0):", "if False:"),
    # -- the scene (reference/scene.py) --
    _m("no-hit-in-min", "the closest hit a minimum over every t, NO_HIT (-1) included",
       "scene", "Scene.closest_hit", "if t >= 0 and (best is None or t < best.t):",
       "if best is None or t < best.t:"),
    _m("tie-last-wins", "ties go to the object added last: <= for < (decision 6)",
       "scene", "Scene.closest_hit", "t < best.t", "t <= best.t"),
    _m("first-hit", "the first object hit, not the closest", "scene", "Scene.closest_hit",
       "(best is None or t < best.t)", "best is None"),
    # -- what a client does with the classes (conformance/clients/python/adapter.py) --
    _m("point-at-raw-direction", "point_at along the direction as given, though normalize is true",
       ADAPTER, "_point_at", 'ray = _ray(kit, inputs["ray"])',
       'ray = _ray(kit, {**inputs["ray"], "normalize": False})'),
    _m("normal-toward-ray", "a scene hit's normal flipped to face the ray (N.D < 0)",
       ADAPTER, "_scene", "normal = hit.object.normal_at(ray.point_at(hit.t))",
       "normal = hit.object.normal_at(ray.point_at(hit.t)); "
       "normal = -normal if normal.dot(ray.direction) > 0 else normal"),
]}

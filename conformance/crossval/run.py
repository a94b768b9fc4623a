"""Cross-validate vector files against the oracles, and the reference too.

For every case the oracle's answer is graded against the vector's expected
value with the oracle's own tolerance (conformance/oracles); the reference
implementation's answer (binary64) is graded against the same oracle with
that tolerance plus the case's own binary64 tolerance.  Mitsuba's hit point
and normal are checked beside t.
"""
import math
from collections import defaultdict

import numpy as np

from ..operations import OPERATIONS, oracle_adapter
from ..progress import progress
from ..oracles import cases as casesmod
from ..oracles import geometry, outcomes, scenes
from ..oracles.precision import BUDGET_SAFETY, U32, U64, rounding_error32, to_f32
from .tally import Tally

AGREED, AMBIGUOUS, DISAGREED = outcomes.AGREED, outcomes.AMBIGUOUS, outcomes.DISAGREED


def _progress(iterable, desc, total=None, quiet=False):
    return progress(iterable, desc, "case", enabled=not quiet, total=total)


# ---------------------------------------------------------------------------
# the reference: the thing being checked, in binary64


def witness_of(operation):
    """How the oracles witness `operation`'s cases: its record's `witness`, one of this
    module's SPHERE, PLANE, SCENE, POINT."""
    return oracle_adapter(OPERATIONS[operation].witness)


def reference_answer(case):
    """The reference's answer (binary64), as the case's witness gives it: (hits, [(point,
    normal)]) for hits, (index, t, point, normal) for a scene."""
    import reference as ref
    ray = ref.Ray(case.origin, case.direction, normalize=case.normalize)
    return witness_of(case.operation).reference(ref, ray, case)


REFERENCE_OBJECTS = {"sphere": lambda ref, obj: ref.Sphere(obj.center, obj.radius),
                     "plane": lambda ref, obj: ref.Plane(obj.distance, obj.normal)}
"""An oracle case's object kind -> the reference's object of it."""


def _reference_object(ref, obj):
    return REFERENCE_OBJECTS[obj.kind](ref, obj)


def _b64_halfwidths(case):
    """The case's binary64 tolerance on each t (case units): (below, above)."""
    outs = case.results.get("binary64") or []
    if not outs:
        return None
    ts, ivs = witness_of(case.operation).expected_intervals(case, outs[0])
    out = []
    for e, iv in zip(ts, ivs):
        lo = casesmod.number(iv[0]) if iv[0] is not None else -math.inf
        hi = casesmod.number(iv[1]) if iv[1] is not None else math.inf
        out.append((e - lo, hi - e))
    return out


def _reference_prediction(pred, ref_ts, widths):
    """`pred` moved onto the reference's values, widened by binary64 tolerance."""
    if len(ref_ts) != len(pred.expected):
        # the reference's count differs from the vector's: grade it against
        # the alternatives and an exact-count outcome centred on its values
        expected = tuple((t, t) for t in ref_ts)
    else:
        expected = tuple((r - (e - lo) - wb, r + (hi - e) + wa) for r, e, (lo, hi), (wb, wa)
                         in zip(ref_ts, pred.expected_ts, pred.expected, widths))
    alternatives = dict(pred.alternatives)
    if alternatives:
        # where the oracle cannot decide, the vector's own outcome is one
        # the oracle may show too, whatever the reference answered
        alternatives[("expected",)] = pred.expected
    return outcomes.Prediction(expected, tuple(ref_ts), alternatives, pred.causes)


# ---------------------------------------------------------------------------
def library_of(oracle):
    """The library of an oracle name: trimesh-embree -> trimesh."""
    return oracle.split("-", 1)[0]


# one check


class CrossValidation:
    def __init__(self, oracles, numpy_every=1, quiet=False):
        """oracles: names among trimesh-embree, trimesh-numpy, mitsuba-scalar_rgb,
        mitsuba-llvm_ad_rgb; numpy_every: run trimesh's numpy intersector on
        every n-th case of a file (it is the slow one)."""
        self.oracles = list(oracles)
        self.numpy_every = numpy_every
        self.quiet = quiet
        self.tally = Tally()
        self.not_applicable = {}
        self.ran = defaultdict(int)

    # ---- per file ------------------------------------------------------

    def run_file(self, operation, cases):
        with np.errstate(all="ignore"):      # huge and tiny cases overflow on purpose
            self._run_file(operation, cases)

    def _run_file(self, operation, cases):
        unwitnessed = OPERATIONS[operation].unwitnessed
        if "*" in unwitnessed:
            self.not_applicable[operation] = {"cases": len(cases), "why": unwitnessed["*"]}
            return
        adapters = OPERATIONS[operation].oracles
        beyond = [c for c in cases if casesmod.squares_out_of_range(c)]
        cases = [c for c in cases if not casesmod.squares_out_of_range(c)]
        for name in self.oracles:
            if library_of(name) in adapters:
                for case in beyond:
                    self.tally.add(f"{operation}/{case.family}", name, case.id, AMBIGUOUS, None,
                                   [casesmod.SQUARES_OUT_OF_RANGE])
        for name in self.oracles:
            library, variant = name.split("-", 1)
            if library not in adapters:
                self.not_applicable.setdefault(f"{operation}/{name}", {
                    "cases": len(cases), "why": unwitnessed[library]})
                continue
            oracle = oracle_adapter(adapters[library])(variant)
            if library == "trimesh":
                selected = cases if variant == "embree" else cases[::self.numpy_every]
                self._run_trimesh(oracle, name, operation, selected)
            else:
                self._run_mitsuba(oracle, name, operation, cases)

    # ---- Mitsuba ---------------------------------------------------------

    def _run_mitsuba(self, oracle, name, operation, cases):
        witness_of(operation).run_mitsuba(self, oracle, name, operation, cases)

    def _mitsuba_traced(self, oracle, name, operation, cases):
        """Trace the cases' rays in Mitsuba, batched by scene, and grade each hit."""
        groups = defaultdict(list)
        for case in cases:
            ray = geometry.ray_geom(case.origin, case.direction, case.normalize)
            key = case.objects
            if oracle.diff and any(o.kind == "plane" for o in case.objects):
                # rays in one batch share a quad: batch the ones whose
                # crossings are about as far away
                key = (case.objects, _extent_bin(ray, case.objects))
            groups[key if oracle.diff else id(case)].append((case, ray))
        for items in _progress(list(groups.values()), f"{name} {operation}", quiet=self.quiet):
            objects = items[0][0].objects
            try:
                hits, quads = oracle.trace(objects, [ray for _, ray in items])
            except Exception as exc:                 # a library refusing: say so
                for case, _ in items:
                    self.tally.add(f"{operation}/{case.family}", name, case.id, AMBIGUOUS, None,
                                   [f"not witnessable: Mitsuba raised {type(exc).__name__}: "
                                    f"{str(exc)[:80]}"])
                continue
            for (case, ray), hit in zip(items, hits):
                self.ran[name] += 1
                self._grade_mitsuba(oracle, name, case, ray, hit, quads)

    def _budgets_mitsuba(self, oracle, case, ray, quads):
        q = iter(quads)
        geoms, budgets, objs = [], [], []
        for obj in case.objects:
            if obj.kind == "sphere":
                g = geometry.sphere_geom(ray, obj)
                budgets.append(oracle.sphere_budget(ray, obj, g))
            else:
                g = geometry.plane_geom(ray, obj)
                budgets.append(oracle.plane_budget(ray, obj, g, next(q)))
            geoms.append(g)
        return geoms, budgets

    def _grade_mitsuba(self, oracle, name, case, ray, hit, quads):
        geoms, budgets = self._budgets_mitsuba(oracle, case, ray, quads)
        family = f"{case.operation}/{case.family}"
        witness_of(case.operation).grade_mitsuba(self, family, oracle, name, case, ray, hit,
                                                 quads, geoms, budgets)

    def _points(self, family, name, oracle, case, ray, obj, quads, pred, hit, expected):
        """si.p and si.n against the exact point and normal, and the reference's."""
        lo, hi = pred.expected[0]
        e = pred.expected_ts[0]
        t_half = max(e - lo, hi - e)
        X = np.array(expected[0]) if expected else ray.P + ray.d * e
        if obj.kind == "sphere":
            pb, nb = oracle.sphere_point_bound(ray, obj, t_half, X)
        else:
            pb, nb = oracle.rect_point_bound(ray, quads[0], t_half, X)
        p, n = np.array(hit.p), np.array(hit.n)
        if obj.kind == "sphere" and nb is not None and nb >= 2:
            nb = None       # unit normals differ by at most 2: nothing to witness
            why_n = "not witnessable: the hit point's error exceeds the radius"
            if not oracle.diff:
                pb = None   # scalar variants re-project: si.p = C + r si.n
        else:
            why_n = "not witnessable: Mitsuba's face normal overflows binary32"
        if expected:
            for what, got, want, bound in (("point", p, expected[0], pb), ("normal", n, expected[1], nb)):
                if bound is None:
                    self.tally.add(family, f"{name}:{what}", case.id, AMBIGUOUS, None, [why_n])
                    continue
                err = float(np.linalg.norm(got - np.array(want)))
                self.tally.add(family, f"{name}:{what}", case.id,
                               AGREED if err <= bound else DISAGREED, err / bound)
        # the reference's point and normal against Mitsuba's
        try:
            ref = reference_answer(case)
        except Exception as exc:                                     # reported, not hidden
            self.tally.add(family, f"reference~{name}:point", case.id, DISAGREED, None,
                           [f"reference raised {type(exc).__name__}: {exc}"])
            return
        rp, rn = witness_of(case.operation).reference_point(ref, hit)
        if rp is None:
            return          # the reference's verdict differs: graded on t already
        widths = _b64_halfwidths(case) or [(0.0, 0.0)]
        dt = max(widths[0]) * (1.0 if case.normalize else ray.length) if widths else 0.0
        r_err = dt + 4 * U64 * (float(np.linalg.norm(ray.P)) + float(np.linalg.norm(rp)))
        r_nerr = 4 * U64 + (2 * r_err / obj.radius if obj.kind == "sphere" else 0.0)
        for what, got, mine, bound in (("point", p, rp, None if pb is None else pb + r_err),
                                       ("normal", n, rn, None if nb is None else nb + r_nerr)):
            if bound is None:
                self.tally.add(family, f"reference~{name}:{what}", case.id, AMBIGUOUS, None,
                               [why_n])
                continue
            err = float(np.linalg.norm(got - np.array(mine)))
            self.tally.add(family, f"reference~{name}:{what}", case.id,
                           AGREED if err <= bound else DISAGREED, err / bound)

    def _mitsuba_point_at(self, oracle, name, operation, cases):
        """Ray3f(o, d)(t) = fmadd(d, t, o) in binary32, against the exact point."""
        mi = oracle.mi
        for case in _progress(cases, f"{name} {operation}", quiet=self.quiet):
            self.ran[name] += 1
            ray = geometry.ray_geom(case.origin, case.direction, case.normalize)
            dvec = ray.d if case.normalize else ray.D
            o, d, t = to_f32(ray.P), to_f32(dvec), to_f32(case.t)
            family = f"{operation}/{case.family}"
            X = np.array([casesmod.number(x) for x in case.expected["point"]])
            if not (np.all(np.isfinite(o)) and np.all(np.isfinite(d)) and np.isfinite(t)):
                self.tally.add(family, name, case.id, AMBIGUOUS, None,
                               ["not witnessable: an input overflows binary32"])
                continue
            with np.errstate(all="ignore"):
                prod = np.abs(d.astype(np.float64) * float(t))
            bound = BUDGET_SAFETY * (rounding_error32(ray.P) + np.abs(dvec) * abs(case.t - float(t))
                         + rounding_error32(dvec) * abs(case.t) + U32 * (prod + np.abs(X))
                         + 2 * U32 * np.abs(dvec) * abs(case.t) * (1 if case.normalize else 0)) \
                + 2.0 ** -149
            if oracle.diff:
                r = mi.Ray3f(mi.Point3f(*[mi.Float([float(x)]) for x in o]),
                             mi.Vector3f(*[mi.Float([float(x)]) for x in d]))
                got = np.array(r(mi.Float([float(t)])).numpy()).reshape(3)
            else:
                r = mi.Ray3f(mi.Point3f(*map(float, o)), mi.Vector3f(*map(float, d)))
                got = np.array(r(float(t)), dtype=np.float64)
            if not np.all(np.isfinite(got)) or not np.all(np.isfinite(bound)):
                self.tally.add(family, name, case.id, AMBIGUOUS, None,
                               ["not witnessable: the point overflows binary32"])
                continue
            err = np.abs(got - X)
            mult = float(np.max(np.where(bound > 0, err / bound, 0.0)))
            self.tally.add(family, name, case.id, AGREED if np.all(err <= bound) else DISAGREED, mult)

    # ---- trimesh ---------------------------------------------------------

    def _run_trimesh(self, oracle, name, operation, cases):
        for case in _progress(cases, f"{name} {operation}", quiet=self.quiet):
            self.ran[name] += 1
            ray = geometry.ray_geom(case.origin, case.direction, case.normalize)
            family = f"{operation}/{case.family}"
            if not (np.all(np.isfinite(ray.d)) and math.isfinite(ray.length)):
                self.tally.add(family, name, case.id, AMBIGUOUS, None,
                               ["not witnessable: the direction's length overflows binary64"])
                continue
            objects, ray = oracle.exact_shift(case.objects, ray)
            try:
                hits, standins, frame = oracle.trace(objects, ray)
            except Exception as exc:                 # a library refusing: say so
                self.tally.add(family, name, case.id, AMBIGUOUS, None,
                               [f"not witnessable: trimesh raised {type(exc).__name__}: "
                                f"{str(exc)[:80]}"])
                continue
            geoms, budgets = [], []
            for obj, st in zip(objects, standins):
                if obj.kind == "sphere":
                    g = geometry.sphere_geom(ray, obj)
                    budgets.append(oracle.sphere_budget(ray, obj, g, st, frame))
                else:
                    g = geometry.plane_geom(ray, obj)
                    budgets.append(oracle.plane_budget(ray, obj, g, st, frame))
                geoms.append(g)
            witness_of(operation).grade_trimesh(self, family, name, case, ray, hits, geoms, budgets)

    # ---- the reference against an oracle ---------------------------------

    def _reference_single(self, family, name, case, ray, pred, observed, first_hit,
                          repeats=False):
        try:
            ref_ts, _ = reference_answer(case)
        except Exception as exc:
            self.tally.add(family, f"reference~{name}", case.id, DISAGREED, None,
                           [f"reference raised {type(exc).__name__}: {exc}"])
            return
        ref_unit = [ray.to_unit_t(t) for t in ref_ts]
        widths = [(ray.to_unit_t(a), ray.to_unit_t(b)) for a, b in (_b64_halfwidths(case) or [])]
        widths += [(0.0, 0.0)] * (len(ref_unit) - len(widths))
        if first_hit:
            ref_unit, widths = ref_unit[:1], widths[:1]
        rp = _reference_prediction(pred, ref_unit, widths)
        v, mult = outcomes.verdict(rp, observed, repeats)
        self.tally.add(family, f"reference~{name}", case.id, v, mult, rp.causes)

    def _reference_scene(self, family, name, case, ray, pred, index, t):
        try:
            ref_index, ref_t, _, _ = reference_answer(case)
        except Exception as exc:
            self.tally.add(family, f"reference~{name}", case.id, DISAGREED, None,
                           [f"reference raised {type(exc).__name__}: {exc}"])
            return
        k, iv = pred.expected
        if ref_index >= 0 and k == ref_index:
            e = pred.expected_t
            w = _b64_halfwidths(case) or [(0.0, 0.0)]
            wb, wa = (ray.to_unit_t(w[0][0]), ray.to_unit_t(w[0][1])) if w else (0.0, 0.0)
            r = ray.to_unit_t(ref_t)
            expected = (k, (r - (e - iv[0]) - wb, r + (iv[1] - e) + wa))
        elif ref_index >= 0:
            r = ray.to_unit_t(ref_t)
            expected = (ref_index, (r, r))
        else:
            expected, r = (-1, None), None
        alternatives = pred.alternatives + ([pred.expected] if pred.alternatives else [])
        rp = scenes.ScenePrediction(expected, r, alternatives, pred.causes)
        v, mult = scenes.scene_verdict(rp, index, t)
        self.tally.add(family, f"reference~{name}", case.id, v, mult, rp.causes)


def _scene_prediction(case, ray, geoms, budgets):
    """(what an oracle of these per-object error budgets may answer for a scene
    case, the expected t in the oracle's unit-direction units or None)."""
    preds = [scenes.sphere_object(g, b) if o.kind == "sphere" else scenes.plane_object(g, b)
             for o, g, b in zip(case.objects, geoms, budgets)]
    index, t_case = casesmod.expected_scene(case)
    t_exp = ray.to_unit_t(t_case) if index >= 0 else None
    return scenes.scene_prediction(preds, index, t_exp), t_exp




def _extent_bin(ray, objects):
    """log2 of the farthest plane crossing of a ray: rays in one bin share quads."""
    far = 1.0
    for obj in objects:
        if obj.kind == "plane":
            N = np.asarray(obj.normal)
            n_len = float(np.linalg.norm(N))
            s = float(ray.P @ N + obj.distance) / n_len
            m = -float(ray.d @ N) / n_len
            if m != 0 and abs(s / m) < 1e30:
                far = max(far, abs(s / m))
    return math.frexp(far)[1] // 2



# ---------------------------------------------------------------------------
# the witnesses: what the oracles and the reference do with one operation's cases.
# Each operation's record names its witness (conformance/operations.py, `witness`),
# so that nothing above tests which operation a case is.


class HitsWitness:
    """An operation answered by hits (count and t's) on one object, a sphere's or a plane's:
    `reference_ts(object, ray)` is the reference's hits, `predict(geometry, budget,
    expected, first_hit)` what an oracle of that budget may answer, and `one_crossing`
    says that the object is crossed once at most (trimesh's repeats are then one hit)."""

    def __init__(self, reference_ts, predict, one_crossing):
        self.reference_ts, self.predict, self.one_crossing = reference_ts, predict, one_crossing

    def reference(self, ref, ray, case):
        obj = _reference_object(ref, case.objects[0])
        ts = self.reference_ts(obj, ray)
        return ts, [(ray.point_at(t), obj.normal_at(ray.point_at(t))) for t in ts]

    @staticmethod
    def expected_intervals(case, valid):
        """(the expected t's, the binary64 outcome's intervals about them)."""
        return casesmod.expected_hits(case), valid.get("t", [])

    @staticmethod
    def reference_point(ref, hit):
        """The reference's (point, normal) at its first hit, or (None, None)."""
        return ref[1][0] if ref[1] else (None, None)

    @staticmethod
    def run_mitsuba(cv, oracle, name, operation, cases):
        cv._mitsuba_traced(oracle, name, operation, cases)

    def grade_mitsuba(self, cv, family, oracle, name, case, ray, hit, quads, geoms, budgets):
        observed = ray.representable((hit.t,) if math.isfinite(hit.t) else ())
        exp = [ray.to_unit_t(t) for t in casesmod.expected_hits(case)]
        pred = self.predict(geoms[0], budgets[0], exp, True)
        v, mult = outcomes.verdict(pred, observed)
        cv.tally.add(family, name, case.id, v, mult, pred.causes)
        cv._reference_single(family, name, case, ray, pred, observed, True)
        if v == AGREED and observed:
            cv._points(family, name, oracle, case, ray, case.objects[0], quads, pred,
                       hit, _expected_point(case.expected, "points", "normals", 0))

    def grade_trimesh(self, cv, family, name, case, ray, hits, geoms, budgets):
        ts = ray.representable(t for t, _ in hits)
        exp = [ray.to_unit_t(t) for t in casesmod.expected_hits(case)]
        pred = self.predict(geoms[0], budgets[0], exp, False)
        v, mult = outcomes.verdict(pred, ts, repeats=True)
        cv.tally.add(family, name, case.id, v, mult, pred.causes)
        # a plane has one crossing: the reference's first hit is all it reports
        cv._reference_single(family, name, case, ray, pred, ts, self.one_crossing, repeats=True)


def _sphere_ts(sphere, ray):
    count, t1, t2 = sphere.intersections(ray)
    return [t1, t2][:count]


def _plane_ts(plane, ray):
    t = plane.intersection(ray)
    return [t] if t >= 0 else []


SPHERE = HitsWitness(_sphere_ts, outcomes.sphere_prediction, one_crossing=False)
PLANE = HitsWitness(_plane_ts, lambda g, b, exp, first_hit: outcomes.plane_prediction(g, b, exp),
                    one_crossing=True)


class SceneWitness:
    """Scene.closest_hit: the index and t of the closest hit among several objects."""

    @staticmethod
    def reference(ref, ray, case):
        scene = ref.Scene()
        for obj in case.objects:
            scene.add_object(_reference_object(ref, obj))
        hit = scene.closest_hit(ray)
        if hit is None:
            return -1, None, None, None
        X = ray.point_at(hit.t)
        return hit.index, hit.t, X, hit.object.normal_at(X)

    @staticmethod
    def expected_intervals(case, valid):
        return [casesmod.expected_scene(case)[1]], [valid["t"]] if valid.get("index", -1) >= 0 else []

    @staticmethod
    def reference_point(ref, hit):
        return (ref[2], ref[3]) if ref[0] == hit.index else (None, None)

    run_mitsuba = staticmethod(HitsWitness.run_mitsuba)

    @staticmethod
    def grade_mitsuba(cv, family, oracle, name, case, ray, hit, quads, geoms, budgets):
        pred, t_exp = _scene_prediction(case, ray, geoms, budgets)
        index = hit.index if ray.representable((hit.t,)) else -1
        v, mult = scenes.scene_verdict(pred, index, hit.t)
        cv.tally.add(family, name, case.id, v, mult, pred.causes)
        cv._reference_scene(family, name, case, ray, pred, index, hit.t)
        if v == AGREED and hit.index >= 0:
            planes_before = sum(1 for o in case.objects[:hit.index] if o.kind == "plane")
            sub = quads[planes_before:planes_before + 1]
            fake = outcomes.Prediction((pred.expected[1],), (t_exp,), {}, [])
            cv._points(family, name, oracle, case, ray, case.objects[hit.index], sub, fake,
                       hit, _expected_point(case.expected, "point", "normal", None))

    @staticmethod
    def grade_trimesh(cv, family, name, case, ray, hits, geoms, budgets):
        pred, _ = _scene_prediction(case, ray, geoms, budgets)
        hits = [h for h in hits if ray.representable((h[0],))]
        first = min(hits) if hits else (math.inf, -1)
        v, mult = scenes.scene_verdict(pred, first[1], first[0])
        cv.tally.add(family, name, case.id, v, mult, pred.causes)
        cv._reference_scene(family, name, case, ray, pred, first[1], first[0])


SCENE = SceneWitness()


class PointWitness:
    """Ray.point_at: Mitsuba evaluates the ray at t (trimesh has no such evaluation)."""

    @staticmethod
    def run_mitsuba(cv, oracle, name, operation, cases):
        cv._mitsuba_point_at(oracle, name, operation, cases)


POINT = PointWitness()


def _expected_point(expected, points, normals, k):
    """The exact (point, normal) of an expected tree's `points` and `normals` (the k-th of
    each if k is not None), or None if it has none."""
    if not expected.get(points):
        return None
    p, n = (expected[points], expected[normals]) if k is None else \
        (expected[points][k], expected[normals][k])
    return [casesmod.number(x) for x in p], [casesmod.number(x) for x in n]

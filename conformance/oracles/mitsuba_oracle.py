"""Mitsuba 3 as an oracle: `sphere` and `rectangle` shapes, scene.ray_intersect.

A scene is ``mi.load_dict`` of the case's shapes and nothing else — no
emitter, sensor or integrator; Mitsuba needs none to trace rays.  Shape ids
are ``obj_<index>``, which is how a hit is mapped back to the case's object.
A plane is a `rectangle` (since Mitsuba 3.7 a two-triangle mesh traced by
Embree in binary32), sized by standins.plane_quad.

What Mitsuba computes in, read in its source (spec/10 has the details and the
files): rays, shape parameters and transforms are binary32 (Ray3f, Point3f);
`sphere` solves its quadratic in binary64 in the scalar variants and binary32
in the *_ad_* variants (``Value`` in Sphere::ray_intersect_preliminary_impl),
after moving the ray's origin to the plane through the centre perpendicular
to the ray — a point it computes as ``ray(plane_t)``, in binary32 in every
variant; the rectangle's triangles are Embree's binary32 test.  The budgets
below are built from exactly those steps.

One answer of Mitsuba's is not a witness at all: where its shifted origin
lies on the sphere, B = C = 0 in its own arithmetic, and `solve_quadratic`
forms 0/0 (ZERO_OVER_ZERO, spec/10).  ``zero_over_zero`` decides it from the
inputs by repeating Mitsuba's steps in its own precision.
"""
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import outcomes
from ..precision import BINARY32, BINARY64
from .outcomes import FLOAT32_MAX
from .precision import (BUDGET_SAFETY, EMBREE_LARGE, FLUSH32, U32, U64, rounding_error32,
                        sideways, to_f32)
from .standins import plane_quad, quad_corners, quad_floor

VARIANTS = ("scalar_rgb", "llvm_ad_rgb")

ZERO_OVER_ZERO = ("oracle defect: Mitsuba's solve_quadratic forms 0/0 when the shifted origin "
                  "is on the sphere (B = C = 0)")
"""The cause recorded for a miss that Mitsuba's arithmetic did not produce: with B = C = 0,
math::solve_quadratic (include/mitsuba/core/math.h) has discrim = 0 and temp = -0.5 (b +
copysign(0, b)) = 0, so its Vieta root x1p = c / temp is 0/0 = NaN; dr::minimum and
dr::maximum pass the NaN on to near_t and far_t, and Sphere::ray_intersect_preliminary_impl
(src/shapes/sphere.cpp) rejects the double root at plane_t >= 0 by its NaN-aware out_bounds."""


def llvm_available():
    """(True, '') if the llvm_ad_rgb variant can run here, else (False, why)."""
    import mitsuba as mi
    if "llvm_ad_rgb" not in mi.variants():
        return False, "the installed Mitsuba has no llvm_ad_rgb variant"
    try:
        mi.set_variant("llvm_ad_rgb")
        import drjit as dr
        dr.eval(mi.Float([1.0]) + 1)
        return True, ""
    except Exception as exc:                         # no libLLVM on this machine
        return False, f"llvm_ad_rgb could not start: {exc}"


@dataclass
class Hit:
    """What Mitsuba reported for one ray (t along Mitsuba's binary32 direction)."""
    t: float            # inf on a miss
    index: int          # the case's object index, -1 on a miss
    p: tuple
    n: tuple


class MitsubaOracle:
    def __init__(self, variant):
        import mitsuba as mi
        self.variant = variant
        self.mi = mi
        mi.set_variant(variant)
        # Mitsuba warns about the transform of huge and tiny spheres; the
        # budgets say what that costs, so the warnings would only be noise
        mi.set_log_level(mi.LogLevel.Error)
        self.diff = "_ad_" in variant
        self.u_c = U32 if self.diff else U64     # the precision of `sphere`'s quadratic

    # ---- building -----------------------------------------------------

    def quads(self, rays, planes):
        """One quad per plane, containing every ray's crossing (standins.plane_quad)."""
        out = []
        for plane in planes:
            N = np.array(plane.normal, dtype=np.float64)
            n_len = float(np.linalg.norm(N))
            n_hat, offset = N / n_len, plane.distance / n_len
            pts = []
            for ray in rays:
                # the crossing; the foot of the origin where there is none
                s = float(ray.P @ n_hat + offset)
                m = -float(ray.d @ n_hat)
                crosses = m != 0 and math.isfinite(s / m)
                pts.append(ray.P + ray.d * (s / m) if crosses else ray.P - s * n_hat)
            out.append(plane_quad(n_hat, offset, pts, quad_floor(pts)))
        return out

    def scene(self, objects, quads):
        mi = self.mi
        shapes, q = {"type": "scene"}, iter(quads)
        for i, obj in enumerate(objects):
            if obj.kind == "sphere":
                shapes[f"obj_{i}"] = {"type": "sphere", "center": [float(c) for c in obj.center],
                                      "radius": float(obj.radius)}
            else:
                Q, a, b, W = next(q)
                n_hat = np.cross(a, b)
                M = np.eye(4)
                M[:3, 0], M[:3, 1], M[:3, 2], M[:3, 3] = W * a, W * b, n_hat, Q
                shapes[f"obj_{i}"] = {"type": "rectangle",
                                      "to_world": mi.ScalarTransform4f(M.tolist())}
        return mi.load_dict(shapes)

    # ---- tracing ------------------------------------------------------

    def trace(self, objects, rays):
        """[Hit] for `rays` (RayGeom) cast at a scene of `objects`, and the quads."""
        planes = [o for o in objects if o.kind == "plane"]
        quads = self.quads(rays, planes)
        scene = self.scene(objects, quads)
        o = to_f32([r.P for r in rays])
        d = to_f32([r.d for r in rays])
        if self.diff:
            hits = self._trace_vector(scene, o, d)
        else:
            hits = [self._trace_one(scene, oi, di) for oi, di in zip(o, d)]
        return hits, quads

    def _index(self, shape_id):
        return int(shape_id.split("_")[1])

    def _trace_one(self, scene, o, d):
        mi = self.mi
        si = scene.ray_intersect(mi.Ray3f(mi.Point3f(*map(float, o)), mi.Vector3f(*map(float, d))))
        if not si.is_valid():
            return Hit(math.inf, -1, (), ())
        return Hit(float(si.t), self._index(si.shape.id()), tuple(map(float, si.p)),
                   tuple(map(float, si.n)))

    def _trace_vector(self, scene, o, d):
        mi, dr = self.mi, __import__("drjit")
        ray = mi.Ray3f(mi.Point3f(o[:, 0], o[:, 1], o[:, 2]), mi.Vector3f(d[:, 0], d[:, 1], d[:, 2]))
        si = scene.ray_intersect(ray)
        valid = si.is_valid().numpy()
        t = si.t.numpy()
        p, n = np.array(si.p.numpy()).T, np.array(si.n.numpy()).T
        reg = dr.reinterpret_array(mi.UInt32, si.shape).numpy()
        ids = {int(dr.reinterpret_array(mi.UInt32, mi.ShapePtr(s)).numpy()[0]): self._index(s.id())
               for s in scene.shapes()}
        return [Hit(float(t[k]), ids[int(reg[k])], tuple(map(float, p[k])), tuple(map(float, n[k])))
                if valid[k] else Hit(math.inf, -1, (), ()) for k in range(len(t))]

    # ---- where Mitsuba's answer is its defect, not its rounding ---------

    def shifted_quadratic(self, ray, sphere):
        """ShiftedQuadratic: A, B, C and plane_t of Sphere::ray_intersect_preliminary_impl for
        `ray` (RayGeom) and `sphere`, as this variant computes them — exact Fractions, each
        operation rounded once to its precision (fmadd once), in Mitsuba's order — or None
        where a step leaves the normal range: flush-to-zero there is not the same in every
        variant (measured: llvm_ad_rgb keeps a radius whose square scalar_rgb flushes)."""
        value = BINARY32 if self.diff else BINARY64      # `Value` in that function
        try:
            return _shifted_quadratic(ray, sphere, value, fused=self.diff)
        except _OutOfRange:
            return None

    def zero_over_zero(self, ray, sphere):
        """The ShiftedQuadratic where Mitsuba's own arithmetic has B = C = 0 with its double
        root at plane_t >= 0, so that solve_quadratic's 0/0 (ZERO_OVER_ZERO), not its
        rounding, decides whether the ray hits; None elsewhere."""
        q = self.shifted_quadratic(ray, sphere)
        if q is not None and q.A != 0 and q.B == 0 and q.C == 0 and q.plane_t >= 0:
            return q
        return None

    # ---- error budgets ------------------------------------------------

    def _ray_errors(self, ray):
        """Per-component error of the origin Mitsuba receives, and |delta d|."""
        e_o = rounding_error32(ray.P)
        dd = rounding_error32(ray.d) + 2 * U64 * np.abs(ray.d)
        return e_o, float(np.linalg.norm(dd)), dd

    def sphere_budget(self, ray, sphere, g):
        """The SphereBudget of Mitsuba's `sphere` for this ray (spec/10)."""
        u, uc, causes = U32, self.u_c, []
        e_o, dd, _ = self._ray_errors(ray)
        C = np.asarray(sphere.center, dtype=np.float64)
        e_c = rounding_error32(C)
        r = sphere.radius
        # Mitsuba's radius: |to_world (1, 0, 0)| = sqrt(fl32(r*r)) in binary32,
        # with r*r flushed to zero below binary32's normal range
        with np.errstate(over="ignore", under="ignore"):
            r2 = np.float32(r) * np.float32(r)
            r32 = float(np.sqrt(r2)) if r2 >= FLUSH32 else 0.0
        l = ray.P - C
        F = ray.P + ray.d * g.t_mid                     # the foot: Mitsuba's new origin
        # plane_p = fmadd(d, plane_t, o) is rounded to binary32 in every
        # variant, except where d_i = 0: there it is o_i, exactly
        moving = to_f32(ray.d) != 0
        e = e_o + e_c + np.where(moving, u * np.abs(F), 0.0) + FLUSH32
        along_extra = 2 * u * r + 4 * uc * (float(np.linalg.norm(l)) + r)
        if self.diff:
            # l = o - c and o' = plane_p - c in binary32: the first exactly as
            # numpy's binary32 rounds it, the second bounded (it is o_i - c_i
            # again where d_i = 0)
            o32, c32 = to_f32(ray.P), to_f32(C)
            e_l = np.abs((o32 - c32).astype(np.float64) - (o32.astype(np.float64) - c32))
            e = e + e_l + np.where(moving, u * np.abs(F - C), e_l)
            along_extra += 4 * u * (g.b + r)
        else:
            along_extra += u * abs(g.t_mid)             # ray(FloatP(plane_t)) vs plane_t
        lat, along = sideways(e, ray.d)
        l_norm = float(np.linalg.norm(l))
        lat = BUDGET_SAFETY * (lat + l_norm * dd)
        along = BUDGET_SAFETY * (along + l_norm * dd + along_extra)
        # h^2 / r^2 from C = |o'|^2 - r^2 (three squares, r^2, a subtraction
        # that is exact near tangency) and discrim = fmsub(B, B, 4 A C)
        h2_err = BUDGET_SAFETY * uc * (3 * g.bn ** 2 + 1 + 3 * abs(g.h2n))
        if self.diff:
            h2_err += BUDGET_SAFETY * 4 * FLUSH32 / (r * r)
        limit = 1.8e19 if self.diff else 1.3e154        # |l|^2, r^2 must not overflow
        if not math.isfinite(r32) or r32 == 0 or l_norm > limit or r > limit:
            causes.append("not witnessable: the sphere overflows or underflows Mitsuba's precision")
            lat = along = math.inf
        elif float(np.max(np.abs(C))) + r >= EMBREE_LARGE:
            causes.append("not witnessable: Embree drops primitives beyond 1.844e18")
            lat = along = math.inf
        elif float(np.max(np.abs(ray.P))) >= EMBREE_LARGE:
            causes.append("not witnessable: Embree refuses rays with origins beyond 1.844e18")
            lat = along = math.inf
        if lat >= r:
            causes.append("not witnessable at this precision: the sideways error exceeds the radius")
        dr_ = abs(r32 - r) if math.isfinite(r32) else math.inf
        return outcomes.SphereBudget(lat=lat, along=along, r_lo=max(0.0, r - dr_), r_hi=r + dr_,
                                     rel_t=BUDGET_SAFETY * (3 * u if self.diff else 2 * u),
                                     h2_err=h2_err, causes=causes)

    def plane_budget(self, ray, plane, g, quad):
        u, causes = U32, []
        Q, a, b, W = quad
        e_o, _, dd_vec = self._ray_errors(ray)
        e_v = 3 * u * (np.abs(Q) + W * (np.abs(a) + np.abs(b)))       # fl32 matrix, transform
        n_hat = g.n_hat
        V_far = float(np.max(np.linalg.norm(quad_corners(*quad) - ray.P, axis=1)))
        dn = BUDGET_SAFETY * (float(np.sum(e_v * np.abs(n_hat))) + float(np.sum(e_o * np.abs(n_hat)))
                  + 4 * u * V_far + 6 * u * W + 4 * U64 * float(np.linalg.norm(Q)))
        dm = BUDGET_SAFETY * (float(np.sum(dd_vec * np.abs(n_hat))) + 6 * u)
        if float(np.max(np.abs(quad_corners(*quad)))) >= EMBREE_LARGE:
            causes.append("not witnessable: Embree drops primitives beyond 1.844e18")
            dn = dm = math.inf
        elif float(np.max(np.abs(ray.P))) >= EMBREE_LARGE:
            causes.append("not witnessable: Embree refuses rays with origins beyond 1.844e18")
            dn = dm = math.inf
        elif V_far * 4 * W * W >= FLOAT32_MAX / 2:
            # Embree's t = (v0 - o).Ng / d.Ng with the unnormalised Ng = e1 x e2
            causes.append("not witnessable: Embree's binary32 triangle test overflows "
                          "(|v0 - o| |e1 x e2| beyond binary32) for a plane this far")
            dn = dm = math.inf
        budget = outcomes.PlaneBudget(dn=dn, dm=dm, rel_t=BUDGET_SAFETY * 2 * u, causes=causes)
        budget.may_escape = outcomes.may_escape(ray, g, quad, dn, dm)
        return budget

    @staticmethod
    def sphere_point_bound(ray, obj, t_half, X):
        """Bounds on |si.p - X*| and |si.n - n*| given the t error t_half."""
        # Y = ray(t) in binary32 is within Y_err of X*; si.n = normalize(Y - C)
        # and (scalar variants) si.p = C + r si.n re-project it; both move at
        # most twice as far as Y does, plus their own binary32 rounding.
        u = U32
        C, r = np.asarray(obj.center), obj.radius
        Y_err = t_half + u * float(np.sum(np.abs(X))) + u * float(np.linalg.norm(X - ray.P))
        spread = 3 * u * (float(np.linalg.norm(X)) + float(np.linalg.norm(C)) + r)
        return BUDGET_SAFETY * (2 * Y_err + spread), BUDGET_SAFETY * ((2 * Y_err + spread) / r + 3 * u)

    @staticmethod
    def rect_point_bound(ray, quad, t_half, X):
        """Bounds on |si.p - X*| and |si.n - n*|; the normal's is None where
        Mitsuba's face normal normalize(e1 x e2) overflows binary32."""
        u = U32
        Q, a, b, W = quad
        e_v = float(np.sum(3 * u * (np.abs(Q) + W * (np.abs(a) + np.abs(b)))))
        p = BUDGET_SAFETY * (t_half + e_v + 4 * u * (float(np.linalg.norm(X)) + float(np.linalg.norm(X - ray.P)) + W))
        n = BUDGET_SAFETY * (8 * e_v / W + 4 * u) if 16 * W ** 4 < FLOAT32_MAX else None
        return p, n


@dataclass(frozen=True)
class ShiftedQuadratic:
    """The quadratic A t^2 + B t + C that Mitsuba's `sphere` solves about its shifted
    origin, and plane_t, the t of that origin (exact values of Mitsuba's floats)."""
    A: Fraction
    B: Fraction
    C: Fraction
    plane_t: Fraction


class _OutOfRange(ArithmeticError):
    """A step's result is nonzero and outside the precision's normal range."""


def _round(q, precision):
    """The Fraction q rounded to nearest-even in `precision`; _OutOfRange past its normal range."""
    if q == 0:
        return Fraction(0)
    a = abs(q)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    if Fraction(2) ** e < precision.tiny or a > precision.max:
        raise _OutOfRange(q)
    bits = -round(math.log2(precision.u))          # significand bits: 24, 53
    quantum = Fraction(2) ** (e - bits + 1)
    n, rest = divmod(a, quantum)
    if rest * 2 > quantum or (rest * 2 == quantum and n % 2):
        n += 1
    out = n * quantum
    if out > precision.max:
        raise _OutOfRange(q)
    return out if q > 0 else -out


def _sqrt(q, precision):
    """sqrt(q) rounded to `precision` (200 bits past the point first: no tie is that close)."""
    if q == 0:
        return Fraction(0)
    k = 200 + max(0, q.denominator.bit_length() - q.numerator.bit_length())
    return _round(Fraction(math.isqrt((q.numerator << (2 * k)) // q.denominator), 1 << k), precision)


def _dot(a, b, precision, fused):
    """dr::dot of two 3-vectors: an fmadd chain on JIT arrays (the *_ad_* variants),
    a sum of rounded products on scalars."""
    if fused:
        out = _round(a[0] * b[0], precision)
        for x, y in zip(a[1:], b[1:]):
            out = _round(x * y + out, precision)
        return out
    p = [_round(x * y, precision) for x, y in zip(a, b)]
    return _round(_round(p[0] + p[1], precision) + p[2], precision)


def _exact32(values):
    """The binary32 numbers Mitsuba receives for `values`, as Fractions."""
    x = to_f32(values).astype(np.float64)
    if not np.all(np.isfinite(x)):
        raise _OutOfRange(values)
    return [Fraction(float(v)) for v in np.atleast_1d(x)]


def _shifted_quadratic(ray, sphere, value, fused):
    single = lambda q: _round(q, BINARY32)
    o, d = _exact32(ray.P), _exact32(ray.d)                       # Ray3f: binary32
    c = _exact32(sphere.center)                                   # to_world's translation
    (r32,) = _exact32([sphere.radius])
    radius = _sqrt(single(r32 * r32), BINARY32)                  # |to_world (1, 0, 0)|
    V = lambda q: _round(q, value)
    l = [V(oi - ci) for oi, ci in zip(o, c)]
    A = _dot(d, d, value, fused)
    norm_d = _sqrt(A, value)
    if norm_d == 0:
        raise _OutOfRange(A)
    plane_t = V(_dot([-x for x in l], d, value, fused) / norm_d)
    t32 = single(plane_t)                                         # FloatP(plane_t)
    shifted = [V(single(di * t32 + oi) - ci) for di, oi, ci in zip(d, o, c)]   # ray(t) - c
    B = V(2 * _dot(shifted, d, value, fused))
    C = V(_dot(shifted, shifted, value, fused) - V(radius * radius))
    return ShiftedQuadratic(A, B, C, plane_t)

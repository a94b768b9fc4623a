"""Peers at array speed: Mitsuba 3's sphere step on Dr.Jit arrays, as a bulk kernel.

A scene per case costs a millisecond or more (mi.load_dict and a trace), so 10^8 cases
cannot go through Mitsuba's scene one by one.  spec/09, "A driver for a renderer", gives
the faithful route for a renderer whose sphere code computes both roots before it picks
one: call that step, with the peer's formulas and precision, on every case at once, and
apply to each root the peer's own acceptance.

Mitsuba 3.9.1's Sphere::ray_intersect_preliminary_impl (src/shapes/sphere.cpp), in the
`llvm_ad_rgb` variant (Value is binary32: `dr::is_diff_v<Float>`), with
include/mitsuba/core/math.h's solve_quadratic and drjit's dot, squared_norm and norm (an
fmadd chain over the coordinates, include/drjit/array_base.h and array_router.h):

    l = o - c;  plane_t = dot(-l, d) / norm(d);  o' = ray(plane_t) - c   (ray(t) = fmadd(d, t, o))
    A = squared_norm(d);  B = 2 dot(o', d);  C = squared_norm(o') - radius^2
    (found, near_t, far_t) = solve_quadratic(A, B, C);  near_t += plane_t;  far_t += plane_t

with radius = norm(to_world (1, 0, 0)) = sqrt(fl32(r^2)).  Mitsuba keeps the closest root
with 0 <= t <= maxt (maxt = the largest binary32 number, Ray3f's default); the kernel keeps
each root that passes that test, in order (two equal roots are one hit, decision 1).

solve_quadratic is transcribed rather than called: mi.math.solve_quadratic on llvm arrays
(like dr.minimum and dr.maximum, which it uses) aborts the process inside LLVM 15's x86
backend, which cannot select the NaN-propagating fminimum; drjit's minimum is
`(a < b || a != a) ? a : b` (include/drjit/array_utils.h) and is written so here.
tests/test_bulk_peers.py ties this kernel to Mitsuba's own code: to solve_quadratic as the
wheel compiles it (`mitsuba.scalar_rgb`, binary32) and to scene.ray_intersect on one-sphere
scenes, bit for bit.
"""
import numpy as np

VARIANT = "llvm_ad_rgb"


def _mitsuba():
    """mitsuba, set to VARIANT (its log quiet: the warnings for huge and tiny spheres say
    nothing the grading does not), and drjit."""
    import mitsuba as mi
    if mi.variant() != VARIANT:
        mi.set_variant(VARIANT)
        mi.set_log_level(mi.LogLevel.Error)
    import drjit as dr
    return mi, dr


def _minimum(dr, a, b):
    """drjit's minimum_: (a < b || a != a) ? a : b — a NaN in a is kept, one in b too."""
    return dr.select((a < b) | (a != a), a, b)


def _maximum(dr, a, b):
    return dr.select((a > b) | (a != a), a, b)


def solve_quadratic(a, b, c):
    """Mitsuba's math::solve_quadratic(a, b, c) -> (found, x0, x1) on Dr.Jit arrays, step for
    step: the linear case -c/b, discrim = fmsub(b, b, 4 a c), the larger-magnitude root
    -(b + copysign(sqrt(discrim), b)) / 2 over a and its Vieta partner c / temp, ordered."""
    mi, dr = _mitsuba()
    linear = a == 0
    valid_linear = linear & (b != 0)
    x_linear = -c / b
    discrim = dr.fma(b, b, -(4.0 * a * c))
    valid_quadratic = ~linear & (discrim >= 0)
    temp = -0.5 * (b + dr.copysign(dr.sqrt(discrim), b))
    x0p, x1p = temp / a, c / temp
    x0 = dr.select(linear, x_linear, _minimum(dr, x0p, x1p))
    x1 = dr.select(linear, x_linear, _maximum(dr, x0p, x1p))
    return valid_linear | valid_quadratic, x0, x1


def _dot(dr, u, w):
    """drjit's dot of two 3-vectors of arrays: u0 w0, then fmadd of each next product."""
    out = u[0] * w[0]
    for i in (1, 2):
        out = dr.fma(u[i], w[i], out)
    return out


def sphere_roots(o, d, center, r):
    """(found, near_t, far_t) of Sphere::ray_intersect_preliminary_impl for rays (o, d) and
    spheres (center, r) — mi.Point3f, mi.Vector3f, mi.Point3f, mi.Float — in binary32."""
    mi, dr = _mitsuba()
    radius = dr.sqrt(_dot(dr, (r, 0.0, 0.0), (r, 0.0, 0.0)))   # norm(to_world (1, 0, 0))
    l = o - center
    plane_t = _dot(dr, -l, d) / dr.sqrt(_dot(dr, d, d))
    shifted = mi.Ray3f(o, d)(plane_t) - center
    A = _dot(dr, d, d)
    B = 2.0 * _dot(dr, shifted, d)
    C = _dot(dr, shifted, shifted) - radius * radius
    found, near_t, far_t = solve_quadratic(A, B, C)
    return found, near_t + plane_t, far_t + plane_t


def rays(inputs):
    """(o, d) of the input columns as Mitsuba's binary32 Ray3f receives them: a normalize=1
    direction made unit by Dr.Jit's own dr.normalize in binary32 (d rsqrt(|d|^2)), as
    Mitsuba's sensors make theirs."""
    mi, dr = _mitsuba()
    column = lambda name: np.ascontiguousarray(inputs[name], dtype=np.float32)
    o = mi.Point3f(*(column(f"origin{i}") for i in range(3)))
    d = mi.Vector3f(*(column(f"direction{i}") for i in range(3)))
    unit = mi.Bool(np.asarray(inputs["normalize"]) == 1)
    return o, dr.select(unit, dr.normalize(d), d)


def mitsuba_sphere(inputs):
    """The bulk kernel: the sphere input columns -> kind, count, value0, value1 of the roots
    Mitsuba's llvm_ad_rgb sphere accepts (0 <= t <= maxt), in order."""
    mi, dr = _mitsuba()
    o, d = rays(inputs)
    center = mi.Point3f(*(np.ascontiguousarray(inputs[f"center{i}"], dtype=np.float32)
                          for i in range(3)))
    r = mi.Float(np.ascontiguousarray(inputs["radius"], dtype=np.float32))
    found, near_t, far_t = sphere_roots(o, d, center, r)
    maxt = mi.Ray3f().maxt
    near_ok = found & (near_t >= 0) & (near_t <= maxt)
    far_ok = found & (far_t >= 0) & (far_t <= maxt) & ~(near_ok & (far_t == near_t))
    near_t, far_t, near_ok, far_ok = (x.numpy() for x in (near_t, far_t, near_ok, far_ok))
    count = near_ok.astype(np.int64) + far_ok
    t1 = np.where(near_ok, near_t, np.where(far_ok, far_t, -1.0))
    t2 = np.where(near_ok & far_ok, far_t, -1.0)
    return {"kind": np.zeros(len(count), dtype=np.int64), "count": count,
            "value0": t1.astype(np.float64), "value1": t2.astype(np.float64)}

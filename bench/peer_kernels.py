"""Peers at array speed: Mitsuba 3's sphere step on Dr.Jit arrays, and Embree through trimesh
on the planes of plane/beam, as bulk kernels.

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
each root that passes that test, in order (two equal roots are one hit, decision 1).  A
normalize 0 direction is given to it as it is, as any Ray3f may hold one: there plane_t, the
foot's distance, is not its parameter, and Mitsuba's roots lose bits (spec/10, "Where
Mitsuba's answer is its own defect").

solve_quadratic is transcribed rather than called: mi.math.solve_quadratic on llvm arrays
(like dr.minimum and dr.maximum, which it uses) aborts the process inside LLVM 15's x86
backend, which cannot select the NaN-propagating fminimum; drjit's minimum is
`(a < b || a != a) ? a : b` (include/drjit/array_utils.h) and is written so here.
tests/test_bulk_peers.py ties this kernel to Mitsuba's own code: to solve_quadratic as the
wheel compiles it (`mitsuba.scalar_rgb`, binary32) and to scene.ray_intersect on one-sphere
scenes, bit for bit.

Embree through trimesh (`embree_plane`) is given a mesh, which is a plane only where its
vertices lie exactly on it: the family plane/beam gives 2^16 consecutive cases one plane,
whose frame (conformance/generator/plane.py, beam_frame) makes quads of binary32 corners
exactly on it.  The kernel casts each plane's rays at one quad of that frame, of a size
fixed by the plane alone (beam_reach) that holds every crossing with room to spare — so that
a case's answer does not depend on the rays cast beside it — and so that the quad's edge
never decides a case, through trimesh.ray.ray_pyembree's intersects_location — trimesh's
own frame (its mesh scaled to about 100 units), Embree's binary32 triangle test, and the
location as the line's crossing of the face's plane in binary64, dropping |d.n| <= 1e-5
(intersections.planes_lines).  t is the location's distance along trimesh's unit direction
((X - P).d-hat, in the case's units where normalize is 0).
"""
import math
from fractions import Fraction

import numpy as np

from conformance.generator.plane import beam_frame

VARIANT = "llvm_ad_rgb"


def mitsuba_variant():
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
    mi, dr = mitsuba_variant()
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


def dot(dr, u, w):
    """drjit's dot of two 3-vectors of arrays: u0 w0, then fmadd of each next product."""
    out = u[0] * w[0]
    for i in (1, 2):
        out = dr.fma(u[i], w[i], out)
    return out


def sphere_roots(o, d, center, r):
    """(found, near_t, far_t) of Sphere::ray_intersect_preliminary_impl for rays (o, d) and
    spheres (center, r) — mi.Point3f, mi.Vector3f, mi.Point3f, mi.Float — in binary32."""
    mi, dr = mitsuba_variant()
    radius = dr.sqrt(dot(dr, (r, 0.0, 0.0), (r, 0.0, 0.0)))   # norm(to_world (1, 0, 0))
    l = o - center
    plane_t = dot(dr, -l, d) / dr.sqrt(dot(dr, d, d))
    shifted = mi.Ray3f(o, d)(plane_t) - center
    A = dot(dr, d, d)
    B = 2.0 * dot(dr, shifted, d)
    C = dot(dr, shifted, shifted) - radius * radius
    found, near_t, far_t = solve_quadratic(A, B, C)
    return found, near_t + plane_t, far_t + plane_t


def rays(inputs):
    """(o, d) of the input columns as Mitsuba's binary32 Ray3f receives them: a normalize=1
    direction made unit by Dr.Jit's own dr.normalize in binary32 (d rsqrt(|d|^2)), as
    Mitsuba's sensors make theirs."""
    mi, dr = mitsuba_variant()
    column = lambda name: np.ascontiguousarray(inputs[name], dtype=np.float32)
    o = mi.Point3f(*(column(f"origin{i}") for i in range(3)))
    d = mi.Vector3f(*(column(f"direction{i}") for i in range(3)))
    unit = mi.Bool(np.asarray(inputs["normalize"]) == 1)
    return o, dr.select(unit, dr.normalize(d), d)


def mitsuba_sphere(inputs):
    """The bulk kernel: the sphere input columns -> kind, count, value0, value1 of the roots
    Mitsuba's llvm_ad_rgb sphere accepts (0 <= t <= maxt), in order."""
    mi, dr = mitsuba_variant()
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


def beam_reach(Q):
    """Half the side of a beam quad, in the plane's units along a-hat and b-hat, from the
    plane's point Q = (c 2^w, 0, 0) alone: a crossing of plane/beam is at most 8 2^w from Q
    (the aim within 2^(w+2) sqrt 2, and the drift of P's binary32 rounding, 2^-24 |P| sqrt 3
    with |P| <= 21 2^w, over a cosine >= 2^-19 / sqrt 3, below 2 2^w), and w is at most 4 and,
    where c is not 0 (1 <= |c| <= 8), at most the exponent of |Q_x|; twice that bound."""
    w = 4 if Q[0] == 0 else min(4, math.frexp(abs(Q[0]))[1] - 1)
    return math.ldexp(16.0, w)


def beam_quad(N, d):
    """The corners (4, 3) of the quad of the beam plane (N, d): Q +- 2^i a +- 2^j b of
    beam_frame, 2^i |a| and 2^j |b| the least powers of two times |a|, |b| at least
    beam_reach(Q) — a function of the plane alone, so that a case's answer never depends on the rays cast
    beside it — every corner checked to be binary32 and exactly on the plane."""
    Q, a, b = (np.array(v, dtype=np.float64) for v in beam_frame(N, d))
    N = np.asarray(N, dtype=np.float64)
    reach = beam_reach(Q)
    steps = [math.ldexp(1.0, math.frexp(reach / math.sqrt(v @ v))[1]) for v in (a, b)]
    corners = np.array([Q + s * steps[0] * a + r * steps[1] * b
                        for s, r in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    exact = [Fraction(float(x)) for x in N]
    for corner in corners:
        if not (np.float32(corner).astype(np.float64) == corner).all() or \
                sum(Fraction(float(c)) * n for c, n in zip(corner, exact)) + Fraction(d) != 0:
            raise ValueError(f"plane {N.tolist()}, {d}: a quad corner {corner.tolist()} is not a "
                             f"binary32 point exactly on it (not a plane/beam plane?)")
    return corners


def embree_plane(inputs):
    """The bulk kernel: the plane input columns -> kind, count, value0 of Embree's hit through
    trimesh on each case's plane (the module's docstring), the cases grouped by plane."""
    import trimesh
    from trimesh.ray import ray_pyembree
    vector = lambda name: np.stack([inputs[f"{name}{i}"] for i in range(3)], axis=1)
    P, D, N = vector("origin"), vector("direction"), vector("normal")
    d = np.asarray(inputs["distance"], dtype=np.float64)
    unit = np.asarray(inputs["normalize"]) == 1
    n = len(d)
    count, t = np.zeros(n, dtype=np.int64), np.full(n, -1.0)
    planes, which = np.unique(np.column_stack([N, d]), axis=0, return_inverse=True)
    for k, plane in enumerate(planes):
        rows = np.flatnonzero(which.reshape(-1) == k)
        corners = beam_quad(plane[:3], plane[3])
        # an exact change of units, the quad near unit size (as the crossval oracle does)
        e = math.frexp(float(np.max(np.abs(corners[1] - corners[3]))))[1]
        mesh = trimesh.Trimesh(vertices=np.ldexp(corners, -e), faces=[[0, 1, 2], [0, 2, 3]],
                               process=False)
        origins = np.ldexp(P[rows], -e)
        with np.errstate(all="ignore"):
            locations, hit, _ = ray_pyembree.RayMeshIntersector(mesh).intersects_location(
                origins, D[rows], multiple_hits=False)
        along = trimesh.util.unitize(D[rows[hit]])
        t_unit = np.ldexp(np.einsum("ij,ij->i", locations - origins[hit], along), e)
        length = np.linalg.norm(D[rows[hit]], axis=1)
        count[rows[hit]] = 1
        t[rows[hit]] = np.where(unit[rows[hit]], t_unit, t_unit / length)
    return {"kind": np.zeros(n, dtype=np.int64), "count": count, "value0": t}

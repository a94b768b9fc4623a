"""trimesh as an oracle: mesh stand-ins cast with trimesh's two intersectors.

* ``embree`` — trimesh.ray.ray_pyembree (embreex): Embree finds the triangle
  in binary32, in trimesh's own frame (vertices minus their bounding box's
  corner, scaled to about 100 units); trimesh then computes the hit location
  in binary64 as the line's crossing of that triangle's plane, and casts
  again from just past it (1e-6 of the mesh's size) for the next hit.
* ``numpy`` — trimesh.ray.ray_triangle: every candidate triangle (an rtree
  broad phase) tested in binary64, with a barycentric tolerance of 1e-13
  and hits up to 1e-6 *behind* the origin counted as forward.

Both report every hit along the ray, so a sphere case checks both roots.
The whole problem is first scaled by a power of two (exact) so that the
stand-in's features are near unit size: trimesh calls a triangle degenerate
when the cross product of its edges is below 1e-13, which would otherwise
drop the faces of small spheres.  t comes back as (location - P).d.
"""
import math
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np
import trimesh
from trimesh.ray import ray_pyembree, ray_triangle

from . import outcomes
from .precision import BUDGET_SAFETY, U32, U64, sideways
from .standins import plane_quad, quad_corners, quad_triangles, sphere_patch

MODES = ("embree", "numpy")
FORWARD_SLACK = 1e-6        # ray_triangle keeps hits with distance > -1e-6, but its
                            # rtree broad phase may already have dropped them
BARYCENTRIC_TOL = 1e-13     # ray_triangle's tol.zero
EMBREE_OFFSET = 1e-6        # ray_pyembree's step past a hit, times mesh.scale
PARALLEL = 1e-5             # intersections.planes_lines drops |d.n| <= 1e-5
MIN_FACE = 2.0 ** -16       # trimesh calls a triangle degenerate when |edge x edge|
                            # < 1e-13 (tol.zero); in units where r is in [1/2, 1),
                            # faces of 2^-16 radians stay a factor 40 above that


@dataclass
class Standin:
    """What was built for one object: enough to bound its error."""
    kind: str
    level: int = 0          # icosphere level (spheres)
    depth: float = 0.0      # 1 - inscribed radius / r
    face: float = 0.0       # face size, radians (spheres)
    quad: tuple = None      # (Q, a, b, W) in world units (planes)


class TrimeshOracle:
    def __init__(self, mode):
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        self.mode = mode
        self.u = U32 if mode == "embree" else U64     # the precision deciding hit/miss

    # ---- building -----------------------------------------------------

    def _levels(self, ray, sphere, extent):
        """(depth goal, smallest face, culling margin) for a sphere's icosphere.

        Refine until the polyhedron's depth below the sphere is no larger
        than the binary64 error of the t trimesh reports (finer would not
        show); never to faces smaller than the sideways error that decides
        which face is hit (finer faces would only be picked at random), nor
        than 2^10 units of the precision the vertices are held in, nor than
        MIN_FACE (they would be degenerate).  Keep every face within that sideways error of
        the line, so that the perturbed ray finds the faces the whole
        icosphere would offer it."""
        r = sphere.radius
        C = np.asarray(sphere.center, dtype=np.float64)
        l = float(np.linalg.norm(ray.P - C))
        goal = 16 * U64 * (1 + l / r)
        lat_v = self._verdict_lateral(ray, C, r, C - r)
        min_face = max(MIN_FACE, 2 ** 10 * self.u * extent / r,
                       2 ** 10 * U64 * float(np.max(np.abs(C))) / r, lat_v / r)
        return goal, min_face, lat_v / r

    def _verdict_lateral(self, ray, C, r, corner):
        """The sideways error deciding hit/miss for a sphere (world units)."""
        t_mid = -float((ray.P - C) @ ray.d)
        F = ray.P + ray.d * t_mid
        ev = self._verdict_errors(ray, np.abs(F - C) + r + np.abs(C), (corner,))
        lat_v, _ = sideways(ev, ray.d)
        return BUDGET_SAFETY * (lat_v + self.u * (abs(t_mid) + r))

    def build(self, objects, ray):
        """(triangles (n,3,3) world, face -> object index, [Standin])."""
        tris, owner, standins = [], [], []
        extent = self._extent(objects, ray)
        for i, obj in enumerate(objects):
            if obj.kind == "sphere":
                goal, min_face, margin = self._levels(ray, obj, extent)
                world, level, depth, face = sphere_patch(
                    obj.center, obj.radius, [ray.P], [ray.d], goal, 60, min_face, margin)
                standins.append(Standin("sphere", level, depth, face))
            else:
                N = np.asarray(obj.normal, dtype=np.float64)
                n_len = float(np.linalg.norm(N))
                n_hat, offset = N / n_len, obj.distance / n_len
                s, m = float(ray.P @ n_hat + offset), -float(ray.d @ n_hat)
                # the crossing; the foot of the origin where there is none
                X = ray.P + ray.d * (s / m) if m != 0 and math.isfinite(s / m) else \
                    ray.P - s * n_hat
                # trimesh frames the quad itself (binary32 relative to its
                # size), so its size follows the ray's length: an eighth of
                # it keeps Embree's sideways error (u32 t) far inside the quad
                # and the tilt of its binary64 corners (u64 |X| / W) small
                floor = max(float(np.max(np.abs(X - ray.P))) / 8,
                            2.0 ** 20 * U64 * float(np.max(np.abs(X))), 1e-300)
                quad = plane_quad(n_hat, offset, [X], floor)
                world = quad_triangles(*quad)
                standins.append(Standin("plane", quad=quad))
            tris.append(world)
            owner += [i] * len(world)
        return (np.concatenate(tris) if tris else np.zeros((0, 3, 3)),
                np.array(owner, dtype=np.int64), standins)

    @staticmethod
    def _extent(objects, ray):
        """The size of the mesh trimesh will frame: spheres' diameters, and
        for planes the distance scale of the ray (a quad's size follows it)."""
        sizes = [2 * o.radius for o in objects if o.kind == "sphere"]
        if any(o.kind == "plane" for o in objects):
            sizes.append(max(float(np.max(np.abs(ray.P))), 1.0))
        return max(sizes) if sizes else 1.0

    # ---- tracing ------------------------------------------------------

    @staticmethod
    def exact_shift(objects, ray):
        """(objects, ray) moved so that a lone sphere's centre is the origin,
        when that is exact (P - C representable, as it is for nearby binary32
        numbers): an exact change of coordinates, which keeps trimesh's
        binary64 vertices from snapping to a coarse grid far from the world
        origin.  Otherwise the inputs unchanged."""
        if len(objects) != 1 or objects[0].kind != "sphere":
            return objects, ray
        sphere = objects[0]
        P = [Fraction(p) - Fraction(c) for p, c in zip(ray.P, sphere.center)]
        try:
            shifted = np.array([float(p) for p in P])
        except OverflowError:        # P - C past binary64: no exact shift
            return objects, ray
        if any(Fraction(float(p)) != p for p in P):
            return objects, ray
        return ((type(sphere)((0.0, 0.0, 0.0), sphere.radius),),
                replace(ray, P=shifted))

    def trace(self, objects, ray):
        """(hits [(t along the unit direction, object index)] increasing,
        standins, mesh frame (corner, size, exponent)) for one ray, which
        must already be exact_shift-ed."""
        tris, owner, standins = self.build(objects, ray)
        if len(tris) == 0:
            return [], standins, (ray.P, 0.0, 0)
        # an exact change of units: every feature near unit size
        feature = min([o.radius for o in objects if o.kind == "sphere"] +
                      [st.quad[3] for st in standins if st.kind == "plane"])
        e = math.frexp(feature)[1]
        scaled = np.ldexp(tris, -e)
        P = np.ldexp(ray.P, -e)
        mesh = trimesh.Trimesh(vertices=scaled.reshape(-1, 3),
                               faces=np.arange(3 * len(scaled)).reshape(-1, 3), process=False)
        if self.mode == "embree":
            caster = ray_pyembree.RayMeshIntersector(mesh)
        else:
            caster = ray_triangle.RayMeshIntersector(mesh)
        with np.errstate(all="ignore"):
            locations, _, index_tri = caster.intersects_location(
                P[None, :], ray.d[None, :], multiple_hits=True)
        ts = np.ldexp((np.asarray(locations) - P) @ ray.d, e) if len(locations) else np.zeros(0)
        hits = sorted(zip(ts.tolist(), owner[index_tri].tolist()))
        corner = tris.reshape(-1, 3).min(axis=0)
        size = float(np.linalg.norm(tris.reshape(-1, 3).max(axis=0) - corner))
        return hits, standins, (corner, size, e)

    # ---- error budgets ------------------------------------------------

    def _verdict_errors(self, ray, X, frame):
        """Per-component error deciding hit/miss near the point X."""
        corner = frame[0]
        if self.mode == "embree":
            # the local frame's binary32 rounding of origin and vertices, and
            # Embree's own v - o
            return U32 * (np.abs(ray.P - corner) + 2 * np.abs(X - corner) + np.abs(X - ray.P))
        return 4 * U64 * (np.abs(ray.P) + np.abs(X))

    def sphere_budget(self, ray, sphere, g, standin, frame):
        r, causes = sphere.radius, []
        C = np.asarray(sphere.center, dtype=np.float64)
        F = ray.P + ray.d * g.t_mid
        X = np.abs(F) + r
        l = float(np.linalg.norm(ray.P - C))
        ev = self._verdict_errors(ray, np.abs(F - C) + r + np.abs(C), frame)
        _, along_v = sideways(ev, ray.d)
        lat_v = self._verdict_lateral(ray, C, r, frame[0])
        along_v = BUDGET_SAFETY * (along_v + self.u * (abs(g.t_mid) + r))
        lat = BUDGET_SAFETY * 4 * U64 * (l + r)
        along = BUDGET_SAFETY * 8 * U64 * (float(np.linalg.norm(ray.P)) + float(np.linalg.norm(X)))
        if self.mode == "embree":
            # Embree (binary32) may pick a facet the line misses by up to lat_v;
            # trimesh then crosses that facet's binary64 plane, up to
            # lat_v / cos(incidence) from the facet along it, where the plane
            # has risen by face * that above the sphere.  Near tangency the
            # line may cross the plane anywhere: no bound.
            latn = lat_v / r
            cos_lo = g.h2n - 2 * g.bn * latn - latn * latn - standin.depth * 2
            off = lat_v / math.sqrt(cos_lo) if cos_lo > 0 else math.inf
            ext = standin.face * off + off * off / (2 * r) if math.isfinite(off) else math.inf
            merge = 2 * EMBREE_OFFSET * max(frame[1], 2 * r)
            t_min = 0.0
        else:
            ext = BARYCENTRIC_TOL * standin.face * r
            lat_v = max(lat_v, lat) + ext
            merge = 0.0
            t_min = -math.ldexp(FORWARD_SLACK, frame[2])     # in the scaled units
        if lat_v >= r:
            causes.append("not witnessable at this precision: the sideways error exceeds the radius")
        if standin.depth > 1e-3:
            causes.append("coarse stand-in: the icosphere stops above depth 1e-3 r (finer faces "
                          "would be below the oracle's sideways error or its vertex grid)")
        return outcomes.SphereBudget(
            lat=lat, along=along, r_lo=r * (1 - standin.depth) * (1 - 8 * U64),
            r_hi=r * (1 + 8 * U64) + ext, r_hi_verdict=r * (1 + 8 * U64),
            rel_t=0.0, lat_verdict=lat_v, along_verdict=along_v,
            t_min=t_min, t_must=0.0, merge=merge, drop_cos=PARALLEL + 2 * standin.face, causes=causes)

    def plane_budget(self, ray, plane, g, standin, frame):
        Q, a, b, W = standin.quad
        corners = quad_corners(*standin.quad)
        V = np.max(np.abs(corners), axis=0)
        ev = self._verdict_errors(ray, V, frame)
        n_hat = g.n_hat
        # the quad's own corners, rounded in trimesh's frame, tilt it by
        # their error over its size
        e_vert = self.u * 4 * W if self.mode == "embree" else 4 * U64 * float(np.max(V))
        dn_v = BUDGET_SAFETY * float(np.sum(ev * np.abs(n_hat)))
        dm_v = BUDGET_SAFETY * (float(np.sum(self.u * np.abs(ray.d) * np.abs(n_hat))) + 6 * self.u
                    + e_vert / W)
        dn = BUDGET_SAFETY * 8 * U64 * (float(np.linalg.norm(ray.P)) + float(np.linalg.norm(Q)) + 2 * W)
        dm = BUDGET_SAFETY * 8 * U64 * (1 + float(np.linalg.norm(Q)) / W)
        if self.mode == "numpy":
            dn += BARYCENTRIC_TOL * W
            dn_v, dm_v = max(dn_v, dn), max(dm_v, dm)
        budget = outcomes.PlaneBudget(dn=dn, dm=dm, rel_t=0.0, dn_verdict=dn_v, dm_verdict=dm_v,
                                      t_min=0.0 if self.mode == "embree"
                                      else -math.ldexp(FORWARD_SLACK, frame[2]),
                                      t_must=0.0, t_max=math.inf, drop_cos=PARALLEL)
        budget.may_escape = outcomes.may_escape(ray, g, standin.quad, dn_v, dm_v)
        return budget

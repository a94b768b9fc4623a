"""Mesh stand-ins: planes as quads, spheres as icosphere patches.

A plane becomes a quad (two triangles) only as large as the points it must
contain: where each ray's line crosses it, and the foot of each origin.  A
sphere becomes trimesh's icosphere — the icosahedron, subdivided, every new
vertex pushed out to the sphere — refined level by level, but at each level
only the faces a ray's line can reach are kept: a face lies inside the ball
about its cap's apex m that passes through its corners, so a line farther
than that ball's radius from m cannot hit the face or any of its children.
Keeping only those faces is what a BVH's culling does; the hits are the
ones the whole icosphere at that level would give.  Both stand-ins are
turned by a fixed generic rotation so that axis-aligned rays (common in the
vectors) do not run exactly through a vertex, an edge or the quad's diagonal.
"""
import math

import numpy as np
import trimesh

from .precision import U32, U64

# A fixed rotation (axis and angle chosen once, generic): no symmetry axis of
# the icosahedron or the quad is aligned with a coordinate axis.
_AXIS = np.array([0.3826834323650898, 0.5141217351808087, 0.7675294525735622])
_ANGLE = 0.6180339887498949
_QUAD_ANGLE = 0.4142135623730951


def _rotation(axis, angle):
    axis = axis / np.linalg.norm(axis)
    cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross


ROTATION = _rotation(_AXIS, _ANGLE)


def _icosahedron():
    ico = trimesh.creation.icosahedron()
    v = ico.vertices / np.linalg.norm(ico.vertices, axis=1)[:, None]
    return (v @ ROTATION.T)[ico.faces]            # (20, 3, 3) unit triangles


ICOSAHEDRON = _icosahedron()


def _normalize(v):
    return v / np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]


def _near_lines(tris, origins, directions, margin=0.0):
    """Mask of the faces some line o + s d comes within `margin` of (unit-sphere
    coordinates)."""
    apex = _normalize(tris.sum(axis=1))
    radius = np.max(np.linalg.norm(tris - apex[:, None, :], axis=2), axis=1)
    keep = np.zeros(len(tris), dtype=bool)
    for o, d in zip(origins, directions):
        # |(m - o) x d| is the distance of m from the line; float64 loses
        # about 4 u |o| of it, which the margin returns.
        dist = np.linalg.norm(np.cross(apex - o, d), axis=1)
        slack = 8 * U64 * (np.linalg.norm(o) + 2) + 1e-300
        keep |= dist <= radius * (1 + 1e-9) + slack + margin
    return keep


def _subdivide(tris):
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    ab, bc, ca = _normalize(a + b), _normalize(b + c), _normalize(c + a)
    return np.concatenate([np.stack(t, axis=1) for t in
                           ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])


def inscribed(tris):
    """1 - (distance of the nearest face plane from the centre): the depth of
    the polyhedron below the unit sphere, over the given faces."""
    if len(tris) == 0:
        return 0.0
    n = _normalize(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]))
    return float(1.0 - np.min(np.abs(np.einsum("ij,ij->i", n, tris[:, 0]))))


def sphere_patch(center, radius, origins, directions, depth_goal, max_level,
                 min_face=0.0, margin=0.0):
    """Icosphere faces the lines come within margin (relative) of, refined
    until the polyhedron is within depth_goal (relative) of the sphere, at
    most max_level times, and never to faces smaller than min_face (relative).

    Returns (triangles in world coordinates, level, depth, face size)."""
    C = np.asarray(center, dtype=np.float64)
    o = (np.asarray(origins, dtype=np.float64) - C) / radius
    d = np.asarray(directions, dtype=np.float64)
    tris, level = ICOSAHEDRON, 0
    tris = tris[_near_lines(tris, o, d, margin)]
    face = 1.1071487177940904           # the icosahedron's edge angle
    while level < max_level and len(tris) and inscribed(tris) > depth_goal \
            and face / 2 >= min_face:
        tris = _subdivide(tris)
        tris = tris[_near_lines(tris, o, d, margin)]
        level, face = level + 1, face / 2
    depth = inscribed(tris) if len(tris) else 1 - math.cos(face)
    # normalisation leaves each vertex within a few ulps of the unit sphere
    world = C + radius * tris
    return world, level, depth, face


def quad_frame(n_hat):
    """An orthonormal in-plane frame (a, b), turned by a fixed generic angle."""
    axis = np.eye(3)[int(np.argmin(np.abs(n_hat)))]
    a = _normalize(np.cross(n_hat, axis))
    b = np.cross(n_hat, a)
    c, s = math.cos(_QUAD_ANGLE), math.sin(_QUAD_ANGLE)
    return c * a + s * b, -s * a + c * b


def plane_quad(n_hat, offset, points, floor):
    """(Q, a, b, W): the quad Q + W(+-a +-b) on the plane X.n_hat + offset = 0
    that contains `points` (projected onto the plane) with a margin of at
    least a third of its half-size; W >= floor.  The centre is moved off the
    points' centre so that no ray aimed at the middle meets the diagonal."""
    a, b = quad_frame(n_hat)
    pts = np.asarray(points, dtype=np.float64)
    foot = pts - (pts @ n_hat + offset)[:, None] * n_hat
    ref = foot[0]
    sa, sb = (foot - ref) @ a, (foot - ref) @ b
    ca, cb = (sa.max() + sa.min()) / 2, (sb.max() + sb.min()) / 2
    w = max((sa.max() - sa.min()) / 2, (sb.max() - sb.min()) / 2, floor)
    Q = ref + (ca + 0.29 * w) * a + (cb + 0.17 * w) * b
    Q = Q - (Q @ n_hat + offset) * n_hat          # back onto the plane
    return Q, a, b, 2 * w


def quad_floor(points):
    """The smallest half-size worth building: 2^12 binary32 steps of the
    largest coordinate involved.  A quad no larger than needed also keeps
    Embree's unnormalised binary32 edge products (|e1 x e2|, and t times it)
    inside binary32's range for planes far from the origin."""
    return max(2.0 ** 12 * U32 * float(np.max(np.abs(np.asarray(points)))), 1e-30)


def quad_corners(Q, a, b, W):
    return np.array([Q - W * a - W * b, Q + W * a - W * b, Q - W * a + W * b, Q + W * a + W * b])


def quad_triangles(Q, a, b, W):
    v = quad_corners(Q, a, b, W)
    return np.array([[v[0], v[1], v[3]], [v[0], v[3], v[2]]])

"""The implementations under test of the bulk benchmark and findings, as array kernels.

Each takes a bulk case block's input columns (operations.Layout's names) and returns the
answer columns (kind, count, value0, value1): what `scenery bulk soak --kernel
bench.bulk_kernels:NAME` calls on every worker.  The project's own formulations from
conformance/bulk/kernels — the lab's quadratic and the stable one (spec/05) compiled with
Dr.Jit, and the rounds-once one (spec/15) — at each precision; the stable plane; a scene of
them (the stable sphere and plane, the closest hit, no normal).  A
normalize=True ray's direction is made unit first in the kernel's precision, as the
reference's Ray does.  And two peers, driven as spec/09's "A driver for a renderer" says
(bench/peer_kernels.py): Mitsuba 3's sphere (mitsuba32), Embree through trimesh on the
planes of plane/beam (embree32).
"""
import numpy as np

from conformance.bulk.kernels import jit, jit_rounds_once, plane, vector


def _rays(inputs, dtype):
    P = np.stack([inputs[f"origin{i}"] for i in range(3)], axis=1).astype(dtype)
    D = np.stack([inputs[f"direction{i}"] for i in range(3)], axis=1).astype(dtype)
    unit = inputs["normalize"] == 1
    if unit.any():
        D[unit] = vector.normalize(D[unit], dtype)
    return P, D


def _hits(count, t1, t2):
    return {"kind": np.zeros(len(count), dtype=np.int64), "count": np.asarray(count, np.int64),
            "value0": np.asarray(t1, np.float64), "value1": np.asarray(t2, np.float64)}


def _sphere(formula, dtype):
    def kernel(inputs):
        P, D = _rays(inputs, dtype)
        C = np.stack([inputs[f"center{i}"] for i in range(3)], axis=1).astype(dtype)
        return _hits(*jit.intersections_numpy(formula, P, D, C, inputs["radius"].astype(dtype),
                                              dtype))
    kernel.__name__ = f"{'lab' if formula == 'naive' else formula}{np.dtype(dtype).itemsize * 8}"
    return kernel


stable32, stable64 = _sphere("stable", np.float32), _sphere("stable", np.float64)
lab32, lab64 = _sphere("naive", np.float32), _sphere("naive", np.float64)


def _rounded(precision):
    def kernel(inputs):
        P = np.stack([inputs[f"origin{i}"] for i in range(3)], axis=1)
        D = np.stack([inputs[f"direction{i}"] for i in range(3)], axis=1)
        C = np.stack([inputs[f"center{i}"] for i in range(3)], axis=1)
        return _hits(*jit_rounds_once.solve(P, D, C, inputs["radius"], inputs["normalize"] == 1,
                                            precision)[0])
    kernel.__name__ = f"rounded{precision[-2:]}"
    return kernel


rounded32, rounded64 = _rounded("binary32"), _rounded("binary64")


def _plane(dtype):
    def kernel(inputs):
        P, D = _rays(inputs, dtype)
        N = np.stack([inputs[f"normal{i}"] for i in range(3)], axis=1).astype(dtype)
        t = np.asarray(plane.intersection(P, D, N, inputs["distance"].astype(dtype), dtype),
                       np.float64)
        hit = t != plane.NO_HIT
        return {"kind": np.zeros(len(t), dtype=np.int64), "count": hit.astype(np.int64),
                "value0": t}
    kernel.__name__ = f"plane{np.dtype(dtype).itemsize * 8}"
    return kernel


plane32, plane64 = _plane(np.float32), _plane(np.float64)


def _scene(dtype):
    def kernel(inputs):
        P, D = _rays(inputs, dtype)
        n = len(P)
        index, best = np.full(n, -1, dtype=np.int64), np.full(n, np.inf)
        for j in range(int(inputs["objects"].max(initial=0))):
            kind = inputs[f"object{j}_kind"]
            shape = np.stack([inputs[f"object{j}_shape{i}"] for i in range(4)], axis=1).astype(dtype)
            t = np.full(n, plane.NO_HIT, dtype=np.float64)
            for code, rows in ((0, np.flatnonzero(kind == 0)), (1, np.flatnonzero(kind == 1))):
                if not len(rows):
                    continue
                if code == 0:       # a sphere: its nearer root t >= 0 (t1), if any
                    count, t1, _ = jit.intersections_numpy("stable", P[rows], D[rows],
                                                           shape[rows, :3], shape[rows, 3], dtype)
                    t[rows] = np.where(count > 0, t1, plane.NO_HIT)
                else:
                    t[rows] = plane.intersection(P[rows], D[rows], shape[rows, :3], shape[rows, 3],
                                                 dtype)
            closer = (t >= 0) & (t < best)      # strictly: the first object added wins a tie
            index, best = np.where(closer, j, index), np.where(closer, t, best)
        zero = np.zeros(n)
        return {"kind": np.ones(n, dtype=np.int64), "index": index,
                "t": np.where(index >= 0, best, plane.NO_HIT), "normals": np.zeros(n, dtype=np.int64),
                "normal0": zero, "normal1": zero, "normal2": zero}
    kernel.__name__ = f"scene{np.dtype(dtype).itemsize * 8}"
    return kernel


scene32, scene64 = _scene(np.float32), _scene(np.float64)
"""The closest hit of a scene's spheres (stable, Dr.Jit) and planes (numpy), without a normal."""


def mitsuba32(inputs):
    """Mitsuba 3's llvm_ad_rgb sphere (bench/peer_kernels.py): its own two-root step on Dr.Jit
    arrays, each root it would accept, in order.  Mitsuba is imported on the first call only:
    no other kernel's soak loads it."""
    from bench import peer_kernels
    return peer_kernels.mitsuba_sphere(inputs)


def embree32(inputs):
    """Embree through trimesh on plane/beam (bench/peer_kernels.py): one quad exactly on each
    plane, its rays cast with trimesh's ray_pyembree.  trimesh is imported on the first call."""
    from bench import peer_kernels
    return peer_kernels.embree_plane(inputs)

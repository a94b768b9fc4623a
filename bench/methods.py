"""Every way this project can compute a ray's closest hit on a sphere, behind one interface.

A method prepares a group (bench/cases.py) once — building its scene and
converting the rays to its own arrays, which is not timed — and then `run`s
the closest-hit query, which is timed, and `fetch`es the answer as a numpy
array of t (NaN for a miss).  Vectorized methods take every ray of a group;
per-ray methods (plain Python loops) take at most `sample` of them.

The scene-based oracles here are deliberately minimal and independent of
the project's intersection code: Mitsuba's own analytic sphere, and a
trimesh icosphere traced by Embree (float32) or by trimesh's numpy
ray/triangle test (float64).
"""
import numpy as np

from reference import Ray, Sphere

from conformance.bulk import kernels as batch
from conformance.bulk.kernels import jit, jit_rounds_once, rounds_once


class Method:
    per_ray_spheres = True   # can take a different sphere for every ray in one call
    takes_normalize = False  # takes each ray's direction as given and its normalize flag
    name = ""            # short id, used in tables and figures
    engine = ""          # what computes it
    formula = ""         # "stable", "lab", or what the oracle does
    precision = ""       # "binary32" or "binary64"
    sample = None        # at most this many rays per group (None: all)
    vectorized = True

    def prepare(self, group):
        raise NotImplementedError

    def run(self, state):
        raise NotImplementedError

    def fetch(self, state, result):
        return result

    def rays(self, group):
        """The rays of the group this method evaluates: all, or the first `sample`."""
        n = len(group.P) if self.sample is None else min(self.sample, len(group.P))
        return group.P[:n], group.D[:n]


def _closest(count, t1):
    return np.where(count > 0, np.asarray(t1, dtype=np.float64), np.nan)


class Reference(Method):
    engine, precision, sample, vectorized = "reference (plain Python)", "binary64", 2000, False

    def __init__(self, formula):
        self.formula = formula
        self.name = f"reference-{formula}"

    def prepare(self, group):
        P, D = self.rays(group)
        n = len(P)
        C = np.broadcast_to(group.center, (n, 3)).tolist()
        r = np.broadcast_to(group.radius, (n,)).tolist()
        rays = [Ray(p, d, normalize=False) for p, d in zip(P.tolist(), D.tolist())]
        name = "intersections" if self.formula == "stable" else "intersections_naive"
        if np.ndim(group.radius) == 0:          # one sphere: one object, as a scene holds it
            sphere = Sphere(C[0], r[0]) if n else None
            return [(getattr(sphere, name), ray) for ray in rays]
        return [(getattr(Sphere(c, rr), name), ray) for c, rr, ray in zip(C, r, rays)]

    def run(self, state):
        return [method(ray) for method, ray in state]

    def fetch(self, state, result):
        count, t1 = np.array([o[0] for o in result]), np.array([o[1] for o in result])
        return _closest(count, t1)


class BatchMethod(Method):
    """A batch evaluator of one formula at one precision, named prefix-formula-32|64."""
    prefix = None

    def __init__(self, formula, precision):
        self.formula, self.precision = formula, precision
        self.dtype = np.float32 if precision == "binary32" else np.float64
        self.name = f"{self.prefix}-{formula}-{precision[-2:]}"


class Numpy(BatchMethod):
    engine = "numpy (conformance.bulk.kernels.sphere)"
    prefix = "numpy"

    def __init__(self, formula, precision):
        super().__init__(formula, precision)
        self.evaluate = (batch.intersections_stable if formula == "stable"
                         else batch.intersections_naive)

    def prepare(self, group):
        P, D = self.rays(group)
        return (P.astype(self.dtype), D.astype(self.dtype),
                np.asarray(group.center, self.dtype), np.asarray(group.radius, self.dtype))

    def run(self, state):
        return self.evaluate(*state, self.dtype)

    def fetch(self, state, result):
        return _closest(result[0], result[1])


class Jit(BatchMethod):
    engine = "Dr.Jit LLVM (conformance.bulk.kernels.jit)"
    prefix = "jit"

    def __init__(self, formula, precision):
        super().__init__(formula, precision)
        self.kernel = formula

    def prepare(self, group):
        P, D = self.rays(group)
        return jit.to_jit(P, D, group.center, group.radius, self.dtype)

    def run(self, state):
        import drjit as dr
        result = jit.intersections(self.kernel, *state, self.dtype)
        dr.sync_thread()
        return result

    def fetch(self, state, result):
        return _closest(np.array(result[0]), np.array(result[1]))


BEFORE = "08268bc"
"""The commit whose stable binary32 kernel today's must be as fast as (issue 21)."""


def kernel_at(commit, path="batch/jit.py"):
    """The module `path` as it was at `commit` (git show), loaded beside today's
    kernels, its relative imports resolving to today's conformance.bulk.kernels."""
    import importlib.util
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    text = subprocess.run(["git", "show", f"{commit}:{path}"], cwd=root, check=True,
                          capture_output=True, text=True).stdout
    build = root / "build" / "bench"
    build.mkdir(parents=True, exist_ok=True)
    file = build / f"jit_{commit}.py"
    file.write_text(text)
    name = f"conformance.bulk.kernels.jit_{commit}"
    spec = importlib.util.spec_from_file_location(name, file)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


class JitBefore(Jit):
    """The stable kernel as it was at an earlier commit (BEFORE: no flush guard, its
    rare rays recomputed in Dr.Jit), timed beside today's in the same process."""

    def __init__(self, commit=BEFORE, precision="binary32"):
        super().__init__("stable", precision)
        self.commit = commit
        self.name = f"jit-stable-{precision[-2:]}-{commit}"
        self.module = None

    def prepare(self, group):
        if self.module is None:
            self.module = kernel_at(self.commit)
        P, D = self.rays(group)
        return self.module.to_jit(P, D, group.center, group.radius, self.dtype)

    def run(self, state):
        import drjit as dr
        result = self.module.intersections("stable", *state, self.dtype)
        dr.sync_thread()
        return result


class JitRounded(Method):
    """The rounds-once kernels (spec/15): every answer the exact root rounded once
    to the precision, the few lanes the compiled rung cannot settle answered by
    the numpy evaluator (conformance.bulk.kernels.rounds_once) and its exact rung."""
    engine, formula = "Dr.Jit LLVM (conformance.bulk.kernels.jit_rounds_once)", "rounds-once"
    takes_normalize = True

    def __init__(self, precision):
        self.precision = precision
        self.name = f"jit-rounded-{precision[-2:]}"

    def prepare(self, group):
        P, D = self.rays(group)
        normalize = group.normalize[:len(P)] if group.normalize is not None else False
        return jit_rounds_once.to_jit(P, D, group.center, group.radius, normalize, self.precision)

    def run(self, state):
        import drjit as dr
        result, (index, _) = jit_rounds_once.intersections(self.precision, *state)
        dr.sync_thread()
        self.fallbacks = len(index)          # the lanes numpy answered, last run
        return result

    def fetch(self, state, result):
        return _closest(np.array(result[0]), np.array(result[1]))


class NumpyRounded(Method):
    """conformance.bulk.kernels.rounds_once, the numpy rounds-once evaluator (spec/15)."""
    engine, formula = "numpy (conformance.bulk.kernels.rounds_once)", "rounds-once"
    takes_normalize = True

    def __init__(self, precision):
        self.precision = precision
        self.name = f"numpy-rounded-{precision[-2:]}"

    def prepare(self, group):
        P, D = self.rays(group)
        normalize = group.normalize[:len(P)] if group.normalize is not None else False
        dtype = np.float32 if self.precision == "binary32" else np.float64
        return (P.astype(dtype), D.astype(dtype), np.asarray(group.center, dtype),
                np.asarray(group.radius, dtype), normalize)

    def run(self, state):
        return rounds_once.solve(*state, self.precision)[0]

    def fetch(self, state, result):
        return _closest(result[0], result[1])


class Stream(Method):
    """Not an evaluator: the memory-bound ceiling.  A Dr.Jit kernel that reads
    each ray's inputs (P and D, at the precision's width) and writes one number
    per ray — the least memory traffic any evaluator here has — so its rate is
    the throughput no kernel bound by memory can pass.  (The evaluators also
    write t2, a count and a byte marking rare rays.)"""
    engine, formula = "Dr.Jit LLVM (memory only)", "reads P, D; writes one number"

    def __init__(self, precision):
        self.precision = precision
        self.dtype = np.float32 if precision == "binary32" else np.float64
        self.name = f"stream-{precision[-2:]}"
        self.bytes_per_ray = 7 * np.dtype(self.dtype).itemsize

    def prepare(self, group):
        P, D = self.rays(group)
        return jit.to_jit(P, D, group.center, group.radius, self.dtype)[:2]

    def run(self, state):
        import drjit as dr
        P, D = state
        out = ((P[0] + P[1]) + (P[2] + D[0])) + (D[1] + D[2])
        dr.eval(out)
        dr.sync_thread()
        return out


def load_mitsuba(variant):
    """The mitsuba module, set to `variant`, logging errors only."""
    import mitsuba as mi
    mi.set_variant(variant)
    # a far sphere's float32 to_world is not exactly uniform: Mitsuba warns, harmlessly
    mi.set_log_level(mi.LogLevel.Error)
    return mi


def _mitsuba_scene(mi, group):
    return mi.load_dict({"type": "scene",
                         "sphere": {"type": "sphere", "center": group.center.tolist(),
                                    "radius": group.radius}})


class MitsubaScalar(Method):
    per_ray_spheres = False
    name, engine, formula = "mitsuba-scalar", "Mitsuba 3 scalar_rgb", "Mitsuba's sphere"
    precision, sample, vectorized = "binary32", 2000, False

    def prepare(self, group):
        mi = load_mitsuba("scalar_rgb")
        P, D = self.rays(group)
        rays = [mi.Ray3f(mi.Point3f(*p), mi.Vector3f(*d)) for p, d in zip(P.tolist(), D.tolist())]
        return _mitsuba_scene(mi, group), rays

    def run(self, state):
        # No set_variant here: switching variants between runs makes Mitsuba's
        # llvm_ad_rgb re-trace its kernels (16 M rays/s instead of 300 M).
        scene, rays = state
        return [scene.ray_intersect(ray).t for ray in rays]

    def fetch(self, state, result):
        t = np.array(result, dtype=np.float64)
        return np.where(np.isfinite(t), t, np.nan)


class MitsubaLLVM(Method):
    per_ray_spheres = False
    name, engine, formula = "mitsuba-llvm", "Mitsuba 3 llvm_ad_rgb", "Mitsuba's sphere"
    precision = "binary32"

    def prepare(self, group):
        mi = load_mitsuba("llvm_ad_rgb")
        P, D = self.rays(group)
        def cols(v):
            return [mi.Float(np.ascontiguousarray(v[:, i], dtype=np.float32)) for i in range(3)]
        ray = mi.Ray3f(mi.Point3f(*cols(P)), mi.Vector3f(*cols(D)))
        return _mitsuba_scene(mi, group), ray

    def run(self, state):
        import drjit as dr
        scene, ray = state
        # Only t is evaluated: the rest of the SurfaceInteraction is dead code
        # to Dr.Jit, so Mitsuba is timed on the same work as the evaluators.
        t = scene.ray_intersect(ray).t
        dr.eval(t)
        dr.sync_thread()
        return t

    def fetch(self, state, result):
        t = np.array(result, dtype=np.float64)
        return np.where(np.isfinite(t), t, np.nan)


MESH_SUBDIVISIONS = 5
"""The icosphere of the mesh methods: 20,480 triangles, a mesh a renderer might use."""


def icosphere(group, subdivisions):
    import warnings

    import trimesh
    with warnings.catch_warnings():
        # a conformance case's sphere of radius 1e-40 or 1e38 makes trimesh divide
        # by zero or overflow: the mesh is then whatever it is, and graded as such
        warnings.simplefilter("ignore", RuntimeWarning)
        mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=group.radius)
        mesh.apply_translation(group.center)
    return mesh


class Embree(Method):
    per_ray_spheres = False
    engine, formula, precision = "trimesh + Embree (embreex)", "icosphere mesh", "binary32"

    def __init__(self, subdivisions=MESH_SUBDIVISIONS):
        self.subdivisions = subdivisions
        self.name = "embree"

    def prepare(self, group):
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh
        mesh = icosphere(group, self.subdivisions)
        scene = rtcore_scene.EmbreeScene()
        # A sphere reaching past binary32's range (the range-binary32 family) has
        # vertices Embree's float32 cannot hold: they become inf, and Embree's
        # answer (a miss) is graded as it is.
        with np.errstate(over="ignore"):
            vertices = mesh.vertices.astype(np.float32)
        TriangleMesh(scene=scene, vertices=vertices, indices=mesh.faces.astype(np.int32))
        P, D = self.rays(group)
        return scene, P.astype(np.float32), D.astype(np.float32)

    def run(self, state):
        scene, P, D = state
        return scene.run(P, D, output=1)

    def fetch(self, state, result):
        t = result["tfar"].astype(np.float64)
        return np.where(result["geomID"] >= 0, t, np.nan)


class TrimeshNumpy(Method):
    per_ray_spheres = False
    engine, formula, precision = "trimesh ray_triangle (numpy)", "icosphere mesh", "binary64"
    sample, vectorized = 300, False

    def __init__(self, subdivisions=MESH_SUBDIVISIONS):
        self.subdivisions = subdivisions
        self.name = "trimesh-numpy"

    def prepare(self, group):
        from trimesh.ray.ray_triangle import RayMeshIntersector
        P, D = self.rays(group)
        return RayMeshIntersector(icosphere(group, self.subdivisions)), P, D

    def run(self, state):
        import warnings
        intersector, P, D = state
        with warnings.catch_warnings():       # huge or tiny conformance spheres
            warnings.simplefilter("ignore", RuntimeWarning)
            return intersector.intersects_location(P, D, multiple_hits=False)

    def fetch(self, state, result):
        _, P, D = state
        locations, index_ray, _ = result
        t = np.full(len(P), np.nan)
        if len(index_ray) == 0:
            return t
        locations = np.asarray(locations).reshape(-1, 3)
        # t from the hit point: |X - P| / |D|, one more binary64 rounding or two
        t[index_ray] = (np.linalg.norm(locations - P[index_ray], axis=1)
                        / np.linalg.norm(D[index_ray], axis=1))
        return t


def all_methods(subdivisions=MESH_SUBDIVISIONS):
    """Every method, the mesh ones over icospheres of `subdivisions`."""
    methods = [Reference("stable"), Reference("lab")]
    for precision in ("binary32", "binary64"):
        for formula in ("stable", "lab"):
            methods.append(Numpy("naive" if formula == "lab" else "stable", precision))
            methods.append(Jit("naive" if formula == "lab" else "stable", precision))
    for precision in ("binary32", "binary64"):
        methods += [NumpyRounded(precision), JitRounded(precision)]
    methods += [MitsubaScalar(), MitsubaLLVM(), Embree(subdivisions),
                TrimeshNumpy(subdivisions)]
    for m in methods:                      # one name for the lab's formula everywhere
        m.formula = {"naive": "lab"}.get(m.formula, m.formula)
        m.name = m.name.replace("naive", "lab")
    return methods

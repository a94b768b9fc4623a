"""The report's experiments beyond the main table.

    python -m bench.sweeps [--quick]

* distance: error against the distance of a unit sphere, 10^0 ... 10^15
  (Ray Tracing Gems ch. 7, measured against exact roots);
* picture: a far sphere through a grid of rays, each pixel's error in ulps;
* growth: closest-hit throughput against the number of spheres in a scene
  (1 ... 1000), and the generator's time against the number of cases
  (bench.generator.growth).

Writes build/bench/sweeps.json (and picture.npz) for `make report`.
"""
import argparse
import json
import os
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from conformance.files import write_atomically

from . import cases, generator, measure
from .methods import Embree, Jit, MitsubaLLVM, Numpy

OUT = Path("build/bench")
EVALUATORS = [("stable", "binary32"), ("lab", "binary32"), ("stable", "binary64"),
              ("lab", "binary64")]


def evaluators():
    return [Numpy("naive" if f == "lab" else f, p) for f, p in EVALUATORS]


def _label(m):
    return f"{'lab' if m.formula == 'naive' else m.formula} {m.precision}"


def distance_sweep(rays_per_distance, exponents):
    """Per method and distance: median and max ulps, and the share of wrong verdicts."""
    rng = np.random.default_rng(11)
    groups = cases.far_sphere(rng, rays_per_distance, exponents)
    methods = evaluators() + [MitsubaLLVM(), Embree()]
    out = {"distance": [float(10.0 ** k) for k in exponents], "methods": {}}
    truth = [measure.expected(g) for g in tqdm(groups, desc="exact roots", leave=False)]
    for m in tqdm(methods, desc="distance sweep", leave=False):
        rows = []
        for g, (t, kappa) in zip(groups, truth):
            state = m.prepare(g)
            t_hat = m.fetch(state, m.run(state))
            both = ~np.isnan(t) & ~np.isnan(t_hat)
            e = measure.ulps(t_hat[both], t[both], m.precision)
            rows.append({"median_ulps": float(np.median(e)) if len(e) else None,
                         "max_ulps": float(e.max()) if len(e) else None,
                         "wrong_verdict": float((np.isnan(t) != np.isnan(t_hat)).mean())})
        name = _label(m) if isinstance(m, Numpy) else m.name
        out["methods"][name] = rows
    return out


def picture(size, distance):
    """A unit sphere `distance` away on the z axis, seen from the origin through a
    size x size grid spanning 1.2 radii: each pixel's error in ulps (NaN: the exact
    ray misses; inf: the method's verdict is wrong)."""
    C = np.array([0.0, 0.0, distance])
    s = np.linspace(-1.2, 1.2, size)
    X, Y = np.meshgrid(s, s[::-1])
    target = np.stack([X.ravel(), Y.ravel(), np.full(X.size, distance)], axis=1)
    D = target / np.linalg.norm(target, axis=1, keepdims=True)
    g = cases.group(C, 1.0, np.zeros_like(D), D, f"1e{np.log10(distance):g}")
    t, _ = measure.expected(g)
    images = {}
    for m in evaluators():
        state = m.prepare(g)
        t_hat = m.fetch(state, m.run(state))
        e = np.full(len(t), np.nan)
        both = ~np.isnan(t) & ~np.isnan(t_hat)
        e[both] = measure.ulps(t_hat[both], t[both], m.precision)
        e[np.isnan(t) != np.isnan(t_hat)] = np.inf
        images[_label(m)] = e.reshape(size, size)
    return images


def sphere_cloud(n, rng):
    """n spheres in a 100-wide box (binary32 numbers), radii 0.5 ... 2."""
    C = cases.f32(rng.uniform(-50, 50, (n, 3)))
    r = cases.f32(rng.uniform(0.5, 2, n))
    return C, r


def cloud_rays(n, rng):
    P = cases.f32(cases.unit(rng, n) * 120)
    D = cases.f32(rng.uniform(-40, 40, (n, 3)) - P)
    D = cases.f32(D / np.linalg.norm(D, axis=1, keepdims=True))
    return P, D


def closest_loop(method, P, D, C, r):
    """Closest hit over spheres one at a time, first-added winning ties (decision 6)."""
    best = np.full(len(P), np.inf)
    for c, rr in zip(C, r):
        state = method.prepare(cases.Group(c, float(rr), P, D))
        t = method.fetch(state, method.run(state))
        closer = t < best                      # NaN (a miss) is never closer
        best[closer] = t[closer]
    return best


class JitCloud:
    """batch.jit's stable binary32 kernel over a scene of n spheres, one kernel per
    sphere, the running closest hit kept on the Dr.Jit side."""
    name = "jit-stable-32"

    def __init__(self, P, D, C, r):
        import drjit as dr
        from conformance.bulk.kernels import jit
        self.dr, self.jit = dr, jit
        self.T = jit.types(np.float32)
        self.rays = jit.to_jit(P, D, C[0], r[0], np.float32)[:2]
        self.spheres = [jit.to_jit(P[:1], D[:1], c, rr, np.float32)[2:] for c, rr in zip(C, r)]

    def run(self):
        dr, jit, T = self.dr, self.jit, self.T
        best = dr.full(T.Float, np.inf, dr.width(self.rays[0][0]))
        for C, r in self.spheres:
            count, t1, _ = jit.intersections("stable", *self.rays, C, r, np.float32)
            best = dr.select((count > 0) & (t1 < best), t1, best)
            dr.eval(best)
        dr.sync_thread()
        return best


def object_growth(counts, n_rays, rounds):
    """Closest-hit rays/s against the number of spheres, per method."""
    import drjit as dr
    from .methods import icosphere, load_mitsuba
    rng = np.random.default_rng(5)
    P, D = cloud_rays(n_rays, rng)
    out = {"objects": list(counts), "rays": n_rays, "methods": {}}
    for n in tqdm(counts, desc="objects", leave=False):
        C, r = sphere_cloud(n, np.random.default_rng(n))
        runs = {}
        jc = JitCloud(P, D, C, r)
        runs["jit-stable-32 (one kernel per sphere)"] = (jc.run, n_rays)
        few = max(256, n_rays // 64)
        npm = Numpy("stable", "binary32")
        runs["numpy-stable-32 (loop over spheres)"] = (
            lambda: closest_loop(npm, P[:few], D[:few], C, r), few)
        mi = load_mitsuba("llvm_ad_rgb")
        scene = mi.load_dict({"type": "scene", **{
            f"s{i}": {"type": "sphere", "center": c.tolist(), "radius": float(rr)}
            for i, (c, rr) in enumerate(zip(C, r))}})
        ray = mi.Ray3f(mi.Point3f(*[mi.Float(np.float32(P[:, i])) for i in range(3)]),
                       mi.Vector3f(*[mi.Float(np.float32(D[:, i])) for i in range(3)]))

        def mitsuba():
            t = scene.ray_intersect(ray).t
            dr.eval(t)
            dr.sync_thread()
        runs["mitsuba-llvm (its BVH)"] = (mitsuba, n_rays)
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh
        escene = rtcore_scene.EmbreeScene()
        meshes = [icosphere(cases.Group(c, float(rr), P[:0], D[:0]), 2) for c, rr in zip(C, r)]
        vertices = np.concatenate([m.vertices for m in meshes]).astype(np.float32)
        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        faces = np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]).astype(np.int32)
        TriangleMesh(scene=escene, vertices=vertices, indices=faces)
        P32, D32 = P.astype(np.float32), D.astype(np.float32)
        runs["embree (icospheres, 320 triangles each)"] = (
            lambda: escene.run(P32, D32, output=1), n_rays)
        for name, (run, rays) in runs.items():
            run()
            seconds = []
            for _ in range(rounds):
                start = time.perf_counter()
                run()
                seconds.append(time.perf_counter() - start)
            out["methods"].setdefault(name, []).append(rays / float(np.median(seconds)))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.sweeps", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    parser.add_argument("--out", type=Path, default=OUT, help=f"directory (default {OUT})")
    args = parser.parse_args(argv)
    q = args.quick
    result = {
        "distance": distance_sweep(20 if q else 300,
                                   [0, 5, 10, 15] if q else [k / 2 for k in range(31)]),
        "growth": object_growth([1, 3] if q else [1, 3, 10, 30, 100, 300, 1000],
                                2 ** 10 if q else 2 ** 17, 1 if q else 3),
        "generation": generator.growth([3, 10] if q else [10, 30, 100, 300, 1000, 3000]),
    }
    result["picture_distance"] = 2e3
    images = picture(16 if q else 160, result["picture_distance"])
    args.out.mkdir(parents=True, exist_ok=True)
    write_atomically(args.out / "sweeps.json", json.dumps(result, indent=1))
    np.savez_compressed(args.out / "picture.tmp.npz", **images)
    os.replace(args.out / "picture.tmp.npz", args.out / "picture.npz")
    print(f"wrote {args.out / 'sweeps.json'} and {args.out / 'picture.npz'}")
    return result, images


if __name__ == "__main__":
    main()

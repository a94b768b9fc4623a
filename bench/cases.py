"""The benchmark's rays: named families, each a list of groups sharing one sphere.

A group is one sphere (C, r) and the rays (P, D) aimed at it, so that the
scene-based methods (Mitsuba, Embree, trimesh) build one scene per group.
Every number is a binary32 number (generated in binary64, then rounded), so
binary32 and binary64 methods see the very same inputs, and the exact
expected values (bench/exact.py) are those of these inputs.  Directions are
unit up to binary32 rounding and are passed as they are (normalize=False):
the measurement is of the intersection, not of the normalization.
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class Group:
    center: np.ndarray      # (3,) float64 holding a binary32 number
    radius: float
    P: np.ndarray           # (n, 3)
    D: np.ndarray           # (n, 3)
    label: str = ""
    normalize: np.ndarray = None   # (n,) bools for the methods that take them (None: all False)


def f32(x):
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def unit(rng, n):
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def aimed(rng, C, r, P, spread):
    """Unit directions from P at points of the sphere's disc within spread * r of C."""
    n = len(P)
    ax = C - P
    ax /= np.linalg.norm(ax, axis=1, keepdims=True)
    side = np.cross(ax, unit(rng, n))
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    target = C + side * (r * spread * np.sqrt(rng.random(n)))[:, None]
    D = target - P
    return D / np.linalg.norm(D, axis=1, keepdims=True)


def group(C, r, P, D, label=""):
    return Group(f32(C), float(np.float32(r)), f32(P), f32(D), label)


def well_conditioned(rng, n):
    """Unit sphere at the origin; origins 2 ... 10 away; impact parameter < 0.7."""
    C = np.zeros(3)
    P = unit(rng, n) * rng.uniform(2, 10, (n, 1))
    return [group(C, 1.0, P, aimed(rng, C, 1.0, P, 0.7), "unit sphere")]


def far_sphere(rng, n, exponents=range(0, 16)):
    """A unit sphere 10^k away along a coordinate axis (k = 0 ... 15), rays from
    near the world origin across its silhouette: aimed within 1.3 r of the
    center, so that 4 in 10 miss (Ray Tracing Gems ch. 7).  On an axis, because
    a binary32 direction in general position resolves only 6e-8 radians: a unit
    sphere past 1e8 would be hit by no rounded ray, and missed by all."""
    groups = []
    for k in exponents:
        axis = rng.integers(3)
        C = np.zeros(3)
        C[axis] = rng.choice([-1, 1]) * max(10.0 ** k, 2.0)
        P = rng.uniform(-0.5, 0.5, (n, 3))
        groups.append(group(C, 1.0, P, aimed(rng, C, 1.0, P, 1.3), f"1e{k:g}"))
    return groups


def tiny_sphere(rng, n, exponents=range(1, 13)):
    """A sphere of radius 10^-k one unit away."""
    groups = []
    for k in exponents:
        r = 10.0 ** -k
        C = unit(rng, 1)[0]
        P = rng.uniform(-1, 1, (n, 3)) * r
        groups.append(group(C, r, P, aimed(rng, C, r, P, 0.7), f"r=1e-{k}"))
    return groups


def grazing(rng, n):
    """Impact parameter r (1 - 10^-k), k = 2 ... 7: near-tangent, ill-conditioned."""
    C = np.array([3.0, -2.0, 5.0])
    D = unit(rng, n)
    side = np.cross(D, unit(rng, n))
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    b = 1 - 10.0 ** -rng.uniform(2, 7, n)
    P = C + side * b[:, None] - D * rng.uniform(2, 20, (n, 1))
    return [group(C, 1.0, P, D, "grazing")]


def origin_on_surface(rng, n):
    """Shadow-ray origins: a point of the surface (rounded), directions leaving or crossing."""
    C = np.array([10.0, 20.0, -30.0])
    u = unit(rng, n)
    P = C + 4.0 * u
    D = u + rng.standard_normal((n, 3))
    D /= np.linalg.norm(D, axis=1, keepdims=True)
    return [group(C, 4.0, P, D, "on surface")]


def long_direction(rng, n, scale=2.0 ** 66):
    """normalize=False with |D| = 2^66: D.D overflows binary32."""
    [g] = well_conditioned(rng, n)
    return [Group(g.center, g.radius, g.P, g.D * scale, "|D| = 2^66")]


def short_direction(rng, n, scale=2.0 ** -66):
    """normalize=False with |D| = 2^-66: D.D underflows binary32."""
    [g] = well_conditioned(rng, n)
    return [Group(g.center, g.radius, g.P, g.D * scale, "|D| = 2^-66")]


FAMILIES = {
    "well-conditioned": well_conditioned,
    "far-sphere": far_sphere,
    "tiny-sphere": tiny_sphere,
    "grazing": grazing,
    "origin-on-surface": origin_on_surface,
    "long-direction": long_direction,
    "short-direction": short_direction,
}


def family(name, n, seed=2026):
    """The groups of family `name` with about n rays in all (deterministic)."""
    rng = np.random.default_rng([seed, list(FAMILIES).index(name)])
    make = FAMILIES[name]
    groups = make(rng, 1)
    per = max(1, n // len(groups))
    rng = np.random.default_rng([seed, list(FAMILIES).index(name)])
    return make(rng, per)

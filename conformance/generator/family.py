"""Named families of cases, and the helpers their inputs are drawn with.

A family is a generator function registered, in its operation's module
(sphere.py, plane.py, ...), with its name and its one-line description; it
yields `Spec`s (inputs plus a comment and any extra flags).
Every family draws its random numbers from its own seeded generator
(`rng(name)`), so adding or changing one family never moves another's cases.
Inputs are rounded to binary32 unless the family needs binary64 range.
"""
import math
import random
from dataclasses import dataclass

from ..precision import to_binary32


@dataclass
class Spec:
    comment: str
    inputs: dict
    flags: tuple = ()


@dataclass
class Family:
    name: str
    description: str
    build: object          # () -> iterable of Spec


def registrar(families):
    """The decorator `family(name, description)` that registers a build in `families`.

    Each operation's module keeps its own {name: Family}; registration order
    is generation order, so the ids stay stable.
    """
    def family(name, description):
        def register(build):
            families[name] = Family(name, description, build)
            return build
        return register
    return family


def rng(name):
    """The family's own generator; str seeds hash with SHA-512, the same everywhere."""
    return random.Random(f"scenery/{name}")


def f32(x):
    return to_binary32(float(x))


def v32(v):
    return tuple(f32(x) for x in v)


def unit(rand):
    """A uniformly random unit vector (binary64)."""
    while True:
        v = [rand.gauss(0.0, 1.0) for _ in range(3)]
        n = math.hypot(*v)
        if n > 1e-3:
            return tuple(x / n for x in v)


def perpendicular(u, rand):
    """A random unit vector perpendicular to the unit vector u."""
    while True:
        w = unit(rand)
        d = sum(a * b for a, b in zip(u, w))
        p = tuple(w[i] - d * u[i] for i in range(3))
        n = math.hypot(*p)
        if n > 1e-3:
            return tuple(x / n for x in p)


def add(a, b, s=1.0):
    return tuple(a[i] + s * b[i] for i in range(3))


def scale(a, s):
    return tuple(x * s for x in a)

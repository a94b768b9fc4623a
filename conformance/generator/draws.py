"""`draw`: one random sphere case's inputs, mixing the shapes of the committed families.

The benchmark's draw: the generator's benchmark (bench/generator.py,
bench/instructions.py) measures its timings on these cases — random cases,
far spheres (1e0 ... 1e15), both far from the world origin, grazing and
just-missing rays — and tests/test_sphere_fast.py compares the one-pass
sphere with the part-by-part one on them.  Not the soak (the runner's
`python -m conformance run --soak N`, which streams fresh cases of every
family with a draw, conformance/generator/fresh.py), nor the families' own
draws (family.Draw).
"""
import math

from .family import add, f32, perpendicular, scale, unit, v32


def draw(rand):
    """(kind, P, D, C, r, normalize) for one random case."""
    kind = rand.choice(("random", "far-sphere", "far-from-origin", "grazing"))
    r = f32(10 ** rand.uniform(-1, 1))
    if kind == "random":
        P = v32(rand.uniform(-10, 10) for _ in range(3))
        C = v32(rand.uniform(-10, 10) for _ in range(3))
    elif kind == "far-sphere":
        P = (0.0, 0.0, 0.0)
        C = v32(scale(unit(rand), 10 ** rand.uniform(0, 15)))
    else:
        O = scale(unit(rand), 10 ** rand.uniform(1, 15)) if kind == "far-from-origin" \
            else (0.0, 0.0, 0.0)
        C = v32(add(O, scale(unit(rand), 5)))
        P = v32(add(C, scale(unit(rand), rand.uniform(3, 20) * r)))
    u = tuple(C[i] - P[i] for i in range(3))
    n = math.hypot(*u) or 1.0
    u = tuple(x / n for x in u)
    side = perpendicular(u, rand)
    h = r * (1 + rand.choice((-1, 1)) * 10 ** -rand.uniform(1, 7)) if kind == "grazing" \
        else 1.25 * r * rand.random()
    D = v32(add(add(C, scale(side, h)), P, -1.0))
    if D == (0.0, 0.0, 0.0):
        D = (1.0, 0.0, 0.0)
    return kind, P, D, C, r, rand.random() < 0.5

"""Soak testing: stream N random sphere cases, exact, and check the reference on each.

Nothing is written: each case is generated, graded and dropped, so N can be
millions.  The draws mix the shapes of the committed families — random
cases, far spheres (1e0 ... 1e15), both far from the world origin, grazing
and just-missing rays — from one seeded generator (--seed), so a failure is
reproducible from its serial number.
"""
import math
import random
import sys

from tqdm import tqdm

from reference import Ray, Sphere

from ..operations import hits_answer
from ..suite import ACCEPTABLE, FAIL, PASS, Case, grade
from .family import add, f32, perpendicular, scale, unit, v32
from .sphere import sphere_case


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


def soak(n, seed=0, progress=True, out=sys.stdout):
    """Check the reference against n fresh exact cases; 0 if it passed them all."""
    rand = random.Random(f"scenery/soak/{seed}")
    failures = []
    tally = {PASS: 0, ACCEPTABLE: 0, FAIL: 0}
    for serial in tqdm(range(n), desc="soak", unit="case", disable=not progress, file=sys.stderr):
        kind, P, D, C, r, normalize = draw(rand)
        case = Case.from_document({"id": f"soak/{kind}/{serial}",
                                   **sphere_case(kind, "", P, D, normalize, C, r)}, "sphere")
        count, t1, t2 = Sphere(C, r).intersections(Ray(P, D, normalize))
        verdict, _ = grade(hits_answer(count, [t1, t2]), case.results["binary64"], case)
        tally[verdict] += 1
        if verdict == FAIL:
            failures.append((serial, kind, P, D, C, r, normalize, (count, t1, t2), case.expected))
    print(f"soak: {n} cases (seed {seed}): {tally[PASS]} pass, {tally[ACCEPTABLE]} "
          f"acceptable, {tally[FAIL]} fail", file=out)
    for f in failures[:10]:
        print("  fail:", *f, file=out)
    return 1 if failures else 0

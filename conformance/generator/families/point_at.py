"""The point_at families: Ray(P, D, normalize).point_at(t)."""
from . import Spec, f32, family, rng, scale, unit, v32


def case(comment, P, D, t, normalize=True):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "t": t})


@family("point_at", "lab-examples", "the lab's hit points (1,0,0) and (3,0,0)")
def lab_examples():
    yield case("the lab's first hit", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 1.0)
    yield case("the lab's second hit", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 3.0)
    yield case("t = 0 is the origin", (1.0, 2.0, 3.0), (0.0, 1.0, 0.0), 0.0)
    yield case("a direction of length 2, normalized", (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), 3.0)
    yield case("a direction of length 2, not normalized", (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), 3.0,
               False)


@family("point_at", "random", "P in [-10, 10]^3, D uniform times 10^[-2, 2], t log-uniform "
        "in [1e-3, 1e3], normalize 50/50")
def random_cases():
    rand = rng("point_at/random")
    for i in range(800):
        P = v32(rand.uniform(-10, 10) for _ in range(3))
        D = v32(scale(unit(rand), 10 ** rand.uniform(-2, 2)))
        t = f32(10 ** rand.uniform(-3, 3))
        yield case(f"random case {i}", P, D, t, rand.random() < 0.5)


@family("point_at", "far", "origin 1e5 ... 1e30 from the world origin, t from 1e-3 to 1e30")
def far():
    rand = rng("point_at/far")
    for k in range(5, 31, 5):
        for j in range(10):
            P = v32(scale(unit(rand), 10.0 ** k))
            t = f32(10 ** rand.uniform(-3, k))
            yield case(f"origin 1e{k} away", P, v32(unit(rand)), t, j % 2 == 0)

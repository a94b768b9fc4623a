"""The plane families: Plane(d, N).intersection(Ray(P, D, normalize)), X.N + d = 0."""

from . import Spec, add, f32, family, rng, scale, unit, v32


def case(comment, P, D, N, d, normalize=True, flags=()):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "N": N, "d": d}, tuple(flags))


@family("plane", "lab-examples", "the floor y = 0 hit from above, missed from below, and "
        "the lab's 'D.N = 0 is no intersection'")
def lab_examples():
    N = (0.0, 1.0, 0.0)
    yield case("straight down onto the floor y = 0", (0.0, 2.0, 0.0), (0.0, -1.0, 0.0), N, 0.0)
    yield case("down at 45 degrees onto y = 0", (0.0, 2.0, 0.0), (1.0, -1.0, 0.0), N, 0.0)
    yield case("away from the floor", (0.0, 2.0, 0.0), (0.0, 1.0, 0.0), N, 0.0)
    yield case("parallel to the floor (D.N = 0)", (0.0, 2.0, 0.0), (1.0, 0.0, 0.0), N, 0.0)
    yield case("the plane y = -1 written with d = 1", (0.0, 2.0, 0.0), (0.0, -1.0, 0.0), N, 1.0)
    yield case("from below, upward", (0.0, -3.0, 0.0), (0.0, 1.0, 0.0), N, 0.0)
    yield case("not normalized, |D| = 4", (0.0, 2.0, 0.0), (0.0, -4.0, 0.0), N, 0.0, False)


@family("plane", "random", "well-conditioned random cases: unit-ish N, d in [-10, 10], P in "
        "[-10, 10]^3, D uniform, normalize 50/50")
def random_cases():
    rand = rng("plane/random")
    for i in range(1500):
        N = v32(scale(unit(rand), 10 ** rand.uniform(-1, 1)))
        d = f32(rand.uniform(-10, 10))
        P = v32(rand.uniform(-10, 10) for _ in range(3))
        D = v32(unit(rand))
        yield case(f"random case {i}", P, D, N, d, rand.random() < 0.5)


@family("plane", "near-parallel", "D.N = 1e-k (k = 1 ... 40 in binary32), the ray almost "
        "parallel to the plane: on an axis (D.N one exact product) and across Pythagorean "
        "normals, where D.N is a cancelling sum (12 - 12 + 12 e)")
def near_parallel():
    for k in range(1, 41):
        e = f32(10.0 ** -k)
        yield case(f"axis plane z = 0, D.N = -1e-{k}, origin above", (0.0, 0.0, 1.0),
                   (1.0, 0.0, -e), (0.0, 0.0, 1.0), 0.0, False)
        yield case(f"axis plane z = 0, D.N = -1e-{k}, normalized", (0.0, 0.0, 1.0),
                   (1.0, 0.0, -e), (0.0, 0.0, 1.0), 0.0, True)
        # N = (3, 4, 12), D = (4, -3, -e): D.N = 12 - 12 - 12 e, a sum that cancels.
        for normalize in (False, True):
            yield case(f"plane 3x + 4y + 12z = 13, D.N = -12e-{k}, normalize={normalize}",
                       (1.0, 0.0, 1.0), (4.0, -3.0, -e), (3.0, 4.0, 12.0), -13.0, normalize)


@family("plane", "ray-in-plane", "the ray lies in the plane (D.N = 0 exactly, origin on "
        "it): no hit (decision 8)")
def ray_in_plane():
    for N, D, P, d in (((0.0, 0.0, 1.0), (1.0, 2.0, 0.0), (3.0, 4.0, 0.0), 0.0),
                       ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 0.0, -2.0), 2.0),
                       ((3.0, 4.0, 0.0), (4.0, -3.0, 0.0), (-4.0, 3.0, 0.0), 0.0),
                       ((3.0, 4.0, 0.0), (-4.0, 3.0, 5.0), (3.0, 4.0, 1.0), -25.0),
                       ((1.0, 2.0, 2.0), (2.0, 1.0, -2.0), (1.0, 2.0, 2.0), -9.0),
                       ((0.5, 0.0, 0.0), (0.0, 1e-3, 7.0), (4.0, 0.0, 0.0), -2.0)):
        for normalize in (True, False):
            yield case("ray in the plane", P, v32(D), N, d, normalize)


@family("plane", "parallel", "D.N = 0 exactly with the origin off the plane, on either side "
        "(P.N + d of either sign, so that -(P.N + d)/0 is -inf or +inf): no hit")
def parallel():
    for N, D, P, d in (((0.0, 0.0, 1.0), (1.0, 2.0, 0.0), (3.0, 4.0, 1.0), 0.0),
                       ((3.0, 4.0, 0.0), (4.0, -3.0, 1.0), (0.0, 0.0, 0.0), 5.0),
                       ((1.0, 2.0, 2.0), (2.0, 1.0, -2.0), (7.0, 0.0, 0.0), 1.0),
                       ((0.0, 0.0, 1.0), (1.0, 2.0, 0.0), (3.0, 4.0, -1.0), 0.0),
                       ((3.0, 4.0, 0.0), (4.0, -3.0, 1.0), (0.0, 0.0, 0.0), -5.0),
                       ((1.0, 2.0, 2.0), (2.0, 1.0, -2.0), (-7.0, 0.0, 0.0), 1.0)):
        for normalize in (True, False):
            yield case("parallel, off the plane", P, D, N, d, normalize)


@family("plane", "origin-on-plane", "the ray origin exactly on the plane: t = 0 is a hit "
        "(decision 2), whichever way the ray points")
def origin_on_plane():
    rand = rng("plane/origin-on-plane")
    planes = (((0.0, 1.0, 0.0), 1.0, (2.0, -1.0, 3.0)), ((3.0, 4.0, 0.0), -10.0, (2.0, 1.0, 5.0)),
              ((1.0, 2.0, 2.0), 0.0, (2.0, -1.0, 0.0)), ((0.0, 0.0, 1e-3), 0.0, (5.0, -7.0, 0.0)))
    for N, d, P in planes:
        for label, D in (("into N", N), ("against N", scale(N, -1)), ("random", unit(rand)),
                         ("random", unit(rand))):
            for normalize in (True, False):
                yield case(f"origin on the plane, {label}", P, v32(D), N, d, normalize)


@family("plane", "far-plane", "the plane 1e0 ... 1e38 away (binary32), 1e40 ... 1e300 "
        "(binary64-range)")
def far_plane():
    rand = rng("plane/far-plane")
    for k in range(0, 39):
        d = f32(10.0 ** k)
        yield case(f"plane z = -1e{k}, straight at it", (0.0, 0.0, 0.0), (0.0, 0.0, -1.0),
                   (0.0, 0.0, 1.0), d)
        u = unit(rand)
        yield case(f"random plane 1e{k} away, oblique ray", (1.0, 2.0, 3.0),
                   v32(add(scale(u, -1.0), unit(rand), 0.5)), v32(u), d, k % 2 == 0)
    for k in range(40, 301, 20):
        yield case(f"plane z = -1e{k} (binary64 only)", (0.0, 0.0, 0.0), (0.0, 0.3, -1.0),
                   (0.0, 0.0, 1.0), 10.0 ** k)


@family("plane", "non-unit-normal", "N of length 1e-18 ... 1e18 with d scaled alike: the same "
        "plane, the same t (decision 4)")
def non_unit_normal():
    rand = rng("plane/non-unit-normal")
    for k in range(-18, 19, 2):
        s = 10.0 ** k
        u = v32(unit(rand))
        N = v32(scale(u, s))
        d = f32(-3.0 * s)
        P = v32(scale(unit(rand), 1.0))
        for normalize in (True, False):
            yield case(f"|N| about 1e{k}, d = -3 |N|", P, v32(add(scale(u, -1), unit(rand), 0.3)),
                       N, d, normalize)


@family("plane", "direction-scale", "normalize=False with |D| = 1e-40 ... 1e38: t scales as "
        "1/|D| (and past binary32 range)")
def direction_scale():
    for k in range(-40, 39, 2):
        D = v32(scale((0.25, 0.5, -1.0), 10.0 ** k))
        if D != (0.0, 0.0, 0.0):
            yield case(f"|D| about 1e{k}", (0.0, 0.0, 3.0), D, (0.0, 0.0, 1.0), 0.0, False)

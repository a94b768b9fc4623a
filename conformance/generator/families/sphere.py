"""The sphere families: Sphere(C, r).intersections(Ray(P, D, normalize))."""
import math

from . import Spec, add, f32, family, perpendicular, rng, scale, unit, v32


def case(comment, P, D, C, r, normalize=True, flags=()):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "C": C, "r": r}, tuple(flags))


@family("sphere", "lab-examples", "the lab's own test and its direct variants")
def lab_examples():
    yield case("the lab's test: from the origin along +x at the unit sphere about (2,0,0)",
               (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), 1.0)
    yield case("the lab's test without normalization", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0),
               (2.0, 0.0, 0.0), 1.0, False)
    yield case("the lab's test, direction of length 2, normalized", (0.0, 0.0, 0.0),
               (2.0, 0.0, 0.0), (2.0, 0.0, 0.0), 1.0)
    yield case("the lab's test, direction of length 2, not normalized: t halves",
               (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (2.0, 0.0, 0.0), 1.0, False)
    yield case("the lab's sphere behind the ray", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0),
               (2.0, 0.0, 0.0), 1.0)
    yield case("the lab's sphere, ray passing above it", (0.0, 0.0, 0.0), (1.0, 1.0, 0.0),
               (2.0, 0.0, 0.0), 1.0)
    yield case("the lab's sphere, ray from its center", (2.0, 0.0, 0.0), (0.0, 1.0, 0.0),
               (2.0, 0.0, 0.0), 1.0)
    yield case("the lab's sphere, ray along a diagonal through the center",
               (0.0, -2.0, 0.0), (1.0, 1.0, 0.0), (2.0, 0.0, 0.0), 1.0)


@family("sphere", "random", "well-conditioned random cases: P, C uniform in [-10, 10]^3, "
        "r log-uniform in [0.1, 10], D aimed within 1.5 r of C (80%) or uniform, normalize 50/50")
def random_cases():
    rand = rng("sphere/random")
    for i in range(3500):
        P = v32(rand.uniform(-10, 10) for _ in range(3))
        C = v32(rand.uniform(-10, 10) for _ in range(3))
        r = f32(10 ** rand.uniform(-1, 1))
        if rand.random() < 0.8:
            target = add(C, scale(unit(rand), 1.5 * r * rand.random()))
            D = v32(add(target, P, -1.0))
        else:
            D = v32(unit(rand))
        if D == (0.0, 0.0, 0.0):
            continue
        yield case(f"random case {i}", P, D, C, r, rand.random() < 0.5)


@family("sphere", "far-sphere", "a unit sphere at distance 1e0 ... 1e15 from a ray origin at "
        "the world origin, rays on a grid across its silhouette (Ray Tracing Gems ch. 7)")
def far_sphere():
    rand = rng("sphere/far-sphere")
    grid = [-1.25, -1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0, 1.25]
    for k in range(16):
        L = 10.0 ** k
        C = (0.0, 0.0, f32(L))
        for gx in grid[::2]:
            for gy in grid[::2]:
                D = v32((gx, gy, L))
                yield case(f"unit sphere at 1e{k} on +z, ray through ({gx}, {gy}) of the "
                           f"silhouette", (0.0, 0.0, 0.0), D, C, 1.0)
        for gx in grid:
            yield case(f"unit sphere at 1e{k} on +z, raw direction through ({gx}, 0)",
                       (0.0, 0.0, 0.0), v32((gx, 0.0, L)), C, 1.0, False)
        for j in range(20):
            u = unit(rand)
            e = perpendicular(u, rand)
            C = v32(scale(u, L))
            target = add(C, scale(e, rand.uniform(-1.25, 1.25)))
            yield case(f"unit sphere at 1e{k} in a random direction, ray across it",
                       (0.0, 0.0, 0.0), v32(target), C, 1.0, rand.random() < 0.8)


@family("sphere", "far-from-origin", "ray origin and sphere close to each other (distance "
        "< 20) but both 1e1 ... 1e15 from the world origin")
def far_from_origin():
    rand = rng("sphere/far-from-origin")
    for k in range(1, 16):
        for j in range(30):
            O = scale(unit(rand), 10.0 ** k)
            C = v32(add(O, scale(unit(rand), rand.uniform(0, 5))))
            P = v32(add(C, scale(unit(rand), rand.uniform(5, 20))))
            r = f32(rand.uniform(0.5, 4))
            aim = add(C, scale(unit(rand), 1.25 * r * rand.random()))
            D = v32(add(aim, P, -1.0))
            if D == (0.0, 0.0, 0.0):
                continue
            yield case(f"origin and sphere near each other, 1e{k} from the world origin",
                       P, D, C, r, rand.random() < 0.7)


def _scaled_scene(rand, s):
    """A sphere of radius s, origin 3 to 6 radii away, ray aimed within 1.25 radii."""
    C = v32(scale(unit(rand), s * rand.uniform(0, 2)))
    P = v32(add(C, scale(unit(rand), s * rand.uniform(3, 6))))
    r = f32(s * rand.uniform(0.5, 1.5))
    D = v32(add(add(C, scale(unit(rand), 1.25 * r * rand.random())), P, -1.0))
    return P, D, C, r


@family("sphere", "tiny-radius", "the whole scene scaled by 1e-1 ... 1e-40 (radius, "
        "distances; binary32 subnormals at the end), and unit-distance tiny spheres")
def tiny_radius():
    rand = rng("sphere/tiny-radius")
    for k in range(1, 41):
        for j in range(6):
            P, D, C, r = _scaled_scene(rand, 10.0 ** -k)
            if D != (0.0, 0.0, 0.0) and r > 0:
                yield case(f"scene scaled by 1e-{k}", P, D, C, r, rand.random() < 0.5)
    for k in range(1, 16):
        r = f32(10.0 ** -k)
        for gx in (0.0, 0.5, 0.99, 1.5):
            D = v32((1.0, gx * r, 0.0))
            yield case(f"sphere of radius 1e-{k} at distance 1, ray at {gx} radii",
                       (0.0, 0.0, 0.0), D, (1.0, 0.0, 0.0), r)


@family("sphere", "huge-radius", "the whole scene scaled by 1e1 ... 1e38 (f.f overflows "
        "binary32 past about 1e19)")
def huge_radius():
    rand = rng("sphere/huge-radius")
    for k in range(1, 39):
        for j in range(6):
            P, D, C, r = _scaled_scene(rand, 10.0 ** k / 8)
            if math.isfinite(r) and D != (0.0, 0.0, 0.0):
                yield case(f"scene scaled by 1e{k}/8", P, D, C, r, rand.random() < 0.5)


@family("sphere", "grazing", "impact parameter r (1 - 1e-k), k = 1 ... 15: a chord that "
        "shrinks to a point (binary64 inputs past k = 7)")
def grazing():
    yield from _impact("grazing", -1)


@family("sphere", "just-missing", "impact parameter r (1 + 1e-k), k = 1 ... 15: a miss by a "
        "hair (binary64 inputs past k = 7)")
def just_missing():
    yield from _impact("just-missing", +1)


def _impact(name, side):
    rand = rng(f"sphere/{name}")
    for k in range(1, 16):
        narrow = k <= 7
        rnd = f32 if narrow else float
        for r in (1.0, 3.0, 0.375):
            h = rnd(r * (1 + side * 10.0 ** -k))
            yield case(f"axis ray at impact parameter {r} (1 {'+-'[side < 0]} 1e-{k})",
                       (-4.0 * r, h, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), r)
        for j in range(4):
            u = unit(rand)
            e = perpendicular(u, rand)
            C = tuple(map(rnd, scale(unit(rand), 5)))
            r = rnd(rand.uniform(0.5, 2))
            h = r * (1 + side * 10.0 ** -k)
            P = tuple(map(rnd, add(add(C, scale(e, h)), scale(u, -6 * r))))
            D = tuple(map(rnd, u))
            yield case(f"random ray at impact parameter r (1 {'+-'[side < 0]} 1e-{k}) "
                       f"(before rounding)", P, D, C, r, j % 2 == 0)


# Pythagorean unit vectors: (n, m, r0) with n, m perpendicular and |n| = |m| = r0,
# so r = r0 2^j puts C + (r/r0) n exactly on the sphere and m along its tangent.
PYTHAGOREAN = (((3.0, 4.0, 0.0), (4.0, -3.0, 0.0), 5.0),
               ((1.0, 2.0, 2.0), (2.0, 1.0, -2.0), 3.0),
               ((2.0, 3.0, 6.0), (3.0, -6.0, 2.0), 7.0),
               ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), 1.0),
               ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 1.0))


@family("sphere", "tangent", "rays exactly tangent in binary arithmetic (axis and "
        "Pythagorean constructions scaled by powers of two): one intersection")
def tangent():
    rand = rng("sphere/tangent")
    for n, m, r0 in PYTHAGOREAN:
        for j in (-20, -6, -1, 0, 1, 3, 10, 20):
            s = 2.0 ** j
            r = r0 * s
            C = (3.0 * s, -1.0 * s, 2.0 * s) if j % 2 else (0.0, 0.0, 0.0)
            T = add(C, scale(n, s))                 # the tangent point
            for back, normalize in ((8.0, True), (8.0, False), (0.25, True)):
                P = add(T, scale(m, -back * s))
                yield case(f"tangent at C + {n} 2^{j}, along {m}", P, m, C, r, normalize)
    for j in range(6):
        r = 2.0 ** rand.randint(-3, 3)
        yield case("axis ray tangent to the top of the sphere", (-10.0 * r, r, 0.0),
                   (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), r, j % 2 == 0)


def _on_surface():
    """(comment, point on the sphere, outward normal direction, tangent, C, r)."""
    for n, m, r0 in PYTHAGOREAN:
        for j, C in ((0, (0.0, 0.0, 0.0)), (-3, (1.0, 2.0, 3.0)), (4, (-5.0, 7.0, 0.5))):
            s = 2.0 ** j
            yield n, m, C, r0 * s, add(C, scale(n, s))


@family("sphere", "origin-on-surface", "the ray origin exactly on the sphere (Pythagorean "
        "points), pointing inward, outward and along the tangent")
def origin_on_surface():
    rand = rng("sphere/origin-on-surface")
    for n, m, C, r, P in _on_surface():
        for label, D in (("inward", scale(n, -1)), ("outward", n), ("tangent", m),
                         ("inward, oblique", add(scale(n, -1), m, 0.5)),
                         ("outward, oblique", add(n, m, 0.5))):
            for normalize in (True, False):
                yield case(f"origin on the surface, {label}", P, v32(D), C, r, normalize)
        for j in range(2):
            yield case("origin on the surface, random direction", P, v32(unit(rand)), C, r)


@family("sphere", "origin-near-surface", "the ray origin one binary32 ulp inside or "
        "outside the sphere, pointing inward, outward and along the tangent")
def origin_near_surface():
    for n, m, C, r, X in _on_surface():
        for side in ("inside", "outside"):
            # Move the largest coordinate of X - C by one ulp toward or away from C.
            i = max(range(3), key=lambda i: abs(X[i] - C[i]))
            away = math.copysign(1.0, X[i] - C[i]) * (1 if side == "outside" else -1)
            P = list(X)
            P[i] = math.nextafter(X[i], math.copysign(math.inf, away))
            P[i] = f32(P[i]) if f32(P[i]) != X[i] else _step32(X[i], away)
            P = tuple(P)
            for label, D in (("inward", scale(n, -1)), ("outward", n), ("tangent", m)):
                yield case(f"origin one ulp {side}, {label}", P, v32(D), C, r)


def _step32(x, direction):
    """The binary32 neighbour of the binary32 number x in `direction`."""
    import struct
    bits = struct.unpack("<i", struct.pack("<f", x))[0]
    up = (direction > 0) == (x >= 0)
    if x == 0:
        return math.copysign(float.fromhex("0x1p-149"), direction)
    bits += 1 if up else -1
    return struct.unpack("<f", struct.pack("<i", bits))[0]


@family("sphere", "origin-inside", "the ray origin strictly inside the sphere (one root "
        "behind, one ahead), including at the exact center")
def origin_inside():
    rand = rng("sphere/origin-inside")
    for i in range(60):
        C = v32(scale(unit(rand), rand.uniform(0, 10)))
        r = f32(rand.uniform(0.5, 5))
        P = v32(add(C, scale(unit(rand), r * rand.uniform(0, 0.95))))
        yield case("origin inside", P, v32(unit(rand)), C, r, i % 3 != 0)
    for i in range(20):
        C = v32(scale(unit(rand), rand.uniform(0, 10)))
        r = f32(rand.uniform(0.5, 5))
        yield case("origin at the center", C, v32(unit(rand)), C, r, i % 2 == 0)


@family("sphere", "sphere-behind", "the whole sphere behind the ray origin: two negative "
        "roots, no intersection")
def sphere_behind():
    rand = rng("sphere/sphere-behind")
    for i in range(60):
        P = v32(scale(unit(rand), rand.uniform(0, 10)))
        r = f32(rand.uniform(0.5, 3))
        u = unit(rand)
        C = v32(add(P, scale(u, -rand.uniform(1.5 * r, 30))))
        D = v32(add(u, scale(unit(rand), 0.2 * r / 30)))
        yield case("sphere behind the origin", P, D, C, r, i % 2 == 0)


@family("sphere", "direction-scale", "normalize=False with |D| = 1e-44 ... 1e38 (binary32) "
        "and 1e-300 ... 1e300 (binary64-range): D.D overflows or underflows unless scaled")
def direction_scale():
    rand = rng("sphere/direction-scale")
    C, r, P = (0.0, 0.0, 5.0), 1.0, (0.0, 0.0, 0.0)
    u = (0.125, -0.0625, 1.0)
    for k in range(-44, 39):
        for normalize in (False, True):
            D = v32(scale(u, 10.0 ** k))
            if D == (0.0, 0.0, 0.0):
                continue
            yield case(f"|D| about 1e{k}, normalize={normalize}", P, D, C, r, normalize)
    for k in range(-300, 301, 20):
        D = scale(u, 10.0 ** k)
        yield case(f"|D| about 1e{k} (binary64 only)", P, D, C, r, False)
        yield case(f"|D| about 1e{k} (binary64 only), normalized", P, D, C, r, True)
    for i in range(40):
        k = rand.uniform(-40, 38)
        C = v32(scale(unit(rand), rand.uniform(2, 10)))
        rr = f32(rand.uniform(0.5, 2))
        D = v32(scale(add(C, scale(unit(rand), rr * rand.random())), 10.0 ** k))
        if D != (0.0, 0.0, 0.0):
            yield case(f"random sphere, |D| about 1e{k:.1f}", P, D, C, rr, False)
    # Subnormal directions put t past the largest binary64: no hit (decision 10).
    for k in (-310, -315, -320):
        D = scale(u, 10.0 ** k)
        yield case(f"|D| about 1e{k} (binary64 only): t beyond the largest binary64", P, D,
                   (0.0, 0.0, 5.0), 1.0, False)
        yield case(f"|D| about 1e{k} (binary64 only), normalized: an ordinary hit", P, D,
                   (0.0, 0.0, 5.0), 1.0, True)

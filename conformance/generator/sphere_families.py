"""The sphere's families: the inputs of Sphere(C, r).intersections(Ray(P, D, normalize)).

Each family is a family.Family record (registered below, in generation
order): a fixed list, or a committed schedule of the family's draws, which
fresh cases draw from too (family.py, fresh.py).  The case of each input
is built by sphere.py.
"""
import math

from .family import (BulkDraw, Coin, Comment, Draw, Exponent, Exponents, Fixed, Spec, add, f32,
                     perpendicular, registrar, rng, scale, unit, v32)

FAMILIES = {}
family = registrar(FAMILIES, "sphere")


def case(comment, P, D, C, r, normalize=True, flags=()):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "C": C, "r": r}, tuple(flags))


@family("lab-examples", "the lab's own test and its direct variants")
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


# The draw_* functions draw one case of a family from `rand` (None: drawn again), for the
# family's committed schedule and for fresh cases (fresh.py) alike (family.Draw).
def draw_random(rand, comment):
    P = v32(rand.uniform(-10, 10) for _ in range(3))
    C = v32(rand.uniform(-10, 10) for _ in range(3))
    r = f32(10 ** rand.uniform(-1, 1))
    if rand.random() < 0.8:
        target = add(C, scale(unit(rand), 1.5 * r * rand.random()))
        D = v32(add(target, P, -1.0))
    else:
        D = v32(unit(rand))
    if D == (0.0, 0.0, 0.0):
        return None
    return case(comment, P, D, C, r, rand.random() < 0.5)


# The bulk_* functions build one bulk case of a family from its Philox words (counter.Bits,
# or bulk/philox.ArrayBits for arrays of cases): IEEE basic operations in a fixed order, so
# that one case and a million give the same bits (family.BulkDraw).
X = (1.0, 0.0, 0.0)
"""What a bulk draw's zero vector becomes."""


def bulk_random(bits):
    """Words 0-2 P, 3-5 C, 6 r (mantissa; exponent bits 23-25; normalize bit 26), 7 aimed or
    not, 8-10 the aim point's offset or the direction."""
    P = bits.vector(bits.binary32(bits.uniform(i, -10, 10)) for i in range(3))
    C = bits.vector(bits.binary32(bits.uniform(3 + i, -10, 10)) for i in range(3))
    r = bits.mantissa(6, bits.field(6, 23, 3) - 4)
    aimed = bits.below(7, 0.8)
    aim = bits.vector(C[i] + r * bits.uniform(8 + i, -1.5, 1.5) for i in range(3))
    D = bits.vector(bits.where(aimed, bits.binary32(aim[i] - P[i]),
                               bits.binary32(bits.uniform(8 + i, -1, 1))) for i in range(3))
    return case("random case, bulk draw", P, bits.nonzero(D, X), C, r, bits.bit(6, 26))


@family("random", "well-conditioned random cases: P, C uniform in [-10, 10]^3, "
        "r log-uniform in [0.1, 10], D aimed within 1.5 r of C (80%) or uniform, normalize 50/50",
        Draw(draw_random, Comment("random case")),
        fresh="as the committed family: P, C uniform in [-10, 10]^3, r log-uniform in "
              "[0.1, 10], D aimed within 1.5 r of C (80%) or uniform, normalize 50/50",
        bulk=BulkDraw("from the case's Philox bits: P, C binary32, uniform on a 2^-24 grid of "
                      "[-10, 10]^3; r binary32 of exponent uniform in -4 ... 3 and uniform "
                      "mantissa ([1/16, 16)); D at a point uniform in the cube of half-side 1.5 r "
                      "about C (80%) or uniform in [-1, 1]^3; normalize 50/50", bulk_random))
def random_cases(rand, draw):
    for i in range(3500):
        spec = draw(rand, f"random case {i}")
        if spec:
            yield spec


def draw_far_sphere(rand, k):
    """A unit sphere 1e{k} away in a random direction, a ray from the origin across it."""
    u = unit(rand)
    e = perpendicular(u, rand)
    C = v32(scale(u, 10.0 ** k))
    target = add(C, scale(e, rand.uniform(-1.25, 1.25)))
    return case(f"unit sphere at 1e{k} in a random direction, ray across it",
                (0.0, 0.0, 0.0), v32(target), C, 1.0, rand.random() < 0.8)


def bulk_far_sphere(bits):
    """Word 0 the distance's exponent (bits 0-5), 1-3 the direction (cube, then normalized),
    4-6 the aim point's offset, 7 normalize."""
    u = _normalized(bits, bits.nonzero(bits.vector(bits.uniform(1 + i, -1, 1) for i in range(3)),
                                       X))
    C = bits.vector(bits.binary32(bits.scaled(x, bits.field(0, 0, 6))) for x in u)
    D = bits.vector(bits.binary32(C[i] + bits.uniform(4 + i, -1.25, 1.25)) for i in range(3))
    return case("unit sphere 2^0 ... 2^63 away, ray across it, bulk draw", (0.0, 0.0, 0.0),
                bits.nonzero(D, X), C, 1.0, bits.below(7, 0.8))


@family("far-sphere", "a unit sphere at distance 1e0 ... 1e15 from a ray origin at "
        "the world origin, rays on a grid across its silhouette (Ray Tracing Gems ch. 7)",
        Draw(draw_far_sphere, Exponent(0, 15)),
        fresh="a unit sphere 1e0 ... 1e15 from the world origin (exponent uniform) in a random "
              "direction, a ray from the origin across it",
        bulk=BulkDraw("from the case's Philox bits: a unit sphere 2^e from the world origin, e "
                      "uniform in 0 ... 63, along a direction uniform in [-1, 1]^3 normalized; a "
                      "ray from the origin at a point uniform in the cube of half-side 1.25 about "
                      "the center; normalize 80%", bulk_far_sphere))
def far_sphere(rand, draw):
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
            yield draw(rand, k)


def draw_far_from_origin(rand, k):
    O = scale(unit(rand), 10.0 ** k)
    C = v32(add(O, scale(unit(rand), rand.uniform(0, 5))))
    P = v32(add(C, scale(unit(rand), rand.uniform(5, 20))))
    r = f32(rand.uniform(0.5, 4))
    aim = add(C, scale(unit(rand), 1.25 * r * rand.random()))
    D = v32(add(aim, P, -1.0))
    if D == (0.0, 0.0, 0.0):
        return None
    return case(f"origin and sphere near each other, 1e{k} from the world origin",
                P, D, C, r, rand.random() < 0.7)


@family("far-from-origin", "ray origin and sphere close to each other (distance "
        "< 20) but both 1e1 ... 1e15 from the world origin",
        Draw(draw_far_from_origin, Exponent(1, 15)),
        fresh="ray origin and sphere near each other (distance < 25), both 1e1 ... 1e15 from "
              "the world origin (exponent uniform)")
def far_from_origin(rand, draw):
    for k in range(1, 16):
        for j in range(30):
            spec = draw(rand, k)
            if spec:
                yield spec


def _scaled_scene(rand, s):
    """A sphere of radius s, origin 3 to 6 radii away, ray aimed within 1.25 radii."""
    C = v32(scale(unit(rand), s * rand.uniform(0, 2)))
    P = v32(add(C, scale(unit(rand), s * rand.uniform(3, 6))))
    r = f32(s * rand.uniform(0.5, 1.5))
    D = v32(add(add(C, scale(unit(rand), 1.25 * r * rand.random())), P, -1.0))
    return P, D, C, r


def draw_tiny_radius(rand, k):
    P, D, C, r = _scaled_scene(rand, 10.0 ** -k)
    if D != (0.0, 0.0, 0.0) and r > 0:
        return case(f"scene scaled by 1e-{k}", P, D, C, r, rand.random() < 0.5)
    return None


@family("tiny-radius", "the whole scene scaled by 1e-1 ... 1e-40 (radius, "
        "distances; binary32 subnormals at the end), and unit-distance tiny spheres",
        Draw(draw_tiny_radius, Exponent(1, 40)),
        fresh="a random scene scaled by 1e-1 ... 1e-40 (exponent uniform; binary32 subnormals "
              "at the end)")
def tiny_radius(rand, draw):
    for k in range(1, 41):
        for j in range(6):
            spec = draw(rand, k)
            if spec:
                yield spec
    for k in range(1, 16):
        r = f32(10.0 ** -k)
        for gx in (0.0, 0.5, 0.99, 1.5):
            D = v32((1.0, gx * r, 0.0))
            yield case(f"sphere of radius 1e-{k} at distance 1, ray at {gx} radii",
                       (0.0, 0.0, 0.0), D, (1.0, 0.0, 0.0), r)


def draw_huge_radius(rand, k):
    P, D, C, r = _scaled_scene(rand, 10.0 ** k / 8)
    if math.isfinite(r) and D != (0.0, 0.0, 0.0):
        return case(f"scene scaled by 1e{k}/8", P, D, C, r, rand.random() < 0.5)
    return None


@family("huge-radius", "the whole scene scaled by 1e1 ... 1e38 (f.f overflows "
        "binary32 past about 1e19)",
        Draw(draw_huge_radius, Exponent(1, 38)),
        fresh="a random scene scaled by 1e1/8 ... 1e38/8 (exponent uniform)")
def huge_radius(rand, draw):
    for k in range(1, 39):
        for j in range(6):
            spec = draw(rand, k)
            if spec:
                yield spec


def draw_impact(rand, k, side, normalize):
    """A random ray at impact parameter r (1 + side 1e-k), binary32 inputs for k <= 7."""
    rnd = f32 if k <= 7 else float
    u = unit(rand)
    e = perpendicular(u, rand)
    C = tuple(map(rnd, scale(unit(rand), 5)))
    r = rnd(rand.uniform(0.5, 2))
    h = r * (1 + side * 10.0 ** -k)
    P = tuple(map(rnd, add(add(C, scale(e, h)), scale(u, -6 * r))))
    D = tuple(map(rnd, u))
    return case(f"random ray at impact parameter r (1 {'+-'[side < 0]} 1e-{k}) "
                f"(before rounding)", P, D, C, r, normalize)


def bulk_impact(side):
    """The bulk draw of a ray at impact parameter r (1 + side 2^-k), as draw_impact draws it
    (binary32 inputs throughout): words 0-2 the ray's direction u, 3-5 the vector whose part
    perpendicular to u is the offset's direction, 6-8 C's direction (each uniform in
    [-1, 1]^3, then normalized), 9 r, 10 k (bits 0-4) and normalize (bit 31)."""
    def bulk(bits):
        u = _normalized(bits, bits.vector(bits.uniform(i, -1, 1) for i in range(3)))
        w = bits.vector(bits.uniform(3 + i, -1, 1) for i in range(3))
        along = w[0] * u[0] + w[1] * u[1] + w[2] * u[2]
        e = _normalized(bits, bits.vector(w[i] - along * u[i] for i in range(3)))
        c = _normalized(bits, bits.vector(bits.uniform(6 + i, -1, 1) for i in range(3)))
        C = bits.vector(bits.binary32(5 * x) for x in c)
        r = bits.binary32(bits.uniform(9, 0.5, 2))
        h = r * (1 + side * bits.scaled(1.0, -1 - bits.field(10, 0, 5)))
        P = bits.vector(bits.binary32(C[i] + e[i] * h + u[i] * (-6 * r)) for i in range(3))
        D = bits.vector(bits.binary32(x) for x in u)
        return case(f"random ray at impact parameter r (1 {'+-'[side < 0]} 2^-k) (before "
                    f"rounding), bulk draw", P, bits.nonzero(D, X), C, r, bits.bit(10, 31))
    return bulk


def _normalized(bits, v):
    """v / |v| (a correctly rounded square root and division), or v where it is zero."""
    length = bits.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    length = bits.where(length == 0, 1.0, length)
    return bits.vector(x / length for x in v)


def _bulk_impact_description(side):
    return (f"from the case's Philox bits: a ray at impact parameter r (1 {'+-'[side < 0]} "
            f"2^-k) (before rounding to binary32), k uniform in 1 ... 32, from a sphere of "
            f"radius uniform in [0.5, 2) 5 from the origin, the ray's direction and offset "
            f"normalized from [-1, 1]^3; normalize 50/50")


@family("grazing", "impact parameter r (1 - 1e-k), k = 1 ... 15: a chord that "
        "shrinks to a point (binary64 inputs past k = 7)",
        Draw(draw_impact, Exponent(1, 15), Fixed(-1), Coin()),
        fresh="a random ray at impact parameter r (1 - 1e-k), k uniform in [1, 15] (binary64 "
              "inputs past k = 7)",
        bulk=BulkDraw(_bulk_impact_description(-1), bulk_impact(-1)))
def grazing(rand, draw):
    yield from _impact(rand, draw, -1)


@family("just-missing", "impact parameter r (1 + 1e-k), k = 1 ... 15: a miss by a "
        "hair (binary64 inputs past k = 7)",
        Draw(draw_impact, Exponent(1, 15), Fixed(+1), Coin()),
        fresh="a random ray at impact parameter r (1 + 1e-k), k uniform in [1, 15] (binary64 "
              "inputs past k = 7)",
        bulk=BulkDraw(_bulk_impact_description(+1), bulk_impact(+1)))
def just_missing(rand, draw):
    yield from _impact(rand, draw, +1)


def _impact(rand, draw, side):
    for k in range(1, 16):
        narrow = k <= 7
        rnd = f32 if narrow else float
        for r in (1.0, 3.0, 0.375):
            h = rnd(r * (1 + side * 10.0 ** -k))
            yield case(f"axis ray at impact parameter {r} (1 {'+-'[side < 0]} 1e-{k})",
                       (-4.0 * r, h, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), r)
        for j in range(4):
            yield draw(rand, k, side, j % 2 == 0)


# Pythagorean unit vectors: (n, m, r0) with n, m perpendicular and |n| = |m| = r0,
# so r = r0 2^j puts C + (r/r0) n exactly on the sphere and m along its tangent.
PYTHAGOREAN = (((3.0, 4.0, 0.0), (4.0, -3.0, 0.0), 5.0),
               ((1.0, 2.0, 2.0), (2.0, 1.0, -2.0), 3.0),
               ((2.0, 3.0, 6.0), (3.0, -6.0, 2.0), 7.0),
               ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), 1.0),
               ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 1.0))


@family("tangent", "rays exactly tangent in binary arithmetic (axis and "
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


@family("origin-on-surface", "the ray origin exactly on the sphere (Pythagorean "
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


@family("origin-near-surface", "the ray origin one binary32 ulp inside or "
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


# Radii at which the stable discriminant 4a(r + |l|)(r - |l|), |l| = r/sqrt(2) rounded, comes out
# above its exact value 4 r^2 at binary32 (1), at binary64 (91, 101) or at both (197): there
# -b + sqrt(discrim) is below 0, and the root at t = 0 is lost unless computed as c/q.  Found
# by trying the odd radii below 400 (3 is one where it does not).
ZERO_ROOT_RADII = (1.0, 3.0, 91.0, 101.0, 197.0)


@family("zero-root", "the ray origin exactly on the sphere, on an axis through the center, the "
        "raw direction at 45 degrees to that axis: every formulation of the catalogue computes "
        "the root t = 0 as exactly 0 (spec/13), although the stable discriminant rounds — "
        "t = 0 is a hit")
def zero_root():
    # f = P - C = +-r e_i and D = -+e_i +- e_k: the only raw directions for which the origin
    # shift's -f.D/D.D and object space's (P - C)/r are both exact; |l| = r/sqrt(2) is not.
    for r0 in ZERO_ROOT_RADII:
        for j, C in ((-3, (1.0, 2.0, 3.0)), (0, (-5.0, 7.0, 0.5)), (4, (0.0, 0.0, 0.0))):
            r = r0 * 2.0 ** j
            for i, k in ((0, 1), (1, 2), (2, 0)):
                for side in (1.0, -1.0):
                    P, D = list(C), [0.0, 0.0, 0.0]
                    P[i] += side * r
                    D[i], D[k] = -side, 1.0 if (i + j) % 2 else -1.0
                    yield case(f"origin on the surface at C {'+' if side > 0 else '-'} r e_{i}, "
                               f"r = {r0:g} 2^{j}, raw direction at 45 degrees to the axis",
                               tuple(P), tuple(D), C, r, False)


def _step32(x, direction):
    """The binary32 neighbour of the binary32 number x in `direction`."""
    import struct
    bits = struct.unpack("<i", struct.pack("<f", x))[0]
    up = (direction > 0) == (x >= 0)
    if x == 0:
        return math.copysign(float.fromhex("0x1p-149"), direction)
    bits += 1 if up else -1
    return struct.unpack("<f", struct.pack("<i", bits))[0]


def draw_origin_inside(rand, normalize):
    C = v32(scale(unit(rand), rand.uniform(0, 10)))
    r = f32(rand.uniform(0.5, 5))
    P = v32(add(C, scale(unit(rand), r * rand.uniform(0, 0.95))))
    return case("origin inside", P, v32(unit(rand)), C, r, normalize)


def draw_origin_at_center(rand, normalize):
    C = v32(scale(unit(rand), rand.uniform(0, 10)))
    r = f32(rand.uniform(0.5, 5))
    return case("origin at the center", C, v32(unit(rand)), C, r, normalize)


@family("origin-inside", "the ray origin strictly inside the sphere (one root "
        "behind, one ahead), including at the exact center",
        Draw(draw_origin_inside, Coin()), Draw(draw_origin_at_center, Coin()),
        fresh="the ray origin strictly inside a random sphere (75%) or at its center",
        shares=(0.75, 0.25))
def origin_inside(rand, inside, at_center):
    for i in range(60):
        yield inside(rand, i % 3 != 0)
    for i in range(20):
        yield at_center(rand, i % 2 == 0)


def draw_sphere_behind(rand, normalize):
    P = v32(scale(unit(rand), rand.uniform(0, 10)))
    r = f32(rand.uniform(0.5, 3))
    u = unit(rand)
    C = v32(add(P, scale(u, -rand.uniform(1.5 * r, 30))))
    D = v32(add(u, scale(unit(rand), 0.2 * r / 30)))
    return case("sphere behind the origin", P, D, C, r, normalize)


@family("sphere-behind", "the whole sphere behind the ray origin: two negative "
        "roots, no intersection",
        Draw(draw_sphere_behind, Coin()),
        fresh="a random sphere wholly behind the ray origin")
def sphere_behind(rand, draw):
    for i in range(60):
        yield draw(rand, i % 2 == 0)


def draw_direction_scale(rand):
    """A random sphere 2 ... 10 from the origin, a raw direction at it of length 1e-40 ... 1e38."""
    k = rand.uniform(-40, 38)
    C = v32(scale(unit(rand), rand.uniform(2, 10)))
    rr = f32(rand.uniform(0.5, 2))
    D = v32(scale(add(C, scale(unit(rand), rr * rand.random())), 10.0 ** k))
    if D != (0.0, 0.0, 0.0):
        return case(f"random sphere, |D| about 1e{k:.1f}", (0.0, 0.0, 0.0), D, C, rr, False)
    return None


@family("direction-scale", "normalize=False with |D| = 1e-44 ... 1e38 (binary32) "
        "and 1e-300 ... 1e300 (binary64-range): D.D overflows or underflows unless scaled",
        Draw(draw_direction_scale),
        fresh="as the committed family's random part: a random sphere, normalize=False, |D| "
              "1e-40 ... 1e38")
def direction_scale(rand, draw):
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
        spec = draw(rand)
        if spec:
            yield spec
    # Subnormal directions put t past the largest binary64: no hit (decision 10).
    for k in (-310, -315, -320):
        D = scale(u, 10.0 ** k)
        yield case(f"|D| about 1e{k} (binary64 only): t beyond the largest binary64", P, D,
                   (0.0, 0.0, 5.0), 1.0, False)
        yield case(f"|D| about 1e{k} (binary64 only), normalized: an ordinary hit", P, D,
                   (0.0, 0.0, 5.0), 1.0, True)


AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _axis_frames():
    """(axis, its sign, a perpendicular axis) for every signed axis."""
    for i, e in enumerate(AXES):
        for sgn in (1.0, -1.0):
            yield scale(e, sgn), AXES[(i + 1) % 3]


@family("exact-origin-inside", "the origin inside the sphere, axis rays, radii 2^-40 ... "
        "2^40, every intermediate exact: one root behind, one ahead, only the positive one "
        "reported (count 1)")
def exact_origin_inside():
    for j in (-40, 0, 40):
        s = 2.0 ** j
        for D, side in _axis_frames():
            C = scale(add(D, side, 2.0), 3 * s)
            for label, P in (("at the center", C), ("halfway to the surface ahead",
                                                    add(C, D, 2 * s)),
                             ("halfway to the surface behind", add(C, D, -2 * s))):
                for normalize in (True, False):
                    yield case(f"origin {label}, r = 4 2^{j}", P, scale(D, 2.0), C, 4 * s,
                               normalize)


@family("exact-tiny-t", "the near root exactly 2^-k (k = 14 ... 40) ahead, every "
        "intermediate exact: a tiny t is a hit — no epsilon cut-off such as t > 1e-4")
def exact_tiny_t():
    for k in (14, 17, 20, 27, 40):
        t = 2.0 ** -k
        for D, side in _axis_frames():
            # The sphere of radius 4t whose near surface is t ahead of P: roots t and 9t.  A
            # power-of-two radius, so that object space's (P - C)/r is exact too (spec/13).
            P = scale(side, 5 * t)
            C = add(P, D, 5 * t)
            for normalize in (True, False):
                yield case(f"near root 2^-{k} along {D}", P, D, C, 4 * t, normalize)


@family("exact-small-discriminant", "two roots 2^-k apart (k = 6 ... 40) on a ray "
        "through the center of a sphere of radius 2^-(k+1), 1 or 3 radii away: the "
        "discriminant is tiny but exactly positive — two intersections, none lost to a "
        "'discriminant < epsilon' test")
def exact_small_discriminant():
    # At distance 1, c = 1 - r^2 needs 2k + 2 bits: binary32 holds k <= 11.
    for k, distance in ((6, 1.0), (8, 1.0), (11, 1.0), (16, 3.0), (24, 3.0), (40, 3.0)):
        r = 2.0 ** -(k + 1)
        for D, side in _axis_frames():
            C = scale(D, distance if distance == 1.0 else distance * r)
            for normalize in (True, False):
                yield case(f"chord 2^-{k} through the center along {D}", (0.0, 0.0, 0.0), D,
                           C, r, normalize)


def draw_range_binary64(rand, k, normalize):
    """A binary64 scene scaled by 1e{k} (by 1e{k}/8 for k > 0), or None if it left the range."""
    s = 10.0 ** k
    P, D, C, r = _scaled_scene64(rand, s / 8 if k > 0 else s)
    if math.isfinite(r) and r > 0 and any(D) and all(map(math.isfinite, (*P, *C, *D))):
        return case(f"scene scaled by 1e{k}", P, D, C, r, normalize)
    return None


def _scaled_scene64(rand, s):
    """_scaled_scene's construction in binary64 (no binary32 rounding): radius s."""
    C = scale(unit(rand), s * rand.uniform(0, 2))
    P = add(C, scale(unit(rand), s * rand.uniform(3, 6)))
    r = s * rand.uniform(0.5, 1.5)
    D = add(add(C, scale(unit(rand), 1.25 * r * rand.random())), P, -1.0)
    return P, D, C, r


@family("range-binary64", "binary64 scenes scaled by 1e160 ... 1e307 and 1e-160 ... "
        "1e-310 (f.f and r^2 leave binary64's range unless f and r are scaled), P - C "
        "itself overflowing, subnormal radii, and a far root past the largest binary64 "
        "(count 1, decision 10)",
        Draw(draw_range_binary64, Exponents((160, 307), (-310, -160)), Coin()),
        fresh="a random binary64 scene scaled by 1e160 ... 1e307 or 1e-310 ... 1e-160 "
              "(exponent uniform)", wide=True)
def range_binary64(rand, draw):
    for k in (160, 200, 250, 300, 305, 307, -160, -200, -250, -300, -305, -310):
        for j in range(8):
            spec = draw(rand, k, j % 2 == 0)
            if spec:
                yield spec
    # The example: P - C = -2e308 overflows; the near root is 1e308, the far 3e308.
    for normalize in (True, False):
        yield case("sphere (1e308, 0, 0) of radius 1e308 from (-1e308, 0, 0): one hit at 1e308",
                   (-1e308, 0.0, 0.0), (1.0, 0.0, 0.0), (1e308, 0.0, 0.0), 1e308, normalize)
        yield case("origin inside a sphere of radius 1.5e308, 1.2e308 from its center",
                   (-1e308, 0.0, 0.0), (0.0, 1.0, 0.0), (2e307, 0.0, 0.0), 1.5e308, normalize)
        yield case("P - C overflows along a diagonal", (-1e308, -1e308, 0.0),
                   (1.0, 1.0, 0.0), (8e307, 8e307, 0.0), 1e308, normalize)
    for r in (5e-324, 1e-320, 2.0 ** -1022, 1e-310):
        for normalize in (True, False):
            yield case(f"subnormal-range radius {r!r} at the origin, ray from 3r away",
                       (3 * r, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 0.0), r, normalize)
        yield case(f"radius {r!r} 1 away, hit head-on (its chord below one ulp of 1)",
                   (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), r)


@family("merged-roots", "two distinct exact roots that round to the same t: a unit "
        "sphere 2^30 away (merged at binary32) and 2^60 away (merged at binary64 too) "
        "along each axis, answered as one intersection (decision 1), never (2, t, t)")
def merged_roots():
    for k in (30, 60):
        for axis in range(3):
            C = tuple(2.0 ** k if i == axis else 0.0 for i in range(3))
            D = tuple(1.0 if i == axis else 0.0 for i in range(3))
            # half a radius off the axis: the merged point is not the center itself
            P = tuple(0.5 if i == (axis + 1) % 3 else 0.0 for i in range(3))
            yield case(f"unit sphere 2^{k} along axis {axis}, the ray r/2 off its center: "
                       f"roots 2^{k} -+ sqrt(3)/2", P, D, C, 1.0)


@family("range-binary32", "binary32 spheres whose P - C overflows binary32 (P and C "
        "halved first, chapter 5): the near root 2^127 is a hit, the far one past the "
        "largest binary32 is not (decision 10)")
def range_binary32():
    top = 2.0 ** 127
    for normalize in (True, False):
        for axis in range(3):
            e = tuple(1.0 if i == axis else 0.0 for i in range(3))
            yield case(f"sphere of radius 2^127 at 2^127 e{axis}, from -2^127 e{axis}",
                       scale(e, -top), e, scale(e, top), top, normalize)
        yield case("P - C overflows along a diagonal", (-top, -top, 0.0), (1.0, 1.0, 0.0),
                   (top, top, 0.0), top, normalize)

"""The plane: Plane(d, N).intersection(Ray(P, D, normalize)), X.N + d = 0 — families, exact t, cases.

The exact intersection: with the inputs as integers at a common exponent
E <= 0, P.N + d and D.N carry the factor 2**(2E) once d is scaled up by
2**-E, so

    t_raw = -(p.n + d 2**-E) / (dv.n),     t = t_raw |D| for a unit direction,

a rational, or a rational times sqrt(D.D).  D.N = 0 is no hit (decisions 8
and the lab), even when the ray lies in the plane.

The tolerance: g(t) = (P + D t).N + d, so dg/dt = D.N, dg/dP_i = N_i,
dg/dD_i = t N_i, dg/dN_i = X_i and dg/dd = 1:

    kappa = (sum_i |N_i| (|P_i| + |t D_i|) + sum_i |X_i N_i| + |d|) / |D.N|.

When |D.N| is within its own perturbation K u sum_i |D_i N_i| (both factors
move) the ray may be judged parallel or not, and a hit anywhere beyond
(|n| - dn)/(|m| + dm) is acceptable (n = P.N + d, m = D.N).
"""
import math
from dataclasses import dataclass

from ..precision import BINARY32, PRECISIONS, is_binary32
from .exact import Value, common_scale
from .family import (BulkDraw, Choice, Coin, Comment, Draw, Exponent, Exponents, Family, Spec,
                     add, f32, ray_tree, registrar, scale, unit, v32)
from .exactness import plane_exact, zero_root_certain_plane
from .outcomes import exact_only, root_outcomes
from .tolerance import K, direction_used, widen

FAMILIES = {}
family = registrar(FAMILIES, "plane")


# ---- the families ----------------------------------------------------------

def case(comment, P, D, N, d, normalize=True, flags=()):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "N": N, "d": d}, tuple(flags))


@family("lab-examples", "the floor y = 0 hit from above, missed from below, and "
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


# The draw_* functions draw one case of a family from `rand`, for the family's committed
# schedule and for fresh cases (fresh.py) alike (family.Draw).
def draw_random(rand, comment):
    N = v32(scale(unit(rand), 10 ** rand.uniform(-1, 1)))
    d = f32(rand.uniform(-10, 10))
    P = v32(rand.uniform(-10, 10) for _ in range(3))
    D = v32(unit(rand))
    return case(comment, P, D, N, d, rand.random() < 0.5)


def bulk_random(bits):
    """The bulk draw (family.BulkDraw; sphere_families.bulk_random's model): words 0-2 N's
    direction, 3 its scale (bits 0-2) and normalize (bit 31), 4 d, 5-7 P, 8-10 D."""
    s = bits.power(3, 0, -4, 8)
    N = bits.vector(bits.binary32(bits.uniform(i, -1, 1)) * s for i in range(3))
    N = bits.nonzero(N, (0.0, s, 0.0))
    d = bits.binary32(bits.uniform(4, -10, 10))
    P = bits.vector(bits.binary32(bits.uniform(5 + i, -10, 10)) for i in range(3))
    D = bits.vector(bits.binary32(bits.uniform(8 + i, -1, 1)) for i in range(3))
    return case("random case, bulk draw", P, bits.nonzero(D, (1.0, 0.0, 0.0)), N, d,
                bits.bit(3, 31))


@family("random", "well-conditioned random cases: unit-ish N, d in [-10, 10], P in "
        "[-10, 10]^3, D uniform, normalize 50/50",
        Draw(draw_random, Comment("random case")),
        fresh="as the committed family: unit-ish N, d in [-10, 10], P in [-10, 10]^3, D "
              "uniform, normalize 50/50",
        bulk=BulkDraw("from the case's Philox bits: N uniform in [-1, 1]^3 on a 2^-24 grid times "
                      "2^e, e uniform in -4 ... 3; d, P binary32, uniform on a 2^-24 grid of "
                      "[-10, 10] and [-10, 10]^3; D uniform in [-1, 1]^3; normalize 50/50",
                      bulk_random))
def random_cases(rand, draw):
    for i in range(1500):
        yield draw(rand, f"random case {i}")


# ---- plane/beam: many rays at one plane, for peers that take a scene ----------------
# A renderer or a mesh library (Embree through trimesh) is given a scene, at a cost per
# scene; a plane is given to it as a mesh, which is that plane only if its corners lie
# exactly on it.  Each group of 2^16 consecutive serials (counter.GROUP_BITS) shares one
# plane, drawn from the group's stream, whose frame `beam_frame` gives exactly in binary32;
# each case is one ray at a point well inside the frame's quad.

def beam_frame(N, d):
    """(Q, a, b) of a plane/beam plane X.N + d = 0: Q = (-d/N0, 0, 0) on it, a = (N1, -N0, 0)
    and b = N x a across it — N's components small integers times one power of two, so every
    product here is exact, Q is the exact quotient, and each corner Q +- 2^i a +- 2^j b of a
    quad in it (i, j near the frame's scale) is a binary32 number exactly on the plane.
    Numbers or arrays alike (binary64 operations only)."""
    a = (N[1], -N[0], 0.0 * N[0])
    b = (N[1] * a[2] - N[2] * a[1], N[2] * a[0] - N[0] * a[2], N[0] * a[1] - N[1] * a[0])
    return (-d / N[0], 0.0 * N[0], 0.0 * N[0]), a, b


BEAM_NEAR_PARALLEL = 0.25
"""The share of a beam's rays near parallel to its plane: D.n-hat = h, |h| in 2^-k [1/2, 1),
k uniform in 3 ... 18 (the others k = 0)."""


def bulk_beam(bits):
    """The bulk draw of plane/beam.  The group's word 0: n0 = +-(1 ... 8) (bits 0-3), n1, n2
    in -8 ... 7 (bits 4-11), N = n 2^e with e in -4 ... 3 (bits 12-14), the scale 2^w, w in
    -3 ... 4 (bits 15-17), and Q = (c 2^w, 0, 0), c in -8 ... 7 (bits 18-21): d = -Q.N.  The
    case's words: 0, 1 the aim X = Q + 2^(w+2) (alpha a-hat + beta b-hat), alpha, beta in
    [-1, 1) (beam_frame's a, b made unit); 2, 3, 4 the direction D = u1 a-hat + u2 b-hat +
    h n-hat, u1, u2 in [-1, 1); 5 near parallel (BEAM_NEAR_PARALLEL); 6 its k (bits 0-3),
    the sign of h (bit 4), normalize (bit 5); 7 the aim's t, tau in 2^(w+2) [1/8, 1); 8 the
    aim behind the origin (20%, tau < 0): P = X - tau D rounded to binary32."""
    g = bits.shared()
    n0 = bits.where(g.bit(0, 3), -1.0, 1.0) * bits.number(g.field(0, 0, 3) + 1)
    n = (n0, bits.number(g.field(0, 4, 4) - 8), bits.number(g.field(0, 8, 4) - 8))
    e, w = g.field(0, 12, 3) - 4, g.field(0, 15, 3) - 3
    N = bits.vector(bits.scaled(x, e) for x in n)
    Qx = bits.scaled(bits.number(g.field(0, 18, 4) - 8), w)
    d = -(Qx * N[0])
    Q, a, b = beam_frame(N, d)
    a_hat, b_hat, n_hat = (_unit(bits, v) for v in (a, b, N))
    L = bits.scaled(1.0, w + 2)
    alpha, beta = bits.uniform(0, -1, 1), bits.uniform(1, -1, 1)
    X = [Q[i] + L * (alpha * a_hat[i] + beta * b_hat[i]) for i in range(3)]
    k = bits.where(bits.below(5, BEAM_NEAR_PARALLEL), bits.field(6, 0, 4) + 3, 0)
    h = bits.where(bits.bit(6, 4), -0.5, 0.5) * bits.scaled(1.0 + bits.unit(4), -k)
    u1, u2 = bits.uniform(2, -1, 1), bits.uniform(3, -1, 1)
    D = bits.vector(bits.binary32(u1 * a_hat[i] + u2 * b_hat[i] + h * n_hat[i])
                    for i in range(3))
    tau = bits.where(bits.below(8, 0.2), -L, L) * bits.uniform(7, 0.125, 1)
    P = bits.vector(bits.binary32(X[i] - tau * D[i]) for i in range(3))
    return case("beam case, bulk draw", P, D, N, d, bits.bit(6, 5))


def _unit(bits, v):
    """v / |v| in binary64 (a correctly rounded square root and divisions)."""
    length = bits.sqrt((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2])
    return tuple(x / length for x in v)


BULK_ONLY = {"beam": Family(
    "beam", "2^16 rays at each plane", lambda: iter(()),
    bulk=BulkDraw("from the group's Philox bits (2^16 consecutive serials a group), one plane: "
                  "N = n 2^e (n small integers, e uniform in -4 ... 3) through (c 2^w, 0, 0), w "
                  "uniform in -3 ... 4, with binary32 quads exactly on it; from the case's, a ray "
                  "at a point uniform in a square of half-side 2^(w+2) on it, t 2^(w+2) [1/8, 1) "
                  "before it (20% behind the origin), a quarter near parallel (D.n-hat down to "
                  "2^-19); normalize 50/50", bulk_beam))}
"""The plane's families that have a bulk draw and no committed cases (fresh.BULK lists them
after the others): no committed file names them."""


@family("near-parallel", "D.N = 1e-k (k = 1 ... 40 in binary32), the ray almost "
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


@family("ray-in-plane", "the ray lies in the plane (D.N = 0 exactly, origin on "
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


@family("parallel", "D.N = 0 exactly with the origin off the plane, on either side "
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


ORIGIN_PLANES = (((0.0, 1.0, 0.0), 1.0, (2.0, -1.0, 3.0)), ((3.0, 4.0, 0.0), -10.0, (2.0, 1.0, 5.0)),
                 ((1.0, 2.0, 2.0), 0.0, (2.0, -1.0, 0.0)), ((0.0, 0.0, 1e-3), 0.0, (5.0, -7.0, 0.0)))
"""(N, d, P) with P on the plane X.N + d = 0."""


def draw_origin_on_plane(rand, plane):
    """A random direction from the origin P on `plane` (N, d, P)."""
    N, d, P = plane
    return case("origin on the plane, random", P, v32(unit(rand)), N, d, rand.random() < 0.5)


@family("origin-on-plane", "the ray origin exactly on the plane: t = 0 is a hit "
        "(decision 2), whichever way the ray points",
        Draw(draw_origin_on_plane, Choice(ORIGIN_PLANES)),
        fresh="the ray origin exactly on one of the family's planes, a random direction")
def origin_on_plane(rand, draw):
    """Each plane of the draw's choice: along N, against it, two random directions."""
    planes, = draw.ranges
    for N, d, P in planes:
        for label, D in (("into N", N), ("against N", scale(N, -1)), ("random", unit(rand)),
                         ("random", unit(rand))):
            for normalize in (True, False):
                yield case(f"origin on the plane, {label}", P, v32(D), N, d, normalize)


def draw_far_plane(rand, k, normalize):
    """A random plane 1e{k} from the world origin, an oblique ray from near it at it."""
    u = unit(rand)
    return case(f"random plane 1e{k} away, oblique ray", (1.0, 2.0, 3.0),
                v32(add(scale(u, -1.0), unit(rand), 0.5)), v32(u), f32(10.0 ** k), normalize)


@family("far-plane", "the plane 1e0 ... 1e38 away (binary32), 1e40 ... 1e300 "
        "(binary64-range)",
        Draw(draw_far_plane, Exponent(0, 38), Coin()),
        fresh="a random plane 1e0 ... 1e38 away (exponent uniform), an oblique ray")
def far_plane(rand, draw):
    for k in range(0, 39):
        d = f32(10.0 ** k)
        yield case(f"plane z = -1e{k}, straight at it", (0.0, 0.0, 0.0), (0.0, 0.0, -1.0),
                   (0.0, 0.0, 1.0), d)
        yield draw(rand, k, k % 2 == 0)
    for k in range(40, 301, 20):
        yield case(f"plane z = -1e{k} (binary64 only)", (0.0, 0.0, 0.0), (0.0, 0.3, -1.0),
                   (0.0, 0.0, 1.0), 10.0 ** k)


def _non_unit_plane(rand, k):
    """(u, N, d, P): N = u 1e{k} (u unit), d = -3 |N|, P within 1 of the world origin."""
    s = 10.0 ** k
    u = v32(unit(rand))
    return u, v32(scale(u, s)), f32(-3.0 * s), v32(scale(unit(rand), 1.0))


def draw_non_unit_normal(rand, k, plane=None, normalize=None):
    """A ray at the plane `plane` (_non_unit_plane's; drawn if None) against u, perturbed."""
    u, N, d, P = plane or _non_unit_plane(rand, k)
    if normalize is None:
        normalize = rand.random() < 0.5
    return case(f"|N| about 1e{k}, d = -3 |N|", P, v32(add(scale(u, -1), unit(rand), 0.3)),
                N, d, normalize)


@family("non-unit-normal", "N of length 1e-18 ... 1e18 with d scaled alike: the same "
        "plane, the same t (decision 4)",
        Draw(draw_non_unit_normal, Exponent(-18, 18)),
        fresh="N of length 1e-18 ... 1e18 (exponent uniform) with d = -3 |N|")
def non_unit_normal(rand, draw):
    """One plane per k, a ray at it with normalize and one without."""
    for k in range(-18, 19, 2):
        plane = _non_unit_plane(rand, k)
        for normalize in (True, False):
            yield draw(rand, k, plane, normalize)


@family("direction-scale", "normalize=False with |D| = 1e-40 ... 1e38: t scales as "
        "1/|D| (and past binary32 range)")
def direction_scale():
    for k in range(-40, 39, 2):
        D = v32(scale((0.25, 0.5, -1.0), 10.0 ** k))
        if D != (0.0, 0.0, 0.0):
            yield case(f"|D| about 1e{k}", (0.0, 0.0, 3.0), D, (0.0, 0.0, 1.0), 0.0, False)


EXACT_PLANES = (((0.0, 1.0, 0.0), 1.0), ((0.0, 0.0, -2.0), 6.0), ((4.0, 0.0, 0.0), -0.5),
                ((0.0, 0.125, 0.0), 2.0 ** 40), ((3.0, 4.0, 0.0), -10.0))
"""(N, d) with small integer or power-of-two parts: every product and sum below is exact."""


def _on_exact_plane(N, d):
    """A point of the plane X.N + d = 0: along the axis of N's largest component."""
    i = max(range(3), key=lambda i: abs(N[i]))
    X = [2.0, -1.0, 3.0]
    X[i] = 0.0
    X[i] = -(d + sum(X[j] * N[j] for j in range(3))) / N[i]
    return tuple(X)


@family("exact-origin-on-plane", "the origin exactly on the plane (integer and "
        "power-of-two N and d), every intermediate exact: t = 0 is a hit (decision 2), "
        "whichever way the ray points")
def exact_origin_on_plane():
    for N, d in EXACT_PLANES:
        P = _on_exact_plane(N, d)
        for label, D in (("into N", N), ("against N", scale(N, -1)),
                         ("oblique", add(scale(N, -1), (1.0, 1.0, 1.0))), ("along z", (0.0, 0.0, 1.0))):
            # A unit direction is exact (dyadic) only along an axis: others stay raw.
            for normalize in (False, True) if sum(x != 0 for x in D) == 1 else (False,):
                yield case(f"origin on the plane, {label}", P, D, N, d, normalize)


@family("exact-tiny-t", "the plane exactly 2^-k (k = 14 ... 60) ahead along an axis, "
        "every intermediate exact: a tiny t is a hit — no epsilon cut-off such as t > 1e-4")
def exact_tiny_t():
    for k in (14, 17, 20, 30, 60):
        t = 2.0 ** -k
        for axis in range(3):
            N = tuple(1.0 if i == axis else 0.0 for i in range(3))
            for sgn in (1.0, -1.0):
                # P on the side N points to, t above the plane X_axis = -d (d = 16 t or 0).
                d = 0.0 if sgn > 0 else 16 * t
                P = tuple((t - d) if i == axis else 0.5 for i in range(3))
                D = scale(N, -1.0)
                yield case(f"plane 2^-{k} ahead, axis {axis}, d = {d!r}", P, D, N, d, sgn > 0)


def draw_range32_overflow(rand, k):
    """|D| and |N| about 1e{k}, normalize = 0: D.N about 1e{2k}."""
    u, w = unit(rand), unit(rand)
    N = v32(scale(u, 10.0 ** k))
    D = v32(scale(add(scale(u, -1.0), w, 0.4), 10.0 ** k))
    P = v32(scale(unit(rand), 10.0 ** (36 - k)))
    return case(f"|D|, |N| about 1e{k}: D.N about -1e{2 * k}", P, D, N,
                f32(10.0 ** (36 - k + k) * rand.uniform(-1, 1) / 10), False)


def draw_range32_subnormal(rand, k):
    """|N| about 1e-{k}, D.N about 1e-45: a binary32 subnormal."""
    u, w = unit(rand), unit(rand)
    N = v32(scale(u, 10.0 ** -k))
    D = v32(scale(add(scale(u, -1.0), w, 0.4), 10.0 ** -(45 - 2 * k) / 10 ** (-k)))
    D = v32(scale(D, 10.0 ** -k))
    P = v32(scale(unit(rand), 1.0))
    return case(f"|N| about 1e-{k}, D.N about 1e-{45 - k + k}: a subnormal D.N", P, D, N,
                f32(10.0 ** -k * rand.uniform(-3, 3)), False)


def draw_range32_far(rand, k):
    """P and N both 1e{k} along a random u: P.N about 1e{2k}."""
    u = unit(rand)
    N = v32(scale(u, 10.0 ** k))
    P = v32(scale(u, 10.0 ** k))
    return case(f"P.N about 1e{2 * k} (past binary32), d = 0", P, v32(scale(u, -1.0)), N, 0.0)


@family("range-binary32", "binary32 planes whose D.N overflows binary32 (normalize = 0 "
        "with |D| and |N| near 1e20 ... 1e30) or is an inexact binary32 subnormal (|D| |N| "
        "near 1e-40 ... 1e-45), and P.N past binary32's range: a binary32 implementation "
        "must scale (spec/04)",
        Draw(draw_range32_overflow, Exponent(20, 30)),
        Draw(draw_range32_subnormal, Exponent(20, 23)),
        Draw(draw_range32_far, Exponent(25, 35)),
        fresh="binary32 planes with D.N past binary32's range (|D|, |N| 1e20 ... 1e30), D.N a "
              "binary32 subnormal (|N| 1e-20 ... 1e-23), or P.N past the range (1e50 ... 1e70)")
def range_binary32(rand, overflow, subnormal, far):
    for k in (20, 22, 25, 30):
        for j in range(4):
            yield overflow(rand, k)
    for k in (20, 22, 23):
        for j in range(4):
            yield subnormal(rand, k)
    for k in (25, 30, 35):
        yield far(rand, k)


def draw_range_binary64(rand, k, normalize):
    """|P|, |N| (and a raw |D|) about 1e{k}, binary64."""
    u, w = unit(rand), unit(rand)
    N = scale(u, 10.0 ** k)
    P = scale(unit(rand), 10.0 ** k)
    D = add(scale(u, -1.0), w, 0.4)
    if not normalize:
        D = scale(D, 10.0 ** k)
    return case(f"|P|, |N| about 1e{k}, normalize={normalize}", P, D, N,
                10.0 ** k * rand.uniform(-1, 1), normalize)


@family("range-binary64", "binary64 planes past 1e154: P.N and D.N overflow or "
        "underflow binary64 (|P|, |N|, |D| up to 1e300 and down to 1e-300), with the "
        "issue's example Plane(0, (1e200, 0, 0)) hit at t = 1e200",
        Draw(draw_range_binary64, Exponents((160, 300), (-300, -160)), Coin()),
        fresh="binary64 planes with |P|, |N| 1e160 ... 1e300 or 1e-300 ... 1e-160 (exponent "
              "uniform)", wide=True)
def range_binary64(rand, draw):
    for normalize in (True, False):
        yield case("Plane(0, (1e200, 0, 0)) from (1e200, 0, 0) along -x: t = 1e200",
                   (1e200, 0.0, 0.0), (-1.0, 0.0, 0.0), (1e200, 0.0, 0.0), 0.0, normalize)
    for k in (160, 200, 250, 300, -160, -200, -250, -300):
        for j in range(4):
            yield draw(rand, k, j % 2 == 0)
    # t = 2^1023 / 2^-2 is past the largest binary64: no hit (decision 10), not inf
    yield case("Plane(-2^1023, (1, 0, 0)) from 0 along (2^-2, 0, 0), normalize=False: "
               "t = 2^1025 overflows", (0.0, 0.0, 0.0), (0.25, 0.0, 0.0), (1.0, 0.0, 0.0),
               -(2.0 ** 1023), False)


# ---- the exact t -----------------------------------------------------------

@dataclass
class PlaneSolution:
    t: float = None          # the rounded root (None when D.N = 0)
    raw: object = None       # exact t for the raw direction (exact.Value)
    valid: bool = False
    point: tuple = ()
    normal: tuple = ()
    num: int = 0             # p.n + d 2**-E  (scale 2**(2E))
    m: int = 0               # dv.n           (scale 2**(2E))
    a: int = 0               # dv.dv
    E: int = 0


def unit_normal(N):
    """N/|N|, each component rounded once."""
    ints, _ = common_scale(N)
    NN = sum(x * x for x in ints)
    return tuple(Value([(x, NN)], NN).to_float() for x in ints)


def solve_plane(P, D, N, d, normalize):
    ints, E = common_scale((*P, *D, *N, d))
    p, dv, nn, d0 = ints[0:3], ints[3:6], ints[6:9], ints[9]
    num = sum(p[i] * nn[i] for i in range(3)) + (d0 << -E)
    m = sum(dv[i] * nn[i] for i in range(3))
    a = sum(x * x for x in dv)
    sol = PlaneSolution(num=num, m=m, a=a, E=E, normal=unit_normal(N))
    if m == 0:
        return sol
    sol.raw = Value([(-num, 1)], m)
    if normalize:
        sol.t = Value([(-num, a)], m, E).to_float()
    else:
        sol.t = sol.raw.to_float()
    sol.valid = sol.raw.sign() >= 0 and sol.t < float("inf")
    # X = P + D t_raw = (p m - dv num) / m * 2**E
    sol.point = tuple(Value([(p[i] * m - dv[i] * num, 1)], m, E).to_float() for i in range(3))
    return sol


# ---- the case --------------------------------------------------------------

def plane_case(family, comment, P, D, normalize, N, d, flags=()):
    P, D, N, d = tuple(map(float, P)), tuple(map(float, D)), tuple(map(float, N)), float(d)
    sol = solve_plane(P, D, N, d, normalize)
    narrow = all(is_binary32(x) for x in (*P, *D, *N, d))
    Du = direction_used(D, normalize)
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        exact = plane_exact(P, D, N, d, normalize, precision)
        zero = zero_root_certain_plane(P, N, d, precision)
        results[precision.name] = _outcomes(sol, P, Du, N, d, normalize, precision, exact, zero)
    case_flags = [family, *flags] + ([] if narrow else ["binary64-range"])
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    hit = sol.valid
    return {
        "family": family, "flags": case_flags, "comment": comment,
        "input": input_tree({"P": P, "D": D, "normalize": normalize, "N": N, "d": d}),
        "expected": {"count": 1 if hit else 0, "t": [sol.t] if hit else [],
                     "points": [list(sol.point)] if hit else [],
                     "normals": [list(sol.normal)] if hit else []},
        "results": results,
    }


def _outcomes(sol, P, D, N, d, normalize, precision, exact_arithmetic=False, zero_certain=False):
    """The outcomes at one precision; with exact arithmetic (exactness.py) only the valid
    one; with P.N + d exactly 0 everywhere (`zero_certain`) a root at t = 0 always counts."""
    if exact_arithmetic:
        return exact_only(_rounded_outcomes(sol, P, D, N, d, normalize, precision, False))
    return _rounded_outcomes(sol, P, D, N, d, normalize, precision, True, zero_certain)


def _exponent(values):
    """The e with the largest finite |x| in [2**(e-1), 2**e); 0 if all are 0."""
    finite = [abs(x) for x in values if math.isfinite(x)]
    return math.frexp(max(finite))[1] if finite and max(finite) > 0 else 0


def _ldexp(x, e):
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.inf


def _rounded_outcomes(sol, P, D, N, d, normalize, precision, rounding, zero_certain=False):
    """The outcomes, with the tolerance formed in scaled units so that no product
    leaves binary64's range: N by 2**-eN, D by 2**-eD, lengths (P, X, d/2**eN)
    by 2**-eL, each sum then the exact scaled sum (within the normal range the
    scaling changes no bit of the result)."""
    Ku = K * precision.u
    eN, eD = _exponent(N), _exponent(D)
    eL = _exponent([*P, *sol.point, _ldexp(d, -eN)])
    Ns, Ds, Ps = ([math.ldexp(x, -e) for x in v] for v, e in ((N, eN), (D, eD), (P, eL)))
    ds = math.ldexp(d, -eN - eL)
    DN = sum(abs(Ds[i] * Ns[i]) for i in range(3))
    PN = sum(abs(Ps[i] * Ns[i]) for i in range(3))
    if sol.m == 0:
        m = 0.0
    elif normalize:
        m = Value([(sol.m, sol.a)], sol.a, sol.E - eN - eD).to_float()   # D.N, unit D, scaled
    else:
        m = Value([(sol.m, 1)], 1, 2 * sol.E - eN - eD).to_float()
    n = Value([(sol.num, 1)], 1, 2 * sol.E - eN - eL).to_float()       # P.N + d, scaled
    dm, dn = Ku * 2 * DN, Ku * (2 * PN + abs(ds))
    # Exact arithmetic computes the sign of D.N exactly: never near parallel then.
    near_parallel = rounding and abs(m) <= dm and dm > 0
    if sol.t is None and not near_parallel:
        # D_i N_i = 0 for every i: parallel under any componentwise perturbation.
        return root_outcomes([], [], precision)
    if near_parallel:
        t_min = max(0.0, (abs(n) - dn) / (abs(m) + dm)) if abs(n) > dn else 0.0
        t_min = _ldexp(t_min, eL - eD)
        far = [t_min * (1 - Ku) - precision.ulp(t_min), math.inf]
        exact = [(sol.valid and sol.t <= precision.max, far)] if sol.t is not None else []
        configs = [(("parallel-undecided",), []), (("parallel-undecided",), [far])]
        return root_outcomes(exact, configs, precision, zero_certain=zero_certain)
    t = sol.t
    if math.isfinite(t):
        ts = math.ldexp(t, eD - eL)
        Xs = [math.ldexp(x, -eL) for x in sol.point]
        kappa = (sum(abs(Ns[i]) * (abs(Ps[i]) + abs(ts * Ds[i])) for i in range(3))
                 + sum(abs(Xs[i] * Ns[i]) for i in range(3)) + abs(ds)) / abs(m)
        iv = widen(t, _ldexp(Ku * kappa, eL - eD) + precision.ulp(t))
    else:
        iv = [t, t]
    exact = [(sol.valid and t <= precision.max, iv)]
    return root_outcomes(exact, [((), [iv])], precision, zero_certain=zero_certain)


def input_tree(inputs):
    """The case's input tree of a Spec's inputs (numbers; or arrays, a bulk draw's)."""
    return {"ray": ray_tree(inputs), "plane": {"normal": [*inputs["N"]], "distance": inputs["d"]}}


def build(family, spec):
    """The case of one Spec of a plane family."""
    i = spec.inputs
    return plane_case(family, spec.comment, i["P"], i["D"], i["normalize"], i["N"], i["d"], spec.flags)

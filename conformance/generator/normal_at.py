"""normal_at: SceneObject.normal_at(X) — families, the exact unit normal, cases.

The sphere's normal is (X - C)/|X - C|, outward, for any point but the
center (there: an error naming the point); the plane's is N/|N| as given,
wherever X is, never flipped (decisions 3 and 4).  With the inputs as
integers at a common exponent, w = x - c and W = w.w are integers and
n_i = w_i sqrt(W) / W, rounded once (exact.Value).

The tolerance, per coordinate (spec/13 "The normal"): n = w/|w| has
dn = (I - n n^T) dw / |w|.  X and C are inputs, so w = X - C is one
subtraction per coordinate, computed with an error of at most u |w_j| (and
none where X_j and C_j are within a factor 2); the plane's w = N is exact.
So

    kappa_i = sum_j |delta_ij - n_i n_j| |w_j| / |w|  +  |n_i|,

the last term for the normalization's own rounding (a length and a
division, a few u of each coordinate).  The interval is n_i -+ (K u kappa_i
+ ulp(n_i)), clipped to [-1 - K u, 1 + K u]; a coordinate with X_i = C_i
(N_i = 0) is exactly 0 in any implementation and gets one ulp of 0, the
smallest subnormal.  The intervals
grade the direction; the length is graded on its own (the runner's
| |n| - 1 | <= K u, conformance/operations.py).
"""
import math

from ..precision import BINARY32, PRECISIONS, is_binary32
from .exact import Value, common_scale
from .family import (Comment, Draw, Exponent, Exponents, Fixed, Spec, f32, registrar, scale, unit,
                     v32)
from .plane import unit_normal
from .tolerance import K, widen

FAMILIES = {}
family = registrar(FAMILIES, "normal_at")


# ---- the families ----------------------------------------------------------

def on_sphere(comment, C, r, X, flags=()):
    return Spec(comment, {"object": {"sphere": {"center": list(map(float, C)), "radius": float(r)}},
                          "point": list(map(float, X))}, tuple(flags))


def on_plane(comment, N, d, X, flags=()):
    return Spec(comment, {"object": {"plane": {"normal": list(map(float, N)), "distance": float(d)}},
                          "point": list(map(float, X))}, tuple(flags))


AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
PYTHAGOREAN = ((3.0, 4.0, 0.0, 5.0), (0.0, -3.0, 4.0, 5.0), (1.0, 2.0, 2.0, 3.0),
               (2.0, -3.0, 6.0, 7.0), (-12.0, 0.0, 5.0, 13.0))


def _around(C, rand, length):
    """A point at `length` from C in a random direction (binary64)."""
    return tuple(C[i] + u for i, u in enumerate(scale(unit(rand), length)))


@family("axis", "points on the sphere along each signed axis (exact normals +-e_i, "
        "every other coordinate 0) and axis planes, at scales 2^-30 ... 2^30")
def axis():
    for j in (-30, -4, 0, 7, 30):
        s = 2.0 ** j
        C = (s, -2 * s, 0.5 * s)
        for e in AXES:
            for sgn in (1.0, -1.0):
                n = scale(e, sgn)
                yield on_sphere(f"sphere at scale 2^{j}, point along {n}", C, 3 * s,
                                tuple(C[i] + 3 * s * n[i] for i in range(3)))
                yield on_plane(f"axis plane N = {scale(n, s)}, d = 2^{j}", scale(n, s), s,
                               (1.0, 2.0, 3.0))


@family("pythagorean", "points C + (a, b, c) 2^j with a^2 + b^2 + c^2 a square: a "
        "rational normal such as (3, 4, 0)/5, not a binary number, rounded once")
def pythagorean():
    for a, b, c, r0 in PYTHAGOREAN:
        for j in (-20, 0, 20):
            s = 2.0 ** j
            for C in ((0.0, 0.0, 0.0), (1.0, -2.0, 3.0)):
                X = (C[0] + a * s, C[1] + b * s, C[2] + c * s)
                yield on_sphere(f"sphere through C + ({a}, {b}, {c}) 2^{j}", C, r0 * s, X)
            yield on_plane(f"plane N = ({a}, {b}, {c}) 2^{j}", (a * s, b * s, c * s), -r0 * s,
                           (0.0, 1.0, 0.0))


# The draw_* functions draw one case of a family from `rand` (None: drawn again), for the
# family's committed schedule and for fresh cases (fresh.py) alike (family.Draw).
def draw_non_unit_plane(rand, k):
    N = v32(scale(unit(rand), 10.0 ** k))
    return on_plane(f"|N| about 1e{k}", N, f32(10.0 ** k), v32(scale(unit(rand), 5.0)))


def draw_non_unit_plane64(rand, k):
    N = scale(unit(rand), 10.0 ** k)
    return on_plane(f"|N| about 1e{k} (binary64 only)", N, 1.0, scale(unit(rand), 5.0))


@family("non-unit-plane", "plane normals of length 1e-30 ... 1e30 (binary32) and "
        "1e-300 ... 1e300 (binary64-range), any point: N/|N| as given (decision 4)",
        Draw(draw_non_unit_plane, Exponent(-30, 30)),
        Draw(draw_non_unit_plane64, Exponent(-300, 300)),
        fresh="plane normals of length 1e-30 ... 1e30 (binary32) or 1e-300 ... 1e300 "
              "(binary64-range), exponent uniform", shares=(0.5, 0.5))
def non_unit_plane(rand, narrow, wide):
    for k in range(-30, 31, 6):
        yield narrow(rand, k)
    for k in range(-300, 301, 100):
        yield wide(rand, k)


def draw_magnitude(rand, k, wide):
    """A sphere of radius 1e{k} about 1e{k} from the world origin, a point 1e{k} from C:
    binary32 numbers, or binary64 ones if `wide`."""
    vec, num, label = (tuple, float, " (binary64 only)") if wide else (v32, f32, "")
    C = vec(scale(unit(rand), 10.0 ** k))
    X = vec(_around(C, rand, 10.0 ** k))
    if X != C:
        return on_sphere(f"|X - C| about 1e{k}{label}", C, num(10.0 ** k), X)
    return None


@family("magnitude", "sphere normals where X - C is huge or tiny: |X - C| near "
        "1e38 and 1e-40 (binary32, w.w leaves the range), 1e300 and 1e-300 (binary64-range)",
        Draw(draw_magnitude, Exponents((-320, -200), (200, 307)), Fixed(True)),
        Draw(draw_magnitude, Exponents((-44, -30), (20, 37)), Fixed(False)),
        fresh="|X - C| about 1e-44 ... 1e-30 or 1e20 ... 1e37 (binary32), or 1e-320 ... "
              "1e-200 or 1e200 ... 1e307 (binary64-range)", shares=(0.5, 0.5))
def magnitude(rand, wide, narrow):
    for ks, repeats, draw, binary64 in (((-44, -40, -30, 20, 30, 37), 3, narrow, False),
                                        ((-320, -310, -300, -200, 200, 300, 307), 2, wide, True)):
        for k in ks:
            for _ in range(repeats):
                spec = draw(rand, k, binary64)
                if spec:
                    yield spec


def draw_off_surface(rand, k):
    C = v32(scale(unit(rand), rand.uniform(0, 10)))
    r = f32(rand.uniform(0.5, 2))
    X = v32(_around(C, rand, r * 10.0 ** k))
    return on_sphere(f"X at 1e{k} radii from the center", C, r, X)


@family("off-surface", "points far outside (100 ... 1e6 radii) or deep inside "
        "(1e-6 ... 0.5 radii) the sphere: the normal of the concentric sphere through X",
        Draw(draw_off_surface, Exponent(-6, 6)),
        fresh="a point 1e-6 ... 1e6 radii (exponent uniform) from a random sphere's center")
def off_surface(rand, draw):
    for k in (-6, -3, -1, 2, 4, 6):
        for _ in range(4):
            yield draw(rand, k)


def draw_random_sphere(rand, comment):
    C = v32(rand.uniform(-10, 10) for _ in range(3))
    r = f32(10 ** rand.uniform(-1, 1))
    X = v32(_around(C, rand, r))
    return on_sphere(comment, C, r, X)


def draw_random_plane(rand, comment):
    return on_plane(comment, v32(scale(unit(rand), 10 ** rand.uniform(-1, 1))),
                    f32(rand.uniform(-10, 10)), v32(rand.uniform(-10, 10) for _ in range(3)))


@family("random", "points on random spheres (rounded to binary32) and random planes",
        Draw(draw_random_sphere, Comment("random case", "random sphere")),
        Draw(draw_random_plane, Comment("random case", "random plane")),
        fresh="as the committed family: a point on a random sphere or a random plane",
        shares=(0.5, 0.5))
def random_cases(rand, on_a_sphere, on_a_plane):
    for i in range(150):
        yield on_a_sphere(rand, f"random sphere {i}")
        yield on_a_plane(rand, f"random plane {i}")


@family("center", "the point is the sphere's center, where no normal exists: an error "
        "naming the point (chapter 5, 'The normal')")
def center():
    for C, r in (((0.0, 0.0, 0.0), 1.0), ((1.0, -2.0, 3.5), 0.25), ((1e30, 0.0, -1e-30), 1e10)):
        C = v32(C)
        yield on_sphere(f"the center {C}", C, f32(r), C)


# ---- the exact normal ------------------------------------------------------

def sphere_normal(C, X):
    """(X - C)/|X - C|, each coordinate rounded once; None at the center."""
    ints, _ = common_scale((*X, *C))
    w = [ints[i] - ints[i + 3] for i in range(3)]
    W = sum(x * x for x in w)
    if W == 0:
        return None
    return tuple(Value([(x, W)], W).to_float() for x in w)


def _kappa(n, spread, length):
    """kappa_i = sum_j |delta_ij - n_i n_j| spread_j / length + |n_i| (spread_j: how far w_j
    may move, in units of u: |w_j| for normal_at, the hit point's |P_j| + |D_j t| + 2 |C_j|
    at a scene hit)."""
    return [sum(abs((i == j) - n[i] * n[j]) * spread[j] for j in range(3)) / length + abs(n[i])
            for i in range(3)]


def _length(spread_vec):
    """|w| of a float vector without overflow (scaled by a power of two first)."""
    big = max(map(abs, spread_vec))
    if big == 0:
        return 0.0
    e = math.frexp(big)[1]
    return math.ldexp(math.hypot(*[math.ldexp(x, -e) for x in spread_vec]), e)


def clip_unit(intervals, precision):
    """Each coordinate interval clipped to [-1 - K u, 1 + K u]: no coordinate of a computed
    unit vector is further out, however wide its tolerance (an unbounded end becomes the
    bound).  The K u is the length's own room: v * (1/|v|) may give 1 + 1 ulp on an axis."""
    edge = 1.0 + K * precision.u
    return [[-edge if lo is None else max(lo, -edge), edge if hi is None else min(hi, edge)]
            for lo, hi in intervals]


def sphere_intervals(n, X, C, precision):
    """The per-coordinate intervals of the sphere normal n at the point X, clipped (clip_unit)."""
    w, length = _exact_difference(X, C)
    kappa = _kappa(n, [abs(x) for x in w], length)
    Ku = K * precision.u
    return clip_unit([widen(n[i], Ku * kappa[i] + precision.ulp(n[i])) for i in range(3)], precision)


def _exact_difference(X, C):
    """(X - C with each coordinate rounded once, |X - C| in binary64 to a few ulps), without
    overflow: from the exact integers."""
    ints, E = common_scale((*X, *C))
    w = [ints[i] - ints[i + 3] for i in range(3)]
    W = sum(x * x for x in w)
    return [Value([(x, 1)], 1, E).to_float() for x in w], Value([(1, W)], 1, E).to_float()


def plane_intervals(n, N, precision):
    Ku = K * precision.u
    kappa = _kappa(n, [abs(x) for x in N], _length(N))
    return clip_unit([widen(n[i], Ku * kappa[i] + precision.ulp(n[i])) for i in range(3)], precision)


# ---- the case --------------------------------------------------------------

POINT_ERROR = {"error": "invalid-argument", "argument": "point", "exception": "ValueError"}


def normal_case(family, comment, obj, X, flags=()):
    X = tuple(map(float, X))
    if "sphere" in obj:
        C, r = tuple(map(float, obj["sphere"]["center"])), float(obj["sphere"]["radius"])
        n = sphere_normal(C, X)
        numbers = (*C, r, *X)
    else:
        N, d = tuple(map(float, obj["plane"]["normal"])), float(obj["plane"]["distance"])
        n = unit_normal(N)
        numbers = (*N, d, *X)
    narrow = all(is_binary32(x) for x in numbers)
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        if n is None:
            results[precision.name] = [{"result": "valid", "error": True}]
        elif "sphere" in obj:
            results[precision.name] = [{"result": "valid",
                                        "normal": sphere_intervals(n, X, C, precision)}]
        else:
            results[precision.name] = [{"result": "valid",
                                        "normal": plane_intervals(n, N, precision)}]
    return {
        "family": family, "flags": [family, *flags] + ([] if narrow else ["binary64-range"]),
        "comment": comment,
        "input": {"object": obj, "point": list(X)},
        "expected": POINT_ERROR if n is None else {"normal": list(n)},
        "results": results,
    }


def build(family, spec):
    """The case of one Spec of a normal_at family."""
    i = spec.inputs
    return normal_case(family, spec.comment, i["object"], i["point"], spec.flags)


# ---- the normal at a scene's hit -------------------------------------------

def hit_normal_intervals(obj, P, Du, t_interval, exact, precision):
    """Per-coordinate intervals of the normal an implementation may give at a scene hit.

    The plane's is N/|N| wherever the hit is.  The sphere's is taken at the
    computed hit point P + D t, t anywhere in the outcome's interval: the
    normalized w/|w| at both ends, with the exact normal `exact` (None if the
    outcome is not the exact hit).  (X - C)/r is not a unit vector wherever
    the computed point is off the surface, and is not a conforming normal
    (spec/13, "The normal"): its coordinates are not among the candidates.  The hull is widened by K u kappa_i, the
    normal's conditioning at the point (as normal_at), by four binary64
    roundings of the evaluation here, and by one ulp; then clipped to [-1 - K u, 1 + K u]
    (the length is graded apart: the runner's | |n| - 1 | <= K u).
    """
    if "plane" in obj:
        N = tuple(map(float, obj["plane"]["normal"]))
        return plane_intervals(unit_normal(N), N, precision)
    C, r = tuple(map(float, obj["sphere"]["center"])), float(obj["sphere"]["radius"])
    ends = [b for b in t_interval if b is not None and math.isfinite(b)]
    if len(ends) != 2:
        return clip_unit([[None, None] for _ in range(3)], precision)
    candidates = [exact] if exact else []
    spread = [0.0, 0.0, 0.0]
    for t in ends:
        w = [P[i] + Du[i] * t - C[i] for i in range(3)]
        if not all(math.isfinite(x) for x in w):
            return clip_unit([[None, None] for _ in range(3)], precision)
        length = _length(w)
        if length > 0:
            candidates.append([x / length for x in w])
        spread = [max(spread[i], abs(P[i]) + abs(Du[i] * t) + 2 * abs(C[i])) for i in range(3)]
    if not candidates:            # w = 0 at both ends: no direction to grade
        return clip_unit([[None, None] for _ in range(3)], precision)
    n = exact or candidates[0]
    Ku = K * precision.u
    kappa = _kappa(n, spread, r)
    own = 4 * 2.0 ** -53 * sum(spread) / r
    out = []
    for i in range(3):
        lo, hi = min(c[i] for c in candidates), max(c[i] for c in candidates)
        half = Ku * kappa[i] + own + precision.ulp(max(abs(lo), abs(hi)))
        out.append([math.nextafter(lo - half, -math.inf), math.nextafter(hi + half, math.inf)])
    return clip_unit(out, precision)

"""point_at: Ray(P, D, normalize).point_at(t) — families, the exact point, cases.

The exact point, D exactly normalized when asked: with integers at a common
exponent E <= 0 and a = dv.dv, X_i = (p_i a + dv_i tt sqrt(a)) / a * 2**E for
a unit direction and X_i = (p_i 2**-E + dv_i tt) * 2**(2E) for the raw one.

The tolerance, per coordinate: dX_i/dP_i = 1, dX_i/dD_i = t, dX_i/dt = D_i:
kappa_i = |P_i| + 2 |D_i t| (the factor 2 counts t and D_i, each perturbed;
a unit direction is itself computed with error of a few u per component,
which the same term covers).
"""
from ..precision import BINARY32, PRECISIONS, is_binary32
from .exact import Value, common_scale
from .family import Coin, Comment, Draw, Exponent, Spec, f32, registrar, scale, unit, v32
from .tolerance import K, direction_used, widen

FAMILIES = {}
family = registrar(FAMILIES, "point_at")


# ---- the families ----------------------------------------------------------

def case(comment, P, D, t, normalize=True):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "t": t})


@family("lab-examples", "the lab's hit points (1,0,0) and (3,0,0)")
def lab_examples():
    yield case("the lab's first hit", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 1.0)
    yield case("the lab's second hit", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 3.0)
    yield case("t = 0 is the origin", (1.0, 2.0, 3.0), (0.0, 1.0, 0.0), 0.0)
    yield case("a direction of length 2, normalized", (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), 3.0)
    yield case("a direction of length 2, not normalized", (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), 3.0,
               False)


# The draw_* functions draw one case of a family from `rand`, for the family's committed
# schedule and for fresh cases (fresh.py) alike (family.Draw).
def draw_random(rand, comment):
    P = v32(rand.uniform(-10, 10) for _ in range(3))
    D = v32(scale(unit(rand), 10 ** rand.uniform(-2, 2)))
    t = f32(10 ** rand.uniform(-3, 3))
    return case(comment, P, D, t, rand.random() < 0.5)


@family("random", "P in [-10, 10]^3, D uniform times 10^[-2, 2], t log-uniform "
        "in [1e-3, 1e3], normalize 50/50",
        Draw(draw_random, Comment("random case")),
        fresh="as the committed family: P in [-10, 10]^3, D uniform times 10^[-2, 2], t "
              "log-uniform in [1e-3, 1e3], normalize 50/50")
def random_cases(rand, draw):
    for i in range(800):
        yield draw(rand, f"random case {i}")


def draw_far(rand, k, normalize):
    """The origin 1e{k} from the world origin, t log-uniform in [1e-3, 1e{k}]."""
    P = v32(scale(unit(rand), 10.0 ** k))
    t = f32(10 ** rand.uniform(-3, k))
    return case(f"origin 1e{k} away", P, v32(unit(rand)), t, normalize)


@family("far", "origin 1e5 ... 1e30 from the world origin, t from 1e-3 to 1e30",
        Draw(draw_far, Exponent(5, 30), Coin()),
        fresh="origin 1e5 ... 1e30 from the world origin (exponent uniform), t from 1e-3 to "
              "there")
def far(rand, draw):
    for k in range(5, 31, 5):
        for j in range(10):
            yield draw(rand, k, j % 2 == 0)


@family("zero-and-range", "t = -0 (the point at t = 0, like t = 0), coordinates that "
        "are exactly 0 (one ulp of 0: the smallest subnormal), and points past the largest "
        "binary32 (an error at binary32, a point at binary64)")
def zero_and_range():
    for normalize in (True, False):
        yield case("t = -0 is t = 0", (1.0, -2.0, 3.0), (0.0, 2.0, 0.0), -0.0, normalize)
        yield case("coordinates exactly 0", (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), 1.0, normalize)
        yield case("x exactly 0 from a cancelling sum", (3.0, 0.0, 0.0), (-3.0, 4.0, 0.0), 5.0,
                   normalize)
    yield case("P + D t past 3.4e38", (f32(3e38), 0.0, 0.0), (1.0, 0.0, 0.0), f32(1e38))
    yield case("D t past 3.4e38 (normalize=False)", (0.0, 0.0, 0.0), (0.0, f32(-1e30), 0.0),
               f32(1e10), False)
    yield case("t itself 3e38, the point at -3e38 - 3e38", (f32(-3e38), 0.0, 0.0),
               (-1.0, 0.0, 0.0), f32(3e38))


# ---- the exact point -------------------------------------------------------

def point_at(P, D, t, normalize):
    ints, E = common_scale((*P, *D, t))
    p, dv, tt = ints[0:3], ints[3:6], ints[6]
    if normalize:
        a = sum(x * x for x in dv)
        return tuple(Value([(p[i] * a, 1), (dv[i] * tt, a)], a, E).to_float() for i in range(3))
    return tuple(Value([((p[i] << -E) + dv[i] * tt, 1)], 1, 2 * E).to_float() for i in range(3))


# ---- the case --------------------------------------------------------------

def point_case(family, comment, P, D, normalize, t, flags=()):
    P, D, t = tuple(map(float, P)), tuple(map(float, D)), float(t)
    X = point_at(P, D, t, normalize)
    narrow = all(is_binary32(x) for x in (*P, *D, t))
    Du = direction_used(D, normalize)
    results = {}
    for precision in PRECISIONS:
        if precision is BINARY32 and not narrow:
            continue
        Ku = K * precision.u
        point = [widen(X[i], Ku * (abs(P[i]) + 2 * abs(Du[i] * t)) + precision.ulp(X[i]))
                 for i in range(3)]
        results[precision.name] = _outcomes(point, precision)
    return {
        "family": family, "flags": [family, *flags] + ([] if narrow else ["binary64-range"]),
        "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "t": t},
        "expected": {"point": list(X)},
        "results": results,
    }


def _outcomes(point, precision):
    """The point, or an error where a coordinate is past the largest finite number of the
    precision (spec/09); both where the interval straddles it (`binary32-overflow`)."""
    beyond = [max(-iv[1], iv[0]) > precision.max for iv in point]
    straddles = [not b and max(abs(iv[0]), abs(iv[1])) > precision.max for iv, b in zip(point, beyond)]
    if any(beyond):
        return [{"result": "valid", "error": True}]
    clipped = [[max(iv[0], -precision.max), min(iv[1], precision.max)] for iv in point]
    valid = {"result": "valid", "point": clipped}
    if any(straddles):
        flag = "binary32-overflow" if precision is BINARY32 else "t-overflow"
        return [valid, {"result": "acceptable", "error": True, "flags": [flag]}]
    return [valid]


def build(family, spec):
    """The case of one Spec of a point_at family."""
    i = spec.inputs
    return point_case(family, spec.comment, i["P"], i["D"], i["normalize"], i["t"], spec.flags)

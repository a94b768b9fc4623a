"""The sphere's exact roots: Sphere(C, r).intersections(Ray(P, D, normalize)), rounded once.

With the inputs as integers at a common exponent E (exact.common_scale),
f = P - C, and the quarter-discriminant form of the lab's quadratic,

    a t^2 + 2 b t + c = 0,   a = D.D,  b = f.D,  c = f.f - r^2,
    discrim = b^2 - a c,     t = (-b -+ sqrt(discrim)) / a,

every quantity is an integer (all three coefficients carry the same factor
2**(2E), which cancels in t).  The hit points and normals are linear in t,
so each is (alpha + beta sqrt(discrim)) / delta; the t of the normalized
direction is t |D| = (-b sqrt(a) -+ sqrt(discrim a)) / a * 2**E.  Each is
rounded once (exact.Value).

This is the part-by-part definition; sphere_fast.py computes the same
numbers in one pass, and its comments cite the functions here.
"""
from dataclasses import dataclass, field
from math import isqrt

from .exact import Value, common_scale, divide


@dataclass
class Root:
    """One real root of the quadratic, exact sign and rounded values."""
    t: float                 # the root, rounded once (t of the ray as given)
    exact: tuple             # (b, s, discrim, a): t_raw = (-b + s sqrt(discrim)) / a
    valid: bool              # t >= 0 exactly and finite in binary64
    point: tuple = ()        # P + D t, rounded once per coordinate
    normal: tuple = ()       # (X - C) / r, likewise

    @property
    def raw(self):
        """The exact root for the raw direction, as an exact.Value (scene ties)."""
        b, s, discrim, a = self.exact
        return Value([(-b, 1), (s, discrim)], a)


@dataclass
class SphereSolution:
    roots: list              # the real roots in increasing order (0, 1 or 2)
    discrim_sign: int
    # Integers kept for the tolerance model (tolerance.py):
    a: int = 0
    b: int = 0
    discrim: int = 0
    E: int = 0
    scaled: dict = field(default_factory=dict)

    @property
    def valid(self):
        return [root for root in self.roots if root.valid]


def solve_sphere(P, D, C, r, normalize, with_points=True, fast=True):
    """The exact SphereSolution of the ray P + D t and the sphere (C, r).

    fast=False rounds every value by the general path alone (exact.Value), so
    the tests can check the two paths against each other."""
    ints, E = common_scale((*P, *D, *C, r))
    p, d, cc, rr = ints[0:3], ints[3:6], ints[6:9], ints[9]
    f = [p[i] - cc[i] for i in range(3)]
    a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2]
    c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - rr * rr
    discrim = b * b - a * c
    solution = SphereSolution([], (discrim > 0) - (discrim < 0), a, b, discrim, E,
                              {"p": p, "d": d, "f": f, "r": rr})
    if discrim < 0:
        return solution
    branches = (0,) if discrim == 0 else (-1, 1)
    bracket = _sqrt_bracket(discrim) if with_points and discrim > 0 and fast else None
    quick_roots = fast_roots(a, b, c, discrim, normalize, E) if discrim > 0 and fast \
        else (None, None)
    for s, quick in zip(branches, quick_roots):
        root = Root(0.0, (b, s, discrim, a), False)
        if quick is not None:
            t, nonneg = quick
        else:
            raw = root.raw
            nonneg = raw.sign() >= 0
            t = (Value([(-b, a), (s, discrim * a)], a, E) if normalize else raw).to_float()
        root.t, root.valid = t, nonneg and t < float("inf")
        if with_points:
            # X = P + D t_raw = (p a - d b + s d sqrt(discrim)) / a * 2**E, and
            # the normal (X - C)/r = (f a - d b + s d sqrt(discrim)) / (a r).
            root.point = tuple(linear_surd(p[i] * a - d[i] * b, s * d[i], bracket, a, E, discrim)
                               for i in range(3))
            root.normal = tuple(linear_surd(f[i] * a - d[i] * b, s * d[i], bracket, a * rr, 0, discrim)
                                for i in range(3))
        solution.roots.append(root)
    return solution


def _sqrt_bracket(discrim):
    """(k, S, S_hi): S <= sqrt(discrim) 2**k <= S_hi, S_hi - S <= 1, about 2**64 <= S."""
    k = max(0, 64 - discrim.bit_length() // 2)
    S = isqrt(discrim << 2 * k)
    return k, S, S + (S * S != discrim << 2 * k)


def linear_surd(alpha, beta, bracket, delta, shift, discrim):
    """(alpha + beta sqrt(discrim)) / delta * 2**shift, rounded once.

    The bracket gives the value within |beta| / (delta 2**k); if both ends
    round alike that is the answer, otherwise (a coordinate that nearly
    cancels to 0, or a rounding boundary inside) exact.Value decides.
    """
    if bracket is not None and beta:
        k, S, S_hi = bracket
        lo, hi = (alpha << k) + beta * S, (alpha << k) + beta * S_hi
        if lo > hi:
            lo, hi = hi, lo
        x = divide(lo, delta << k, shift)
        if x == divide(hi, delta << k, shift):
            return x
    return Value([(alpha, 1), (beta, discrim)], delta, shift).to_float()


def fast_roots(a, b, c, discrim, normalize, E):
    """[(t, t >= 0) or None for the smaller and the larger root], without cancellation.

    q = -(b + sign(b) sqrt(discrim)) never cancels; the roots are q/a and c/q
    (Vieta), times sqrt(a) 2**E for the unit direction.  With
    S = isqrt(discrim 4**k), |q| 2**k lies in [|b| 2**k + S, |b| 2**k + S + 1]
    and sqrt(a) 2**k in [A, A + 1], A = isqrt(a 4**k), so each root lies in an
    interval whose ends are quotients of integers.  If both ends round to the
    same float, so does the root (rounding is monotone); otherwise that root is
    left to the general path (exact.Value), which settles ties exactly.  The
    signs are exact: q has the sign of -b (negative when b = 0), c/q that of c q.
    """
    k = max(0, 66 - max(abs(b).bit_length(), (discrim.bit_length() + 1) // 2))
    if normalize:
        k = max(k, 66 - (a.bit_length() + 1) // 2)
    S = isqrt(discrim << 2 * k)
    q_lo = (abs(b) << k) + S
    q_hi = q_lo + (S * S != discrim << 2 * k)
    q_sign = -1 if b >= 0 else 1
    c_abs = abs(c)
    if normalize:
        A = isqrt(a << 2 * k)
        A_hi = A + (A * A != a << 2 * k)
        big = _same(q_lo * A, a << 2 * k, q_hi * A_hi, a << 2 * k, E)
        small = _same(c_abs * A, q_hi, c_abs * A_hi, q_lo, E) if c else 0.0
    else:
        big = _same(q_lo, a << k, q_hi, a << k, 0)
        small = _same(c_abs << k, q_hi, c_abs << k, q_lo, 0) if c else 0.0
    s_small = q_sign * ((c > 0) - (c < 0))
    big = None if big is None else (q_sign * big + 0.0, q_sign > 0)
    small = None if small is None else (s_small * small + 0.0, s_small >= 0)
    # q/a is (-b - sqrt(discrim))/a, the smaller root, exactly when b >= 0.
    return [big, small] if b >= 0 else [small, big]


def _same(n_lo, d_lo, n_hi, d_hi, shift):
    """The float both n_lo/d_lo and n_hi/d_hi (times 2**shift) round to, or None."""
    lo = divide(n_lo, d_lo, shift)
    return lo if lo == divide(n_hi, d_hi, shift) else None


def sphere_roots(P, D, C, r, normalize):
    """(count, t1, t2) with the lab's conventions, exact and rounded once: the
    expected answer alone, without points, normals or tolerances (the generator
    benchmark's first method, bench/generator.py).  The same arithmetic as solve_sphere."""
    ints, E = common_scale((*P, *D, *C, r))
    p0, p1, p2, d0, d1, d2, c0, c1, c2, rr = ints
    f0, f1, f2 = p0 - c0, p1 - c1, p2 - c2
    a = d0 * d0 + d1 * d1 + d2 * d2
    b = f0 * d0 + f1 * d1 + f2 * d2
    c = f0 * f0 + f1 * f1 + f2 * f2 - rr * rr
    discrim = b * b - a * c
    if discrim < 0:
        return 0, -1.0, -1.0
    if discrim == 0:
        raw = Value([(-b, 1)], a)
        found = [((Value([(-b, a)], a, E) if normalize else raw).to_float(), raw.sign() >= 0)]
    else:
        found = fast_roots(a, b, c, discrim, normalize, E)
        for j, s in enumerate((-1, 1)):
            if found[j] is None:
                raw = Value([(-b, 1), (s, discrim)], a)
                t = (Value([(-b, a), (s, discrim * a)], a, E) if normalize else raw).to_float()
                found[j] = (t, raw.sign() >= 0)
    valid = [t for t, nonneg in found if nonneg and t < float("inf")]
    return len(valid), valid[0] if valid else -1.0, valid[1] if len(valid) > 1 else -1.0

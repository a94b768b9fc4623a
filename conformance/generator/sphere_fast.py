"""The whole sphere case in one pass: roots, points, normals, tolerances, outcomes, flags.

sphere.py defines each part of a case on its own — the exact solution
(solve_sphere), the conditioning (SphereConditioning), the outcomes at each
precision (_outcomes, outcomes.root_outcomes) and the `exact` and zero-root
checks (exactness.py) — and each part re-derives what it needs.  This
module computes the very same numbers, bit for bit, in one pass over the
case's integers, sharing what the parts have in common:

* one bracket of sqrt(discrim), S <= sqrt(discrim) 2**k <= S_hi, serves
  both roots, the six coordinates of each root's point and normal, and the
  tolerance's r / |w.D|; one bracket of sqrt(a) serves the unit
  direction's t, f.Dhat and r / |w.D| of a unit direction; one of
  sqrt(a h^2 a) the impact parameter h / r.  Every value is rounded once as
  in exact.py: a quotient of integers by one `int / int` (correctly
  rounded), a surd by the two ends of its bracket, and where those two
  round differently (a rounding boundary inside the bracket, about one
  value in 2**60) by exact.Value itself;
* the binary64 arithmetic of the tolerance model (tolerance.py,
  SphereConditioning) is done once per case, not once per precision: only
  the final products by K u differ between binary32 and binary64, and
  each is the same operation on the same operands as there;
* the `exact` flag is ruled out by necessary conditions on integers the
  solver has already formed (exactness.sphere_exact_possible), so the
  rational arithmetic of exactness.py runs only on the rare case that
  passes them; the root at t = 0 is certain only where c = 0;
* the outcomes are built directly where no perturbation can change them
  (the valid outcome alone) and, near tangency, from the shape that
  outcomes.root_outcomes gives for the same statuses (see _near).  Every
  other arrangement is handed to root_outcomes itself.

A case the pass does not cover — a zero discriminant, a root past
binary64's range, a quotient that overflows — returns None, and sphere.py
builds it the general way.  tests/test_sphere_fast.py compares the two on
random and adversarial inputs.
"""
import math
from math import frexp, hypot, isqrt, ldexp, nextafter, sqrt, ulp
from struct import Struct

from ..precision import BINARY32, BINARY64, to_binary32, ulp32
from .exact import Value
from .exactness import sphere_exact, sphere_exact_possible, zero_root_certain_sphere
from .outcomes import EITHER, IN, OUT, exact_only, root_outcomes
from .tolerance import K, approx_unit

INF = math.inf
_BINARY32_INPUTS = Struct("<10f")   # the ten inputs as binary32: unchanged iff each is one



def _ulp32(x):
    """precision.ulp32(x): where x is normal at binary32 (and finite), 2**(e - 24) is
    binary64's ulp 2**(e - 53) times 2**29, exactly."""
    return ulp(x) * 536870912.0 if 2.0 ** -125 <= abs(x) < INF else ulp32(x)


# Per precision graded: the precision, K u, its largest finite number, its ulp (the
# largest K u first).
_WIDE = ((BINARY64, K * BINARY64.u, BINARY64.max, ulp),)
_NARROW = ((BINARY32, K * BINARY32.u, BINARY32.max, _ulp32),) + _WIDE


def whole_case(P, D, C, r, normalize):
    """(expected, results, narrow) of Sphere(C, r).intersections(Ray(P, D, normalize)),
    exactly as sphere.py's general path gives them, or None where that path must decide."""
    inputs = (*P, *D, *C, r)
    try:
        narrow = _BINARY32_INPUTS.unpack(_BINARY32_INPUTS.pack(*inputs)) == inputs
    except OverflowError:
        narrow = False
    try:
        return _whole_case(P, D, C, r, normalize, inputs, narrow)
    except OverflowError:
        return None               # a quotient past binary64's range: the general path's divide()


def _whole_case(P, D, C, r, normalize, inputs, narrow):
    # ---- the integers (exact.common_scale, solve_sphere) ----
    ratios = [x.as_integer_ratio() for x in inputs]
    den = max([q for _, q in ratios])
    E = 1 - den.bit_length()
    p0, p1, p2, d0, d1, d2, c0, c1, c2, rr = [n * (den // q) for n, q in ratios]
    f0, f1, f2 = p0 - c0, p1 - c1, p2 - c2
    a = d0 * d0 + d1 * d1 + d2 * d2
    b = f0 * d0 + f1 * d1 + f2 * d2
    ff = f0 * f0 + f1 * f1 + f2 * f2
    c = ff - rr * rr
    discrim = b * b - a * c
    if discrim == 0 or rr <= 0:
        return None               # tangent: one root, -b/a (the general path)
    h2a = a * ff - b * b          # a h^2 a / a: h^2 = f.f - b^2 / a, the impact parameter
    # sqrt(a) 2**kA in [A, A_hi]: the unit direction's t and r/|w.D|, and f.Dhat (below,
    # where it is needed)
    kA = max(0, 67 - (a.bit_length() >> 1))
    if normalize:
        A = isqrt(a << 2 * kA)
        A_hi = A + (A * A != a << 2 * kA)
    else:
        A = None

    # ---- the roots (sphere._fast_roots, one bracket for everything after) ----
    roots = []                    # [t, sign s of sqrt(discrim), valid, normal, point]
    if discrim > 0:
        k = max(0, 67 - (discrim.bit_length() >> 1))   # S >= 2**66: q and each surd to 2**-64
        R = discrim << 2 * k
        S = isqrt(R)
        step = S * S != R         # S_hi = S + step
        # q = -(b + sign(b) sqrt(discrim)) never cancels: |q| 2**k in [q_lo, q_lo + step]
        q_lo = (abs(b) << k) + S
        q_hi = q_lo + step
        c_abs = abs(c)
        if normalize:             # t = t_raw sqrt(a) 2**E
            den_big = a << (k + kA - E)
            big = q_lo * A / den_big
            if big != q_hi * A_hi / den_big:
                big = None
            if c:
                small = (c_abs * A << k) / (q_hi << (kA - E))
                if small != (c_abs * A_hi << k) / (q_lo << (kA - E)):
                    small = None
            else:
                small = 0.0
        else:
            big = q_lo / (a << k)
            if big != q_hi / (a << k):
                big = None
            if c:
                small = (c_abs << k) / q_hi
                if small != (c_abs << k) / q_lo:
                    small = None
            else:
                small = 0.0
        q_sign = -1 if b >= 0 else 1              # q has the sign of -b
        s_small = q_sign * ((c > 0) - (c < 0))    # c/q that of c q
        # q/a = (-b - sqrt(discrim))/a is the smaller root exactly when b >= 0
        for s, t, sign in ((-1, big, q_sign), (1, small, s_small)) if b >= 0 else \
                ((-1, small, s_small), (1, big, q_sign)):
            if t is None:         # a rounding boundary inside the bracket: exactly
                t = (Value([(-b, a), (s, discrim * a)], a, E) if normalize
                     else Value([(-b, 1), (s, discrim)], a)).to_float()
            else:
                t = sign * t + 0.0
            if t == INF or t == -INF:
                return None       # past binary64's range (decision 10): the general path
            roots.append([t, s, sign >= 0, None, None])

        # ---- points and normals: (alpha_i + s d_i sqrt(discrim)) / delta, rounded once ----
        db0, db1, db2 = d0 * b, d1 * b, d2 * b
        alpha_p = (p0 * a - db0, p1 * a - db1, p2 * a - db2)        # X = P + D t_raw
        alpha_n = (f0 * a - db0, f1 * a - db1, f2 * a - db2)        # (X - C) / r
        ap0, ap1, ap2 = alpha_p[0] << k, alpha_p[1] << k, alpha_p[2] << k
        an0, an1, an2 = alpha_n[0] << k, alpha_n[1] << k, alpha_n[2] << k
        dS0, dS1, dS2 = d0 * S, d1 * S, d2 * S
        M_p, M_n, a_r = a << (k - E), a * rr << k, a * rr
        for root in roots:
            # the numerator times 2**k lies between alpha_i 2**k + s d_i S and that + s d_i step
            if root[1] < 0:
                sd = (-d0, -d1, -d2)
                root[3] = _round3((an0 - dS0, an1 - dS1, an2 - dS2), sd, step, M_n,
                                  alpha_n, a_r, 0, discrim)
                if root[2]:
                    root[4] = _round3((ap0 - dS0, ap1 - dS1, ap2 - dS2), sd, step, M_p,
                                      alpha_p, a, E, discrim)
            else:
                sd = (d0, d1, d2)
                root[3] = _round3((an0 + dS0, an1 + dS1, an2 + dS2), sd, step, M_n,
                                  alpha_n, a_r, 0, discrim)
                if root[2]:
                    root[4] = _round3((ap0 + dS0, ap1 + dS1, ap2 + dS2), sd, step, M_p,
                                      alpha_p, a, E, discrim)
    else:
        S = step = k = 0

    # ---- the conditioning (sphere.SphereConditioning, once for both precisions) ----
    # Scalings by 2**-e and 2**-eS: math.ldexp there, products by the power of two here,
    # the same correctly rounded result wherever that power is a normal number.
    D0, D1, D2 = D
    P0, P1, P2 = P
    C0, C1, C2 = C
    e = frexp(max(abs(D0), abs(D1), abs(D2)))[1]
    eS = frexp(max(abs(P0), abs(P1), abs(P2), abs(C0), abs(C1), abs(C2), r))[1]
    if not (-1000 < e < 1000 and -1000 < eS < 1000):
        return None               # near the ends of binary64's range: the general path
    down, up = ldexp(1.0, -e), ldexp(1.0, e)
    length = hypot(D0 * down, D1 * down, D2 * down) * up            # scaled_length(D)
    Dh0, Dh1, Dh2 = D0 / length, D1 / length, D2 / length
    Du0, Du1, Du2 = (abs(Dh0), abs(Dh1), abs(Dh2)) if normalize else (abs(D0), abs(D1), abs(D2))
    down, up = ldexp(1.0, -eS), ldexp(1.0, eS)
    rs = r * down
    PC0 = abs(P0) * down + abs(C0) * down
    PC1 = abs(P1) * down + abs(C1) * down
    PC2 = abs(P2) * down + abs(C2) * down
    # tangency_slack's cond (scaled by 2**-eS) = rs + S1 + |fD| S2, the same sums in the
    # same order, fD = f.Dhat 2**-eS
    ac0 = sqrt(max(0.0, 1.0 - Dh0 * Dh0))
    ac1 = sqrt(max(0.0, 1.0 - Dh1 * Dh1))
    ac2 = sqrt(max(0.0, 1.0 - Dh2 * Dh2))
    S1 = PC0 * ac0 + PC1 * ac1 + PC2 * ac2
    S2 = abs(Dh0) * ac0 + abs(Dh1) * ac1 + abs(Dh2) * ac2
    # Near tangency where |r - h| / r rs = |gap_rel| rs <= delta = K u cond, gap_rel =
    # discrim / (a r^2) / (1 + h/r).  A hit has h < r, so h/r rounds to at most 1 and
    # |gap_rel| >= g0 / 2; and |fD| <= |f| 2**-eS <= sum_i PC_i, that sum rounded up
    # (five roundings, each relative 2**-53 or absolute below 2**-1074).  Rounding is
    # monotone, so where g0 / 2 rs > K u cond at that bound and the largest K u graded,
    # the case is off tangency at every precision, without h or f.Dhat.
    g0 = discrim / (a * rr * rr) + 0.0
    precisions = _NARROW if narrow else _WIDE
    Ku_max = precisions[0][1]
    apart = discrim > 0 and g0 * 0.5 * rs > Ku_max * (
        rs + S1 + ((PC0 + PC1 + PC2) * (1 + 2.0 ** -48) + 2.0 ** -1000) * S2)
    if not apart:
        if A is None:
            A = isqrt(a << 2 * kA)
            A_hi = A + (A * A != a << 2 * kA)
        # f.Dhat scaled: b sqrt(a) / a 2**(E - eS)
        fD = _quotient(b * A, b * A_hi, a << kA, E - eS) if b else 0.0
        if fD is None:
            fD = Value([(b, a)], a, E - eS).to_float()
        cond = rs + S1 + abs(fD) * S2
        if discrim > 0 and g0 * 0.5 * rs > Ku_max * cond:
            gap = INF             # as above, with f.Dhat itself
        else:
            # h / r = sqrt(h2a a) / (a r)
            RH = h2a * a
            kH = max(0, 67 - (RH.bit_length() >> 1))
            H = isqrt(RH << 2 * kH)
            H_hi = H + (H * H != RH << 2 * kH)
            h_rel = _quotient(H, H_hi, a * rr << kH, 0) if RH else 0.0
            if h_rel is None:
                h_rel = Value([(1, RH)], a * rr).to_float()
            gap = abs(g0 / (1.0 + h_rel)) * rs
    if roots:
        # r / |w.D|: r sqrt(a discrim) / discrim (unit direction), r sqrt(discrim) / discrim
        # 2**(eS - E) (raw), from the brackets of sqrt(a) and sqrt(discrim)
        if normalize:
            ratio = _quotient(rr * A * S, rr * A_hi * (S + step), discrim << (k + kA), 0)
            if ratio is None:
                ratio = Value([(rr, a * discrim)], discrim).to_float()
        else:
            ratio = _quotient(rr * S, rr * (S + step), discrim << k, eS - E)
            if ratio is None:
                ratio = Value([(rr, discrim)], discrim, eS - E).to_float()
        for root in roots:
            t = abs(root[0])
            n0, n1, n2 = root[3]
            # half_width's s, without K u: sum_i |n_i| (PC_i + t |Du_i| 2**-eS) + rs, each
            # product t |Du_i| formed first where finite (_scaled_product)
            p0, p1, p2 = t * Du0, t * Du1, t * Du2
            s = (abs(n0) * (PC0 + (p0 * down if p0 != INF else t * down * Du0))
                 + abs(n1) * (PC1 + (p1 * down if p1 != INF else t * down * Du1))
                 + abs(n2) * (PC2 + (p2 * down if p2 != INF else t * down * Du2))) + rs
            root.append(ratio * s)                                 # root[5]

    # ---- the outcomes at each precision (sphere._outcomes) ----
    exact_possible = not (discrim > 0 and step) and sphere_exact_possible(
        a, discrim, h2a, normalize, not step)
    results = {}
    lhat = None
    for precision, Ku, top, ulp_p in precisions:
        if apart or gap > Ku * cond:
            # Off tangency: each root's interval t -+ (K u kappa + ulp(t)), rounded outward
            # (tolerance.widen).  Where each root is certainly in or out, the one
            # configuration is the exact one with no flag, and root_outcomes lists the
            # valid outcome alone, unless it keeps both counts of two close valid roots;
            # that, and the rest, it decides itself.  (An interval in [0, top] holds a
            # t > 0, so its root is valid; one out of it, t < 0 or t > top, is not; two
            # valid roots that merge are within an ulp of the precision of each other, and
            # each interval is an ulp wide at least, so they are close.)
            intervals = []
            valid_roots = []
            simple = True
            for root in roots:
                t = root[0]
                half = Ku * root[5]
                if normalize:
                    half *= up                  # ldexp_inf
                half += ulp_p(t)
                if t == 0:
                    intervals.append([-half, half])
                    simple = False              # may be counted or not
                    continue
                lo, hi = nextafter(t - half, -INF), nextafter(t + half, INF)
                intervals.append([lo, hi])
                if lo >= 0 and hi <= top:
                    valid_roots.append([lo, hi])    # clipped: the interval itself
                elif not (hi < 0 or lo > top):
                    simple = False              # may be counted or not
            if simple and (len(valid_roots) < 2 or _disjoint(*valid_roots)):
                outcomes = [{"result": "valid", "count": len(valid_roots), "t": valid_roots}]
            else:
                ok = [root[2] and root[0] <= top for root in roots]
                outcomes = root_outcomes(list(zip(ok, intervals)), [((), intervals)], precision,
                                         _merged(roots, ok, precision),
                                         c == 0 and zero_root_certain_sphere(P, C, r, precision))
        else:
            # near tangency: every root within W (SphereConditioning.widened_roots)
            if lhat is None:
                lhat = approx_unit(alpha_n) if roots else approx_unit(
                    [f0 * a - b * d0, f1 * a - b * d1, f2 * a - b * d2])
            delta = Ku * cond
            h = h_rel * rs
            chord = sqrt((rs + h + delta) * (max(rs - h, 0.0) + delta))
            cond_tc = ((abs(Dh0) * PC0 + abs(Dh1) * PC1 + abs(Dh2) * PC2)
                       + h * (abs(lhat[0]) * abs(Dh0) + abs(lhat[1]) * abs(Dh1)
                              + abs(lhat[2]) * abs(Dh2)))
            lo = (-fD - chord - Ku * cond_tc) * up         # ldexp_inf: +-inf past the range
            hi = (-fD + chord + Ku * cond_tc) * up
            if not normalize:
                lo, hi = lo / length, hi / length
                lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
            ok = [root[2] and root[0] <= top for root in roots]
            outcomes = _near([lo - ulp_p(lo), hi + ulp_p(hi)], len(roots), ok, precision,
                             _merged(roots, ok, precision),
                             c == 0 and zero_root_certain_sphere(P, C, r, precision))
        if exact_possible and sphere_exact(P, D, C, r, normalize, precision):
            outcomes = exact_only(outcomes)
        results[precision.name] = outcomes

    valid = [root for root in roots if root[2]]
    if len(valid) == 2 and valid[0][0] == valid[1][0]:
        valid = valid[:1]              # one point: one intersection (decision 1)
    expected = {"count": len(valid), "t": [root[0] for root in valid],
                "points": [list(root[4]) for root in valid],
                "normals": [list(root[3]) for root in valid]}
    return expected, results, narrow


def _round3(N, sd, step, M, alpha, delta, shift, discrim):
    """The three (alpha_i + sd_i sqrt(discrim)) / delta * 2**shift, each rounded once.

    N_i is the numerator's low end, scaled by 2**k, sd_i step the width of its
    bracket and M = delta 2**(k - shift) (exact.divide's folding of 2**shift).
    Both ends rounding alike decide a coordinate (rounding is monotone);
    otherwise exact.Value does, as sphere._linear.  + 0.0: exact.divide's +0 for
    a result that underflows to -0.
    """
    x0, x1, x2 = N[0] / M, N[1] / M, N[2] / M
    if step:
        if x0 != (N[0] + sd[0]) / M:
            x0 = Value([(alpha[0], 1), (sd[0], discrim)], delta, shift).to_float()
        if x1 != (N[1] + sd[1]) / M:
            x1 = Value([(alpha[1], 1), (sd[1], discrim)], delta, shift).to_float()
        if x2 != (N[2] + sd[2]) / M:
            x2 = Value([(alpha[2], 1), (sd[2], discrim)], delta, shift).to_float()
    return [x0 + 0.0, x1 + 0.0, x2 + 0.0]


def _quotient(n_lo, n_hi, d, shift):
    """n / d * 2**shift rounded once (exact.divide), for any n between n_lo and n_hi: the
    value both ends round to, or None where they differ (the caller's exact.Value decides)."""
    if shift >= 0:
        x = (n_lo << shift) / d + 0.0
        return x if n_hi == n_lo or x == (n_hi << shift) / d + 0.0 else None
    x = n_lo / (d << -shift) + 0.0
    return x if n_hi == n_lo or x == n_hi / (d << -shift) + 0.0 else None


def _merged(roots, ok, precision):
    """sphere._outcomes' `merged`: two valid roots that round to one number at the precision.

    0 <= t0 <= t1 round to one binary32 only if t1 - t0 <= ulp32(t1) (1 + 2**-23), at
    most 2**-23 t1 (1 + 2**-23) + 2**-149: the test below has room for its own rounding,
    and spares the binary32 roundings of two roots far apart."""
    if len(roots) != 2 or not (ok[0] and ok[1]):
        return False
    t0, t1 = roots[0][0], roots[1][0]
    return t0 == t1 or (precision is BINARY32 and t1 - t0 <= t1 * 2.0 ** -21 + 2.0 ** -147
                        and to_binary32(t0) == to_binary32(t1))


def _disjoint(u, v):
    """root_outcomes' test for close roots, on two kept intervals sorted by their start."""
    if v[0] < u[0]:
        u, v = v, u
    return u[1] < v[0]


# The outcomes near tangency, by shape.  There every configuration (the exact roots, no
# root, one root, two) holds copies of one interval W, so what root_outcomes makes of
# them depends on W only through its status, whether it holds 0, and whether its
# clipped ends are in order; each outcome's t is then that many copies of W clipped.
# The shape (count, flags) of each outcome is taken from root_outcomes the first time a
# shape is met, and reused.
_NEAR_SHAPES = {}


def _near(W, n_roots, ok, precision, merged, zero_certain):
    top = precision.max
    lo, hi = W
    status = IN if lo >= 0 and hi <= top else OUT if hi < 0 or lo > top else EITHER
    clipped = [max(lo, 0.0), min(hi, top)]
    key = (precision.name, n_roots, tuple(ok), merged, zero_certain, status, lo < 0 <= hi,
           clipped[0] <= clipped[1])
    shape = _NEAR_SHAPES.get(key)
    if shape is None:
        exact = [(o, W) for o in ok]
        configurations = [((), [W] * n_roots)] + [(("near-tangent",), [W] * j) for j in (0, 1, 2)]
        outcomes = root_outcomes(exact, configurations, precision, merged, zero_certain)
        _NEAR_SHAPES[key] = [(o["count"], o.get("flags")) for o in outcomes]
        return outcomes
    (count, _), *rest = shape
    outcomes = [{"result": "valid", "count": count, "t": [clipped[:] for _ in range(count)]}]
    for count, flags in rest:
        outcomes.append({"result": "acceptable", "count": count,
                         "t": [clipped[:] for _ in range(count)], "flags": list(flags)})
    return outcomes

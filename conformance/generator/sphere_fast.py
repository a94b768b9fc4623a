"""The whole sphere case in one pass: roots, points, normals, tolerances, outcomes, flags.

sphere.py defines each part of a case on its own — the exact solution
(sphere_exact.solve_sphere), the conditioning (sphere_tolerance.
SphereConditioning), the outcomes at each precision (sphere_tolerance.
sphere_outcomes, outcomes.root_outcomes) and the `exact` and zero-root
checks (exactness.py) — and each part re-derives what it needs.  This
module computes the very same numbers, bit for bit, in one pass over the
case's integers, sharing what the parts have in common:

* the inputs as integers at two powers of two, one for P, C and r and
  one for D, so that a = D.D, b = f.D and discrim stay as short as the
  inputs allow (t_raw carries the ratio of the two);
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
  sphere_tolerance.SphereConditioning) is done once per case, not once
  per precision: only the final products by K u differ between binary32
  and binary64, and each is the same operation on the same operands as
  there, in the same order (that order is part of the format: spec/13,
  "The bounds' arithmetic"); whether the case is near tangency is settled
  by bounds where they can settle it, and h, f.Dhat and Dhat are formed
  only where they cannot;
* the `exact` flag is ruled out by necessary conditions on integers the
  solver has already formed (exactness.sphere_exact_possible), so the
  rational arithmetic of exactness.py runs only on the rare case that
  passes them; the root at t = 0 is certain only where c = 0;
* the outcomes are built directly where no perturbation can change them
  (the valid outcome alone) and, near tangency, from the shape that
  outcomes.root_outcomes gives for the same statuses (see _near).  Every
  other arrangement is handed to root_outcomes itself.

A case the pass does not cover — a zero discriminant, a root or a
quotient past binary64's range, inputs near the ends of that range (a
scaling by a power of two that is not a normal number) — returns None, and
sphere.py builds it part by part.  tests/test_sphere_fast.py compares the
two on random and adversarial inputs.
"""
import math
from math import floor, frexp, hypot, isqrt, ldexp, nextafter, sqrt, ulp
from struct import Struct

from ..precision import BINARY32, BINARY64, ulp32
from .exact import Value
from .exactness import sphere_exact, sphere_exact_possible, zero_root_certain_sphere
from .outcomes import EITHER, IN, OUT, exact_only, root_outcomes
from .tolerance import K, approx_unit, unit_direction

INF = math.inf
_BINARY32_INPUTS = Struct("<10f")   # the ten inputs as binary32: unchanged iff each is one
_BINARY32 = Struct("<f")


# Per precision graded: the precision, K u, its largest finite number, whether binary32
# (the largest K u first).
_WIDE = ((BINARY64, K * BINARY64.u, BINARY64.max, False),)
_NARROW = ((BINARY32, K * BINARY32.u, BINARY32.max, True),) + _WIDE


def whole_case(P, D, C, r, normalize):
    """(expected, results, narrow, flags) of Sphere(C, r).intersections(Ray(P, D, normalize)),
    exactly as sphere.py's general path gives them (flags: those of the outcomes), or None
    where that path must decide."""
    inputs = (*P, *D, *C, r)
    try:
        narrow = _BINARY32_INPUTS.unpack(_BINARY32_INPUTS.pack(*inputs)) == inputs
    except OverflowError:
        narrow = False
    try:
        return _whole_case(P, D, C, r, normalize, narrow)
    except OverflowError:
        return None               # a quotient past binary64's range: the general path's divide()


def _whole_case(P, D, C, r, normalize, narrow):
    # ---- the integers (sphere_exact.solve_sphere) ----
    # P, C and r as integers times 2**E, D times 2**Ed: a p-bit number of magnitude below
    # 2**e is a multiple of 2**(e - p), so the least e - p over the nonzero ones will do
    # (p = 24 for binary32 inputs, 53 for binary64; E <= 0).  solve_sphere brings all ten
    # to one exponent; D's own keeps a, b and discrim short when |D| is far from r.  Each
    # value below is a ratio in which those powers of two cancel, or are carried
    # exactly: t_raw = (-b -+ sqrt(discrim)) / a 2**(E - Ed), the rest as with one scale.
    # Each x 2**-E is then an integer (2**-E past binary64's range: the general path).
    P0, P1, P2 = P
    D0, D1, D2 = D
    C0, C1, C2 = C
    aP0, aP1, aP2, aC0, aC1, aC2 = abs(P0), abs(P1), abs(P2), abs(C0), abs(C1), abs(C2)
    bits = 24 if narrow else 53
    # (a zero stands aside as inf; all zero, frexp(inf) is (inf, 0) and the integers are
    # zero, which the general path takes: rr = 0 or discrim = 0)
    E = frexp(min(aP0 or INF, aP1 or INF, aP2 or INF, aC0 or INF, aC1 or INF, aC2 or INF,
                  r or INF))[1] - bits
    if E > 0:
        E = 0
    aD0, aD1, aD2 = abs(D0), abs(D1), abs(D2)
    Ed = frexp(min(aD0 or INF, aD1 or INF, aD2 or INF))[1] - bits
    scale, scale_d = 2.0 ** -E, 2.0 ** -Ed
    # (each product an integer-valued float: math.floor converts it, as int() would, and
    # at half the cost)
    p0, p1, p2 = floor(P0 * scale), floor(P1 * scale), floor(P2 * scale)
    c0, c1, c2, rr = floor(C0 * scale), floor(C1 * scale), floor(C2 * scale), floor(r * scale)
    d0, d1, d2 = floor(D0 * scale_d), floor(D1 * scale_d), floor(D2 * scale_d)
    f0, f1, f2 = p0 - c0, p1 - c1, p2 - c2
    a = d0 * d0 + d1 * d1 + d2 * d2
    b = f0 * d0 + f1 * d1 + f2 * d2
    ff = f0 * f0 + f1 * f1 + f2 * f2
    c = ff - rr * rr
    discrim = b * b - a * c
    if discrim == 0 or rr <= 0:
        return None               # tangent: one root, -b/a (the general path)
    ar = a * rr
    # sqrt(a) 2**kA in [A, A_hi]: the unit direction's t and r/|w.D|, and f.Dhat (below,
    # where it is needed)
    kA = 67 - (a.bit_length() >> 1)
    if kA < 0:
        kA = 0
    if normalize:
        aA = a << 2 * kA
        A = isqrt(aA)
        A_hi = A + (A * A != aA)
    else:
        A = None

    # ---- the roots (sphere_exact.fast_roots, one bracket for everything after) ----
    step = 0
    if discrim > 0:
        k = 67 - (discrim.bit_length() >> 1)   # S >= 2**66: q and each surd to 2**-64
        if k < 0:
            k = 0
        R = discrim << 2 * k
        S = isqrt(R)
        step = S * S != R         # S <= sqrt(discrim) 2**k <= S + step
        # q = -(b + sign(b) sqrt(discrim)) never cancels: |q| 2**k in [q_lo, q_lo + step];
        # the roots are q/a and c/q (Vieta), times sqrt(a) 2**E for the unit direction
        q_lo = (abs(b) << k) + S
        q_hi = q_lo + step
        c_abs = abs(c)
        if normalize:
            den = a << (k + kA - E)
            big = q_lo * A / den
            if big != q_hi * A_hi / den:
                big = _root(b, discrim, a, E, normalize, b < 0)
            if c:
                small = (c_abs * A << k) / (q_hi << (kA - E))
                if small != (c_abs * A_hi << k) / (q_lo << (kA - E)):
                    small = _root(b, discrim, a, E, normalize, b >= 0)
            else:
                small = 0.0
        else:                     # t = t_raw 2**(E - Ed)
            up_shift, down_shift = (E - Ed, 0) if E > Ed else (0, Ed - E)
            den = a << (k + down_shift)
            big = (q_lo << up_shift) / den
            if big != (q_hi << up_shift) / den:
                big = _root(b, discrim, a, E - Ed, normalize, b < 0)
            if c:
                small = (c_abs << (k + up_shift)) / (q_hi << down_shift)
                if small != (c_abs << (k + up_shift)) / (q_lo << down_shift):
                    small = _root(b, discrim, a, E - Ed, normalize, b >= 0)
            else:
                small = 0.0
        # q has the sign of -b, c/q that of c q (signs exact; + 0.0: no -0 root); q/a =
        # (-b - sqrt(discrim))/a is the smaller root t1 exactly when b >= 0
        if b >= 0:
            t1, t2 = -big, -small if c > 0 else small
            valid1, valid2 = False, c <= 0
        else:
            t1, t2 = -small if c < 0 else small, big
            valid1, valid2 = c >= 0, True
        t1 += 0.0
        t2 += 0.0
        if abs(t1) == INF or abs(t2) == INF:
            return None           # past binary64's range (decision 10): the general path

        # ---- points and normals: (alpha_i -+ d_i sqrt(discrim)) / delta, rounded once ----
        # The normal (X - C)/r = (f a - d b -+ d sqrt(discrim)) / (a r) and the point
        # X = P + D t_raw = (p a - d b -+ d sqrt(discrim)) / a 2**E, six coordinates per
        # root from one bracket: times 2**k, the numerator lies between alpha_i 2**k -+
        # d_i S and that -+ d_i step.  Where both ends round alike that is the value
        # (rounding is monotone), otherwise exact.Value decides (sphere_exact.linear_surd); + 0.0
        # as exact.divide's for a result that underflows to -0.
        ak, bk = a << k, b << k   # alpha_i 2**k = f_i a 2**k - d_i b 2**k
        db0, db1, db2 = d0 * bk, d1 * bk, d2 * bk
        N0, N1, N2 = f0 * ak - db0, f1 * ak - db1, f2 * ak - db2
        N3, N4, N5 = p0 * ak - db0, p1 * ak - db1, p2 * ak - db2
        dS0, dS1, dS2 = d0 * S, d1 * S, d2 * S
        M_n, M_p = ar << k, a << (k - E)
        y1 = [(N0 - dS0) / M_n, (N1 - dS1) / M_n, (N2 - dS2) / M_n,
              (N3 - dS0) / M_p, (N4 - dS1) / M_p, (N5 - dS2) / M_p]
        y2 = [(N0 + dS0) / M_n, (N1 + dS1) / M_n, (N2 + dS2) / M_n,
              (N3 + dS0) / M_p, (N4 + dS1) / M_p, (N5 + dS2) / M_p]
        if step:
            dS0, dS1, dS2 = dS0 + d0, dS1 + d1, dS2 + d2
            z1 = [(N0 - dS0) / M_n, (N1 - dS1) / M_n, (N2 - dS2) / M_n,
                  (N3 - dS0) / M_p, (N4 - dS1) / M_p, (N5 - dS2) / M_p]
            if y1 != z1:
                y1 = _exactly(y1, z1, (N0, N1, N2, N3, N4, N5), (-d0, -d1, -d2), discrim, a,
                              rr, E, k)
            z2 = [(N0 + dS0) / M_n, (N1 + dS1) / M_n, (N2 + dS2) / M_n,
                  (N3 + dS0) / M_p, (N4 + dS1) / M_p, (N5 + dS2) / M_p]
            if y2 != z2:
                y2 = _exactly(y2, z2, (N0, N1, N2, N3, N4, N5), (d0, d1, d2), discrim, a,
                              rr, E, k)
        if 0.0 in y1:
            y1 = [v + 0.0 for v in y1]
        if 0.0 in y2:
            y2 = [v + 0.0 for v in y2]
        normal1, point1, normal2, point2 = y1[:3], y1[3:], y2[:3], y2[3:]

    # ---- the conditioning (sphere_tolerance.SphereConditioning, once for both precisions) ----
    # Scalings by 2**-e and 2**-eS: math.ldexp there, products by the power of two here,
    # the same correctly rounded result wherever that power is a normal number.
    eS = frexp(max(aP0, aP1, aP2, aC0, aC1, aC2, r))[1]
    if not -1000 < eS < 1000:
        return None               # near the ends of binary64's range: the general path
    if normalize:
        if not -1000 < frexp(max(aD0, aD1, aD2))[1] < 1000:
            return None           # |D| near the ends of binary64's range: the general path
        length, Dh0, Dh1, Dh2 = unit_direction(D0, D1, D2)
        aDh0, aDh1, aDh2 = abs(Dh0), abs(Dh1), abs(Dh2)
    down, up = ldexp(1.0, -eS), ldexp(1.0, eS)
    rs = r * down
    if rs < 2.0 ** -1022:
        return None               # r 2**-eS not a normal number: the general path decides
    PC0, PC1, PC2 = aP0 * down + aC0 * down, aP1 * down + aC1 * down, aP2 * down + aC2 * down
    # Near tangency where |r - h| / r rs = |gap_rel| rs <= delta = K u cond, gap_rel =
    # discrim / (a r^2) / (1 + h/r), cond = rs + S1 + |fD| S2 (tangency_slack, scaled by
    # 2**-eS; fD = f.Dhat 2**-eS, S1 = sum_i PC_i across_i, S2 = sum_i |Dhat_i| across_i).
    # A hit has h < r, so h/r rounds to at most 1 and |gap_rel| >= g0 / 2; across_i <= 1;
    # |fD| <= |f| 2**-eS <= sum_i PC_i, that sum rounded up (five roundings, each
    # relative 2**-53 or absolute below 2**-1074); and sum_i |Dhat_i| <= sqrt(3), rounded
    # up with room for the roundings of Dhat (each Dhat_i within 2**-51 of D_i/|D|).
    # Rounding is monotone, so where g0 / 2 rs > K u cond with those bounds and the
    # largest K u graded, the case is off tangency at every precision, and neither h,
    # nor f.Dhat, nor cond is needed — nor Dhat, for a raw direction.
    g0 = discrim / (ar * rr) + 0.0
    precisions = _NARROW if narrow else _WIDE
    Ku_max = precisions[0][1]
    PCs = PC0 + PC1 + PC2
    apart = discrim > 0 and g0 * 0.5 * rs > Ku_max * (
        rs + PCs + (PCs * (1 + 2.0 ** -48) + 2.0 ** -1000) * 1.7320508075689)
    if not apart:
        if not normalize:
            if not -1000 < frexp(max(aD0, aD1, aD2))[1] < 1000:
                return None
            length, Dh0, Dh1, Dh2 = unit_direction(D0, D1, D2)
            aDh0, aDh1, aDh2 = abs(Dh0), abs(Dh1), abs(Dh2)
        # sqrt(1 - Dhat_i^2), the hypot of the other two (tangency_slack)
        ac0, ac1, ac2 = hypot(Dh1, Dh2), hypot(Dh0, Dh2), hypot(Dh0, Dh1)
        if A is None:
            aA = a << 2 * kA
            A = isqrt(aA)
            A_hi = A + (A * A != aA)
        # f.Dhat scaled: b sqrt(a) / a 2**(E - eS)
        fD = _quotient(b * A, b * A_hi, a << kA, E - eS) if b else 0.0
        if fD is None:
            fD = Value([(b, a)], a, E - eS).to_float()
        cond = (rs + (PC0 * ac0 + PC1 * ac1 + PC2 * ac2)
                + abs(fD) * (aDh0 * ac0 + aDh1 * ac1 + aDh2 * ac2))
        if discrim > 0 and g0 * 0.5 * rs > Ku_max * cond:
            gap = INF             # as above, with cond itself
        else:
            # h / r = sqrt(h2a a) / (a r), h2a = a f.f - b^2 (h^2 = f.f - b^2 / a)
            RH = (a * ff - b * b) * a
            kH = 67 - (RH.bit_length() >> 1)
            if kH < 0:
                kH = 0
            RHk = RH << 2 * kH
            H = isqrt(RHk)
            H_hi = H + (H * H != RHk)
            h_rel = _quotient(H, H_hi, ar << kH, 0) if RH else 0.0
            if h_rel is None:
                h_rel = Value([(1, RH)], ar).to_float()
            gap = abs(g0 / (1.0 + h_rel)) * rs
    if discrim > 0:
        # r / |w.D|: r sqrt(a discrim) / discrim (unit direction), r sqrt(discrim) / discrim
        # 2**(eD - Ed) (raw; the half-width times 2**(eS - eD) last, SphereConditioning.
        # half_width), from the brackets of sqrt(a) and sqrt(discrim)
        if normalize:
            ratio = _quotient(rr * A * S, rr * A_hi * (S + step), discrim << (k + kA), 0)
            if ratio is None:
                ratio = Value([(rr, a * discrim)], discrim).to_float()
            Du0, Du1, Du2 = aDh0, aDh1, aDh2
            up_half = up
        else:
            eD = frexp(max(aD0, aD1, aD2))[1]
            if not -1022 <= eS - eD <= 1023:
                return None       # 2**(eS - eD) not a normal number: the general path
            ratio = _quotient(rr * S, rr * (S + step), discrim << k, eD - Ed)
            if ratio is None:
                ratio = Value([(rr, discrim)], discrim, eD - Ed).to_float()
            up_half = ldexp(1.0, eS - eD)
            Du0, Du1, Du2 = aD0, aD1, aD2
        # half_width without K u: ratio (sum_i |n_i| (PC_i + |t| |Du_i| 2**-eS) + rs), each
        # product |t| |Du_i| formed first where finite (_scaled_product); and the ulps of
        # each root, binary64's and binary32's (precision.ulp32: binary64's 2**(e - 53)
        # times 2**29 where t is normal at binary32)
        T1, T2 = abs(t1), abs(t2)
        Du_max = Du0 if Du0 > Du1 else Du1
        if (T1 if T1 > T2 else T2) * (Du_max if Du_max > Du2 else Du2) < INF:
            # no product t |Du_i| overflows
            n0, n1, n2 = normal1
            X1 = ratio * ((abs(n0) * (PC0 + T1 * Du0 * down) + abs(n1) * (PC1 + T1 * Du1 * down)
                           + abs(n2) * (PC2 + T1 * Du2 * down)) + rs)
            n0, n1, n2 = normal2
            X2 = ratio * ((abs(n0) * (PC0 + T2 * Du0 * down) + abs(n1) * (PC1 + T2 * Du1 * down)
                           + abs(n2) * (PC2 + T2 * Du2 * down)) + rs)
        else:
            X1 = ratio * _half_sum(T1, normal1, PC0, PC1, PC2, Du0, Du1, Du2, down, rs)
            X2 = ratio * _half_sum(T2, normal2, PC0, PC1, PC2, Du0, Du1, Du2, down, rs)
        u1, u2 = ulp(t1), ulp(t2)
        v1 = u1 * 536870912.0 if abs(t1) >= 2.0 ** -125 else ulp32(t1)
        v2 = u2 * 536870912.0 if abs(t2) >= 2.0 ** -125 else ulp32(t2)

    # ---- the outcomes at each precision (sphere_tolerance.sphere_outcomes) ----
    exact_possible = not (discrim > 0 and step) and sphere_exact_possible(
        a, discrim, a * ff - b * b, normalize, not step, (p0, p1, p2), (c0, c1, c2), rr)
    results = {}
    sum_ld = None                 # sum_i |lhat_i| |Dhat_i|, near tangency
    found = ()                    # the outcomes' flags (none while each is the valid one alone)
    for precision, Ku, top, p32 in precisions:
        if discrim < 0 and (apart or gap > Ku * cond):
            outcomes = [{"result": "valid", "count": 0, "t": []}]      # no root, no flip
        elif apart or gap > Ku * cond:
            # Off tangency: each root's interval t -+ (K u kappa + ulp(t)), rounded outward
            # (tolerance.widen).  Where each root is certainly in or out, the one
            # configuration is the exact one with no flag, and root_outcomes lists the
            # valid outcome alone, unless it keeps both counts of two close valid roots;
            # that, and the rest, it decides itself.  (An interval in [0, top] holds a
            # t > 0, so its root is valid; one out of it, t < 0 or t > top, is not; two
            # valid roots that merge are within an ulp of the precision of each other, and
            # each interval is an ulp wide at least, so they are close.)
            h1, h2 = Ku * X1 * up_half, Ku * X2 * up_half     # ldexp_inf
            if p32:
                h1 += v1
                h2 += v2
            else:
                h1 += u1
                h2 += u2
            iv1 = [nextafter(t1 - h1, -INF), nextafter(t1 + h1, INF)] if t1 else [-h1, h1]
            iv2 = [nextafter(t2 - h2, -INF), nextafter(t2 + h2, INF)] if t2 else [-h2, h2]
            (lo1, hi1), (lo2, hi2) = iv1, iv2
            in1, in2 = lo1 >= 0 and hi1 <= top, lo2 >= 0 and hi2 <= top
            if not (in1 or hi1 < 0 or lo1 > top) or not (in2 or hi2 < 0 or lo2 > top):
                outcomes = None                 # a root may be counted or not
            elif in1 and in2:                   # clipped: the intervals themselves
                outcomes = None if (hi2 >= lo1 if lo2 < lo1 else hi1 >= lo2) else \
                    [{"result": "valid", "count": 2, "t": [iv1, iv2]}]
            else:
                outcomes = [{"result": "valid", "count": 1, "t": [iv1 if in1 else iv2]}] \
                    if in1 or in2 else [{"result": "valid", "count": 0, "t": []}]
            if outcomes is None:
                ok = [valid1 and t1 <= top, valid2 and t2 <= top]
                outcomes = root_outcomes(
                    [(ok[0], iv1), (ok[1], iv2)], [((), [iv1, iv2])], precision,
                    ok[0] and ok[1] and _merged(t1, t2, p32),
                    c == 0 and zero_root_certain_sphere(P, D, C, r, normalize, precision))
                found = {*found, *(f for o in outcomes for f in o.get("flags", ()))}
        else:
            # near tangency: every root within W (SphereConditioning.widened_roots)
            if sum_ld is None:    # |lhat|: l = f - (b/a) d, as a l in integers
                # (alpha_i 2**k where the roots formed it: the unit vector is the same)
                l0, l1, l2 = approx_unit((N0, N1, N2) if discrim > 0 else
                                         (f0 * a - b * d0, f1 * a - b * d1, f2 * a - b * d2))
                sum_ld = abs(l0) * aDh0 + abs(l1) * aDh1 + abs(l2) * aDh2
            delta = Ku * cond
            h = h_rel * rs
            # max(r - h, 0) as the exact gap rounded (SphereConditioning.widened_roots)
            chord = sqrt((rs + h + delta) * ((gap if discrim > 0 else 0.0) + delta))
            cond_tc = (aDh0 * PC0 + aDh1 * PC1 + aDh2 * PC2) + h * sum_ld
            lo = (-fD - chord - Ku * cond_tc) * up         # ldexp_inf: +-inf past the range
            hi = (-fD + chord + Ku * cond_tc) * up
            if not normalize:
                lo, hi = lo / length, hi / length
                lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
            ulp_lo, ulp_hi = ulp(lo), ulp(hi)
            if p32:
                ulp_lo = ulp_lo * 536870912.0 if 2.0 ** -125 <= abs(lo) < INF else ulp32(lo)
                ulp_hi = ulp_hi * 536870912.0 if 2.0 ** -125 <= abs(hi) < INF else ulp32(hi)
            if discrim > 0:
                ok = (valid1 and t1 <= top, valid2 and t2 <= top)
                merged = ok[0] and ok[1] and _merged(t1, t2, p32)
            else:
                ok, merged = (), False
            outcomes, flags = _near(lo - ulp_lo, hi + ulp_hi, ok, precision, merged,
                                    c == 0 and zero_root_certain_sphere(P, D, C, r, normalize, precision))
            found = {*found, *flags}
        if exact_possible and sphere_exact(P, D, C, r, normalize, precision):
            outcomes = exact_only(outcomes)
            found = {*found, "exact"}
        results[precision.name] = outcomes

    # ---- the expected values (sphere_case) ----
    if discrim < 0 or not valid2:                     # valid1 implies valid2 (b < 0, c >= 0)
        expected = {"count": 0, "t": [], "points": [], "normals": []}
    elif valid1 and t1 != t2:
        expected = {"count": 2, "t": [t1, t2], "points": [point1, point2],
                    "normals": [normal1, normal2]}
    elif valid1:                                      # both at one point (decision 1)
        expected = {"count": 1, "t": [t1], "points": [point1], "normals": [normal1]}
    else:
        expected = {"count": 1, "t": [t2], "points": [point2], "normals": [normal2]}
    return expected, results, narrow, found


def _half_sum(t, n, PC0, PC1, PC2, Du0, Du1, Du2, down, rs):
    """SphereConditioning.half_width's s for a root at |t| with the normal n, scaled by
    2**-eS (down): sum_i |n_i| (PC_i + t |Du_i| 2**-eS) + rs, the products first."""
    n0, n1, n2 = n
    if t * max(Du0, Du1, Du2) < INF:
        return (abs(n0) * (PC0 + t * Du0 * down) + abs(n1) * (PC1 + t * Du1 * down)
                + abs(n2) * (PC2 + t * Du2 * down)) + rs
    p0, p1, p2 = t * Du0, t * Du1, t * Du2
    return (abs(n0) * (PC0 + (p0 * down if p0 != INF else t * down * Du0))
            + abs(n1) * (PC1 + (p1 * down if p1 != INF else t * down * Du1))
            + abs(n2) * (PC2 + (p2 * down if p2 != INF else t * down * Du2))) + rs


def _root(b, discrim, a, shift, normalize, larger):
    """|t| for the root (-b -+ sqrt(discrim)) / a (the larger: +), times 2**shift, times
    sqrt(a) too for the unit direction, rounded once by exact.Value where its bracket
    straddles a rounding boundary (rounding is odd: |round(t)| = round(|t|))."""
    s = 1 if larger else -1
    return abs((Value([(-b, a), (s, discrim * a)], a, shift) if normalize
                else Value([(-b, 1), (s, discrim)], a, shift)).to_float())


def _exactly(lo, hi, N, sd, discrim, a, rr, E, k):
    """The normal's and the point's coordinates (alpha_i + sd_i sqrt(discrim)) / delta *
    2**shift (delta a r or a, shift 0 or E; alpha_i = N_i 2**-k), where the ends lo_i,
    hi_i of a bracket round differently by exact.Value (sphere_exact.linear_surd)."""
    return [lo[i] if lo[i] == hi[i] else
            Value([(N[i] >> k, 1), (sd[i % 3], discrim)], a * rr if i < 3 else a,
                  0 if i < 3 else E).to_float() for i in range(6)]


def _quotient(n_lo, n_hi, d, shift):
    """n / d * 2**shift rounded once (exact.divide), for any n between n_lo and n_hi: the
    value both ends round to, or None where they differ (the caller's exact.Value decides)."""
    if shift >= 0:
        x = (n_lo << shift) / d + 0.0
        return x if n_hi == n_lo or x == (n_hi << shift) / d + 0.0 else None
    x = n_lo / (d << -shift) + 0.0
    return x if n_hi == n_lo or x == n_hi / (d << -shift) + 0.0 else None


def _merged(t0, t1, p32):
    """sphere_tolerance.sphere_outcomes' `merged` for two valid roots 0 <= t0 <= t1 <= the
    largest binary32 where p32: they round to one number at the precision (binary32 where p32).  They
    round to one binary32 only if t1 - t0 <= ulp32(t1) (1 + 2**-23), at most 2**-23 t1
    (1 + 2**-23) + 2**-149: the test below has room for its own rounding, and spares the
    binary32 roundings of two roots far apart.  Two binary32 numbers >= 0 are equal when
    their encodings are."""
    return t0 == t1 or (p32 and t1 - t0 <= t1 * 2.0 ** -21 + 2.0 ** -147
                        and _BINARY32.pack(t0) == _BINARY32.pack(t1))


# The outcomes near tangency, by shape.  There every configuration (the exact roots, no
# root, one root, two) holds copies of one interval W, so what root_outcomes makes of
# them depends on W only through its status (in, out or either) and whether it holds 0
# (status and clipped ends are all it reads of W: two copies kept, in or either, always
# overlap, their clipped ends being in order), besides the precision, which roots are
# valid, the merge and zero_certain; each outcome's t is then that many copies of W
# clipped.  The shape (result, count, flags) of each outcome is taken from
# root_outcomes the first time a key is met, and reused: a table of at most a few dozen
# entries, the same whatever the order of the cases.
_NEAR_SHAPES = {}


def _near(lo, hi, ok, precision, merged, zero_certain):
    """(outcomes, their flags) near tangency, W = [lo, hi] (see above)."""
    top = precision.max
    status = IN if lo >= 0 and hi <= top else OUT if hi < 0 or lo > top else EITHER
    key = (precision.name, ok, merged, zero_certain, status, lo < 0 <= hi)
    shape = _NEAR_SHAPES.get(key)
    if shape is None:
        W = [lo, hi]
        configurations = [((), [W] * len(ok))] + [(("near-tangent",), [W] * j) for j in (0, 1, 2)]
        outcomes = root_outcomes([(o, W) for o in ok], configurations, precision, merged,
                                 zero_certain)
        flags = {f for o in outcomes for f in o.get("flags", ())}
        _NEAR_SHAPES[key] = [(o["result"], o["count"], o.get("flags")) for o in outcomes], flags
        return outcomes, flags
    # The outcomes share one list for W clipped, their t lists and the table's flags
    # lists: nothing alters a case once it is built, and each list saved is an
    # allocation less on a path a third of the benchmark's draws take.
    shape, flags = shape
    w = [0.0 if 0.0 > lo else lo, top if top < hi else hi]
    ts = ([], [w], [w, w])
    return [{"result": result, "count": count, "t": ts[count]} if fl is None else
            {"result": result, "count": count, "t": ts[count], "flags": fl}
            for result, count, fl in shape], flags

"""The sphere's tolerance model: each root's conditioning, and the outcomes at each precision.

tolerance.py states the model (|t_hat - t*| <= K u kappa + ulp(t*)); here it
is made concrete for the sphere: the closed-form condition number of each
root (SphereConditioning), the slack in the count near tangency, and the
outcomes (outcomes.root_outcomes) that those intervals allow.  The binary64
operations here, in their order, are part of the format (spec/13, "The
bounds' arithmetic"): sphere_fast.py repeats them operation for operation.
"""
import math

from ..precision import BINARY32, to_binary32
from .exact import Value
from .outcomes import exact_only, root_outcomes
from .tolerance import K, approx_unit, ldexp_inf as _ldexp, unit_direction, widen


class SphereConditioning:
    """The closed-form condition numbers of one sphere case.

    In the scene's units, with w = X - C = r n at the hit and D the direction
    as the implementation uses it (unit when normalize=True),

        dg/dt = 2 w.D,  dg/dP_i = 2 w_i,  dg/dC_i = -2 w_i,
        dg/dD_i = 2 t w_i,  dg/dr = -2 r,

    so kappa = r (sum_i |n_i| (|P_i| + |C_i| + |t D_i|) + r) / |w.D|.  Exactly,
    w.D = -+ sqrt(discrim) 2**(2E) for the raw direction and
    -+ sqrt(discrim / a) 2**E for the unit one, so r/|w.D| is formed from
    integers and stays finite right up to tangency.

    Lengths are kept in units of 2**eS (eS the exponent of the largest of
    |P_i|, |C_i| and r), so that no sum overflows or underflows binary64 at
    the edges of its range; within the normal range the scaling changes no
    bit of any bound.
    """

    def __init__(self, P, D, C, r, normalize, sol):
        self.r, self.normalize = r, normalize
        self.sol = sol
        a, b, E = sol.a, sol.b, sol.E
        self.length, *Dhat = unit_direction(*D)
        self.Dhat = tuple(Dhat)
        self.Du = self.Dhat if normalize else tuple(D)
        sc = sol.scaled
        f, d, rr = sc["f"], sc["d"], sc["r"]
        ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2]
        # l = f - (b/a) d: from the center to the line's closest point; a l as integers.
        la = [f[i] * a - b * d[i] for i in range(3)]
        self.lhat = approx_unit(la)
        h2a = a * ff - b * b                      # a h^2, h^2 = f.f - b^2 / a
        self.h_rel = Value([(1, h2a * a)], a * rr).to_float()                 # h / r
        self.gap_rel = _gap_rel(sol.discrim, a, rr, self.h_rel)                # (r - h) / r
        self.eS = eS = math.frexp(max(*map(abs, P), *map(abs, C), r))[1]
        self.rs = math.ldexp(r, -eS)
        self.fD = Value([(b, a)], a, E - eS).to_float()                       # f . Dhat, scaled
        self.PC = tuple(math.ldexp(abs(P[i]), -eS) + math.ldexp(abs(C[i]), -eS)
                        for i in range(3))                                    # scaled

    def half_width(self, root, Ku):
        """K u kappa of the root (unscaled; inf where it passes binary64's range)."""
        sol = self.sol
        if sol.discrim == 0:
            return math.inf
        t = abs(root.t)
        s = sum(abs(root.normal[i]) * (self.PC[i] + self._scaled_product(t, abs(self.Du[i])))
                for i in range(3)) + self.rs
        # r / |w.D| without units: for a raw direction it has those of t / length,
        # so it is formed times 2**eD (eD the exponent of the largest |D_i|), and the
        # half-width scaled back by 2**(eS - eD) last.  Folding 2**eS into the ratio
        # overflowed where the bound does not (a raw direction at 1e308,
        # range-binary64/0100, had an infinite half-width); forming it bare overflows
        # for a scene at 1e-310 (range-binary64/0090).
        if self.normalize:
            ratio = Value([(sol.scaled["r"], sol.a * sol.discrim)], sol.discrim).to_float()
            return _ldexp(Ku * (ratio * s), self.eS)
        eD = math.frexp(max(map(abs, self.Du)))[1]
        ratio = Value([(sol.scaled["r"], sol.discrim)], sol.discrim, eD - sol.E).to_float()
        return _ldexp(Ku * (ratio * s), self.eS - eD)

    def _scaled_product(self, t, x):
        """t x 2**-eS, the product formed first where it is finite (then exactly scaled)."""
        p = t * x
        return math.ldexp(p, -self.eS) if math.isfinite(p) else math.ldexp(t, -self.eS) * x

    def tangency_slack(self, Ku):
        """(near, delta): whether the count may flip at K u, and by how much
        r - h may move, h = |l| the impact parameter.

        Moving P_i, C_i by at most K u |P_i|, K u |C_i| moves l by the part of
        that change across the ray, at most sum_i (|P_i| + |C_i|) sqrt(1 - Dhat_i^2);
        moving D_i by K u |D_i| turns the ray by at most
        sum_i |Dhat_i| sqrt(1 - Dhat_i^2) radians about P, which moves the
        closest point by that times |t_c|.  (These bounds hold for every h,
        0 included, where h is not differentiable.)  The radius moves by K u r.
        """
        # sqrt(1 - Dhat_i^2) as the hypot of the other two: 1 - Dhat_i^2 cancels for a
        # direction near an axis (far-sphere/0373 lost 5e-6 of its widened roots)
        x, y, z = self.Dhat
        across = [math.hypot(y, z), math.hypot(x, z), math.hypot(x, y)]
        turned = sum(self.PC[i] * across[i] for i in range(3))
        moved = abs(self.fD) * sum(abs(self.Dhat[i]) * across[i] for i in range(3))
        delta = Ku * ((self.rs + turned) + moved)           # scaled by 2**-eS
        # The comparison r - h <= delta in units of r's own binade, 2**er, not 2**eS: the
        # same decision wherever r 2**-eS is a normal number (a scaling by a power of two),
        # and the right one where it is not (r = 5e-324 one unit away, range-binary64/0105:
        # r - h and delta both underflowed to 0, and the count was called uncertain)
        er = math.frexp(self.r)[1]
        up, r_own = self.eS - er, math.ldexp(self.r, -er)
        near = abs(self.gap_rel) * r_own <= Ku * ((r_own + _ldexp(turned, up)) + _ldexp(moved, up))
        return near, delta

    def widened_roots(self, Ku, delta):
        """An interval holding every root of every input within K u, near tangency.

        The roots are t_c -+ sqrt(r^2 - h^2), t_c = -f.Dhat the closest point.
        dt_c/df_i = -Dhat_i and dt_c/dD_i = -l_i/|D| bound t_c's move; the
        half-chord is at most sqrt((r + h + delta)(max(r - h, 0) + delta)).
        """
        # max(r - h, 0) is the exact gap rounded (gap_rel r), not r less a rounded h:
        # near tangency that difference cancels, and its error, an ulp of r, can be
        # most of r - h + delta (grazing/0095 lost 0.1 % of its half-chord)
        r, h = self.rs, self.h_rel * self.rs                # scaled by 2**-eS, as delta
        gap = self.gap_rel * r if self.gap_rel > 0 else 0.0
        chord = math.sqrt((r + h + delta) * (gap + delta))
        tc = -self.fD
        cond_tc = (sum(abs(self.Dhat[i]) * self.PC[i] for i in range(3))
                   + h * sum(abs(self.lhat[i]) * abs(self.Dhat[i]) for i in range(3)))
        lo = _ldexp(tc - chord - Ku * cond_tc, self.eS)
        hi = _ldexp(tc + chord + Ku * cond_tc, self.eS)
        if not self.normalize:
            # t of the raw direction is t / |D|; |D| itself moves by K u |D|.
            lo, hi = lo / self.length, hi / self.length
            lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
        return lo, hi


def _gap_rel(discrim, a, rr, h_rel):
    """(r - h) / r = (r^2 - h^2) / (r (r + h)), r^2 - h^2 = discrim / a."""
    return Value([(discrim, 1)], a * rr * rr).to_float() / (1.0 + h_rel)


def sphere_outcomes(sol, cond, precision, exact_arithmetic=False, zero_certain=False):
    """The outcomes at one precision; with exact arithmetic (exactness.py) only the valid
    one; with c exactly 0 everywhere (`zero_certain`) the root at t = 0 always counts."""
    Ku = K * precision.u
    near, delta = cond.tangency_slack(Ku)
    if near:
        lo, hi = cond.widened_roots(Ku, delta)
        W = [lo - precision.ulp(lo), hi + precision.ulp(hi)]
        intervals = [W for _ in sol.roots]
    else:
        intervals = [widen(root.t, cond.half_width(root, Ku) + precision.ulp(root.t))
                     for root in sol.roots]
    exact = [(root.valid and root.t <= precision.max, iv) for root, iv in zip(sol.roots, intervals)]
    configurations = [((), intervals)]
    if near:
        configurations += [(("near-tangent",), roots) for roots in ([], [W], [W, W])]
    valid = [root.t for root, (ok, _) in zip(sol.roots, exact) if ok]
    merged = len(valid) == 2 and _rounded(valid[0], precision) == _rounded(valid[1], precision)
    outcomes = root_outcomes(exact, configurations, precision, merged, zero_certain)
    return exact_only(outcomes) if exact_arithmetic else outcomes


def _rounded(t, precision):
    """t at the precision graded (binary32 via binary64: a double rounding that can
    only matter within an ulp, where `close-roots` accepts both counts anyway)."""
    return to_binary32(t) if precision is BINARY32 else t

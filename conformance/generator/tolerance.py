"""Tolerances from conditioning: |t_hat - t*| <= K u kappa + ulp(t*), per precision.

For a root t* of g(t; x) = 0, implicit differentiation gives
dt/dx_i = -(dg/dx_i)/(dg/dt), and the componentwise condition number is
kappa = sum_i |dt/dx_i| |x_i|: the largest first-order change of t* when
every input moves by at most one part in 1/u of itself.  A backward-stable
implementation returns the exact root of inputs perturbed by a few u, so it
lands within K u kappa of t*, K a small constant measured in spec/09.  One
ulp of t* at the grading precision is added for the final rounding and the
subnormal range.  The bounds are computed in binary64 and rounded outward;
they are tolerances, not expected values, so they need no exactness — only
no overflow on the way (each is formed as a ratio of like-sized terms).
"""
import math

from .exact import Value, _divide

K = 8
"""The tolerance constant (spec/09, "The value of K")."""


def widen(t, half):
    """The interval [t - half, t + half], rounded outward, bounds as floats.

    A t past the largest binary64 (inf: no hit, decision 10) stays [inf, inf]."""
    if not math.isfinite(t):
        return [t, t]
    lo, hi = t - half, t + half
    return [math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)]


def approx_unit(ints):
    """The unit vector along an integer vector, in floats (zero vector: zeros)."""
    big = max(abs(x) for x in ints).bit_length()
    if big == 0:
        return (0.0, 0.0, 0.0)
    v = [_divide(x, 1, 60 - big) for x in ints]
    n = math.hypot(*v)
    return tuple(x / n for x in v)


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
    """

    def __init__(self, P, D, C, r, normalize, sol):
        self.r, self.normalize = r, normalize
        self.sol = sol
        a, b, E = sol.a, sol.b, sol.E
        self.length = length = _scaled_length(D)
        self.Du = tuple(x / length for x in D) if normalize else tuple(D)
        self.Dhat = tuple(x / length for x in D)
        sc = sol.scaled
        f, d, rr = sc["f"], sc["d"], sc["r"]
        ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2]
        # l = f - (b/a) d: from the center to the line's closest point; a l as integers.
        la = [f[i] * a - b * d[i] for i in range(3)]
        self.lhat = approx_unit(la)
        h2a = a * ff - b * b                      # a h^2, h^2 = f.f - b^2 / a
        self.h_rel = Value([(1, h2a * a)], a * rr).to_float()                 # h / r
        self.gap_rel = _gap_rel(sol.discrim, a, rr, self.h_rel)                # (r - h) / r
        self.fD = Value([(b, a)], a, E).to_float()                            # f . Dhat
        self.PC = tuple(abs(P[i]) + abs(C[i]) for i in range(3))

    def kappa(self, root):
        sol = self.sol
        if sol.discrim == 0:
            return math.inf
        if self.normalize:
            ratio = Value([(sol.scaled["r"], sol.a * sol.discrim)], sol.discrim).to_float()
        else:
            ratio = Value([(sol.scaled["r"], sol.discrim)], sol.discrim, -sol.E).to_float()
        t = abs(root.t)
        s = sum(abs(root.normal[i]) * (self.PC[i] + t * abs(self.Du[i])) for i in range(3)) + self.r
        return ratio * s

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
        across = [math.sqrt(max(0.0, 1.0 - x * x)) for x in self.Dhat]
        cond = (self.r + sum(self.PC[i] * across[i] for i in range(3))
                + abs(self.fD) * sum(abs(self.Dhat[i]) * across[i] for i in range(3)))
        delta = Ku * cond
        return abs(self.gap_rel) * self.r <= delta, delta

    def widened_roots(self, Ku, delta):
        """An interval holding every root of every input within K u, near tangency.

        The roots are t_c -+ sqrt(r^2 - h^2), t_c = -f.Dhat the closest point.
        dt_c/df_i = -Dhat_i and dt_c/dD_i = -l_i/|D| bound t_c's move; the
        half-chord is at most sqrt((r + h + delta)(max(r - h, 0) + delta)).
        """
        r, h = self.r, self.h_rel * self.r
        chord = math.sqrt((r + h + delta) * (max(r - h, 0.0) + delta))
        tc = -self.fD
        cond_tc = (sum(abs(self.Dhat[i]) * self.PC[i] for i in range(3))
                   + h * sum(abs(self.lhat[i]) * abs(self.Dhat[i]) for i in range(3)))
        lo, hi = tc - chord - Ku * cond_tc, tc + chord + Ku * cond_tc
        if not self.normalize:
            # t of the raw direction is t / |D|; |D| itself moves by K u |D|.
            lo, hi = lo / self.length, hi / self.length
            lo, hi = lo - Ku * abs(lo), hi + Ku * abs(hi)
        return lo, hi


def _gap_rel(discrim, a, rr, h_rel):
    """(r - h) / r = (r^2 - h^2) / (r (r + h)), r^2 - h^2 = discrim / a."""
    return Value([(discrim, 1)], a * rr * rr).to_float() / (1.0 + h_rel)


def _scaled_length(D):
    e = math.frexp(max(map(abs, D)))[1]
    return math.ldexp(math.hypot(*[math.ldexp(x, -e) for x in D]), e)

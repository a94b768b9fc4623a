"""The facts about a ray and an object that an oracle's error bound needs.

These are *not* the case's answer: the answer is the vector's expected
value, and the oracle's answer comes from its library.  What is computed
here is the shape of the problem — the unit direction, the impact parameter
b of a sphere, its half-chord h, where a ray's line crosses a plane, the
angle it does so at — from which the adapters bound how far their library's
rounding and stand-in geometry can move the answer (spec/10).  Squares and
products are taken exactly, in Fractions on the binary inputs, so that a
near-tangent h or a near-parallel D.N is known to full precision; the one
rounding is the conversion to float at the end.
"""
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np


def _f(x):
    return Fraction(x)


def fsqrt(q):
    """sqrt of a non-negative Fraction, as a float (to within an ulp), no overflow."""
    if q <= 0:
        return 0.0
    n, d = q.numerator, q.denominator
    # sqrt(n/d) = isqrt(n d 4^k) / (d 2^k), with k giving 60 bits beyond the point
    k = max(0, 60 - (n.bit_length() - d.bit_length()) // 2 + d.bit_length())
    root = math.isqrt(n * d << (2 * k))
    return _to_float(Fraction(root, d << k))


def _to_float(q):
    try:
        return float(q)
    except OverflowError:
        return math.inf if q > 0 else -math.inf


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


@dataclass
class RayGeom:
    """A ray as the oracles take it: the unit direction and the unit of t."""
    P: np.ndarray          # origin, float64 (the binary input)
    D: np.ndarray          # direction as given
    d: np.ndarray          # D/|D| in float64 (error < 2 ulps per component)
    length: float          # |D| (float64, inf if it overflows)
    normalize: bool

    def to_case_t(self, t_unit):
        """t along the unit direction -> t in the case's units."""
        with np.errstate(over="ignore"):
            return t_unit if self.normalize else float(np.float64(t_unit) / self.length)

    def representable(self, ts):
        """The hits whose t in the case's units is a finite binary64 number: a
        hit past the largest binary64 is no hit (chapter 8, decision 10)."""
        return tuple(t for t in ts if math.isfinite(self.to_case_t(t)))

    def to_unit_t(self, t_case):
        return t_case if self.normalize else t_case * self.length


def ray_geom(origin, direction, normalize):
    D = np.array(direction, dtype=np.float64)
    # |D| without overflow: scale by a power of two first (exact).
    e = math.frexp(float(np.max(np.abs(D))))[1]
    Ds = np.ldexp(D, -e)
    n = float(np.sqrt(np.dot(Ds, Ds)))
    d = Ds / n
    length = math.ldexp(n, e) if e < 1024 else math.inf
    return RayGeom(np.array(origin, dtype=np.float64), D, d, length, bool(normalize))


@dataclass
class SphereGeom:
    """Ray against sphere, in world units along the unit direction."""
    C: np.ndarray
    r: float
    t_mid: float        # where the line comes closest to the centre
    b: float            # impact parameter |f - (f.d) d|
    h2: float           # r^2 - b^2 (exact, then rounded): > 0 two roots, 0 tangent
    h: float            # sqrt(max(h2, 0))
    near_valid: bool    # exact sign of the smaller root >= 0
    far_valid: bool
    f_norm: float       # |P - C|
    h2n: float          # h^2 / r^2, exact then rounded (no overflow for huge r)
    bn: float           # b / r

    def root(self, which):
        return {"near": self.t_mid - self.h, "far": self.t_mid + self.h,
                "tangent": self.t_mid}[which]

    def exact_labels(self):
        """The roots with t >= 0, exactly: what a perfect oracle reports."""
        if self.h2 < 0:
            return ()
        if self.h2 == 0:
            return ("tangent",) if self.t_mid >= 0 else ()
        return tuple(w for w, ok in (("near", self.near_valid), ("far", self.far_valid)) if ok)


def sphere_geom(ray, sphere):
    P, D = [_f(x) for x in ray.P], [_f(x) for x in ray.D]
    C, r = [_f(x) for x in sphere.center], _f(sphere.radius)
    f = [P[i] - C[i] for i in range(3)]
    a, bq, ff = dot(D, D), dot(f, D), dot(f, f)
    c = ff - r * r
    disc = bq * bq - a * c          # quarter discriminant, exact
    h2 = disc / a
    # signs of (-bq -+ sqrt(disc)): near >= 0 iff bq <= 0 and c >= 0; far >= 0 iff bq <= 0 or c <= 0
    near_valid = disc >= 0 and bq <= 0 and c >= 0
    far_valid = disc >= 0 and (bq <= 0 or c <= 0)
    # along D as given, times |D|, in one rounding (D may be subnormal)
    t_mid = _to_float(-bq / a * Fraction(ray.length))
    return SphereGeom(C=np.array(sphere.center, dtype=np.float64), r=float(sphere.radius),
                      t_mid=t_mid, b=fsqrt(ff - bq * bq / a), h2=_to_float(h2),
                      h=fsqrt(h2) if h2 > 0 else 0.0, near_valid=near_valid,
                      far_valid=far_valid, f_norm=fsqrt(ff),
                      h2n=_to_float(h2 / (r * r)), bn=fsqrt((ff - bq * bq / a) / (r * r)))


@dataclass
class PlaneGeom:
    """Ray against plane X.N + d = 0, in world units along the unit direction."""
    n_hat: np.ndarray      # N/|N|
    n: float               # signed distance of the origin, (P.N + d)/|N|
    m: float               # -d.N_hat: how fast the ray approaches the plane
    t: float               # n / m: the crossing (inf if parallel), unit t
    valid: bool            # exact: D.N != 0 and t >= 0
    parallel: bool         # D.N == 0 exactly


def plane_geom(ray, plane):
    P, D = [_f(x) for x in ray.P], [_f(x) for x in ray.D]
    N, dist = [_f(x) for x in plane.normal], _f(plane.distance)
    num, den = dot(P, N) + dist, dot(D, N)
    N_len = fsqrt(dot(N, N))
    n_hat = np.array(plane.normal, dtype=np.float64) / N_len
    n = _to_float(num) / N_len if abs(num) < 2 ** 1000 else _to_float(num / Fraction(N_len))
    m = -_to_float(den / (Fraction(N_len) * Fraction(ray.length))) \
        if math.isfinite(ray.length) else -float(np.dot(ray.d, n_hat))
    if den == 0:
        return PlaneGeom(n_hat, n, 0.0, math.inf, False, True)
    t_raw = -num / den                      # along D as given: unit t = t_raw |D|
    return PlaneGeom(n_hat, n, m, _to_float(t_raw * Fraction(ray.length)), t_raw >= 0, False)

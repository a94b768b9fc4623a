"""Sphere roots that round once (spec/15-rounding-once.md) over arrays of rays.

This mirrors reference/rounded.py operation by operation — the stable steps
in binary64, the rounding test, the Newton step on a double-word residual —
with each branch a mask, so that every answer is the reference's, bit for
bit: the exact root for the inputs, rounded once to binary32 or binary64.
The rays no fast rung can settle (near tangency, roots at the origin,
overflowing P - C) are few; for them it calls the exact rung — the
generator's exact arithmetic (conformance/generator/sphere_exact.py), the
definition the vectors are built by — one ray at a time.  Results follow the lab's conventions, as
conformance.bulk.kernels.sphere's: (count, t1, t2), NO_HIT for an absent root, t >= 0,
equal roots one intersection, a root past the answer's largest finite number
no hit.
"""
import functools

import numpy as np

from ...generator.exact import Value, common_scale
from ...generator.sphere_exact import solve_sphere
from . import chunks, rounds_once32
from .sphere import check_rays, check_spheres, lab_convention, rays, spheres
from .vector import components, dot, exponent, ldexp, normalized, scaled, \
    split_exponent, unscale

U = 2.0 ** -53
RUNGS = ("binary64", "double-word", "exact", "binary32")
"""The rung that settled a ray, by its code in the `rung` array (reference.rounded.solve's names;
"binary32", tried first for binary32 answers, came last and took the next code)."""
FORMATS = ("binary32", "binary64")


def intersections_binary32(P, D, C, r, normalize=True):
    """(count, t1, t2): every t the exact root for these binary32 inputs, rounded
    once to binary32 (float32 arrays).  P, D: (N, 3); C: (3,) or (N, 3); r:
    scalar or (N,); normalize: a bool or (N,) bools, as Ray's argument.
    Inputs are converted to binary32 as conformance.bulk.kernels's evaluators convert them
    (rounding binary64 numbers), where reference.rounded refuses them."""
    return solve(P, D, C, r, normalize, "binary32")[0]


def intersections_binary64(P, D, C, r, normalize=True):
    """(count, t1, t2): every t the exact root for these inputs, rounded once to binary64."""
    return solve(P, D, C, r, normalize, "binary64")[0]


def solve(P, D, C, r, normalize, precision):
    """((count, t1, t2), rung): the answers and, per ray, the code of the rung
    that settled it (an index into RUNGS)."""
    if precision not in FORMATS:
        raise ValueError(f"precision must be 'binary32' or 'binary64', not {precision!r}")
    inputs = np.float32 if precision == "binary32" else np.float64
    P, D, n = rays(P, D, inputs)
    C, r = spheres(C, r, inputs, n)
    normalize = np.asarray(normalize)
    if normalize.dtype != bool or normalize.ndim > 1 or normalize.size not in (1, n):
        raise TypeError("normalize must be True, False or an (N,) array of them")
    normalize = np.broadcast_to(normalize, (n,))
    out = np.float32 if precision == "binary32" else np.float64

    def work(P, D, C, r, normalize, offset):
        check_rays(P, D, offset)
        check_spheres(C, r, offset)
        P, D, C = (np.broadcast_to(v, (len(normalize), 3)).astype(np.float64) for v in (P, D, C))
        r = np.broadcast_to(r, (len(normalize),)).astype(np.float64)
        return kernel(P, D, C, r, normalize, precision)
    (count, t1, t2, rung) = chunks.evaluate(work, n, (P, D, C, r, normalize), (),
                                            (np.int8, out, out, np.int8))
    return (count, t1, t2), rung


def kernel(P, D, C, r, normalize, precision):
    """solve on one slice: binary64 arrays (binary32 values for binary32 answers)."""
    n = len(r)
    count = np.zeros(n, np.int8)
    out = np.float32 if precision == "binary32" else np.float64
    t1, t2 = np.full(n, -1.0, out), np.full(n, -1.0, out)
    rung = np.full(n, 2, np.int8)
    todo = np.ones(n, bool)
    # an overflowing P - C has no fast rung: it goes straight to the exact one
    with np.errstate(over="ignore", invalid="ignore"):
        fast = np.isfinite(P - C).all(axis=1)
    Pc, Dc, Cc = components(P), components(D), components(C)
    rungs = []
    if precision == "binary32":
        rungs.append((3, lambda: rounds_once32.binary32_roots(Pc, Dc, Cc, r, normalize)))
        # (the norm, CPython's hypot step for step, is dear: only where asked for)
        unit = np.where(normalize[:, None], np.stack(normalized(Dc), axis=-1), D) \
            if normalize.any() else D
        rungs.append((0, lambda: binary64_roots(Pc, components(unit), Cc, r)))
    rungs.append((1, lambda: refined_roots(Pc, Dc, Cc, r, normalize)))
    for code, attempt in rungs:
        if not (todo & fast).any():
            break
        if code == 3:       # the binary32 rung rounds and tests its roots itself
            decided, (first, second) = attempt()
            hit = decided
        else:
            decided, hit, roots = attempt()
            first, second = (settle(*root, precision) for root in roots)
        settled = todo & fast & decided & (~hit | (~np.isnan(first) & ~np.isnan(second)))
        with np.errstate(invalid="ignore"):
            c, a, b = lab_convention(first.astype(out), second.astype(out), hit, hit)
        count[settled], t1[settled], t2[settled] = c[settled], a[settled], b[settled]
        rung[settled] = code
        todo &= ~settled
    for i in np.flatnonzero(todo):
        roots = _exact_roots(tuple(map(float, P[i])), tuple(map(float, D[i])),
                             tuple(map(float, C[i])), float(r[i]), bool(normalize[i]), precision)
        first = np.array([roots[0] if roots else np.nan], out)
        second = np.array([roots[1] if len(roots) > 1 else np.nan], out)
        with np.errstate(invalid="ignore"):
            c, a, b = lab_convention(first, second, np.array([len(roots) > 0]),
                                     np.array([len(roots) > 1]))
        count[i], t1[i], t2[i] = c[0], a[0], b[0]
    return count, t1, t2, rung


def exact_roots(P, D, C, r, normalize, precision):
    """The real roots of |P + D t - C| = r for the binary inputs (tuples, floats), in
    increasing order, each exact and rounded once to `precision` (-inf for a negative
    one): the generator's exact solution (sphere_exact.solve_sphere), whose binary64
    roots the vectors hold, rounded once to binary32 from its exact value there."""
    found = []
    for root in solve_sphere(P, D, C, r, normalize, with_points=False).roots:
        if not root.valid and root.t < np.inf:
            found.append(-np.inf)                       # t < 0
        elif precision == "binary64" or root.t == np.inf:
            found.append(root.t)
        else:
            b, s, discrim, a = root.exact
            # t |D| = (-b sqrt(a) + s sqrt(discrim a)) / a 2**E (solve_sphere's unit t)
            value = Value([(-b, a), (s, discrim * a)], a, common_scale((*P, *D, *C, r))[1]) \
                if normalize else root.raw
            found.append(binary32_of(value, root.t))
    return found


_OVERFLOW32 = float.fromhex("0x1.ffffffp+127")    # binary32's largest + half its ulp


def binary32_of(value, t64):
    """The exact value (an exact.Value >= 0) rounded once to binary32, given t64, its
    binary64 rounding: casting t64 rounds the same way unless t64 is a binary32 midpoint
    (binary32's rounding boundaries are binary64 numbers, and rounding is monotone), and
    there the exact value's side of it decides (a tie: the cast's, to even)."""
    with np.errstate(over="ignore"):
        t32 = float(np.float32(t64))
    if t32 == t64:
        return t32
    if t64 == _OVERFLOW32:
        return t32 if value.compare(t64) >= 0 else float(np.finfo(np.float32).max)
    other = float(np.nextafter(np.float32(t32), np.float32(np.inf if t64 > t32 else -np.inf)))
    if (t32 + other) / 2 != t64:
        return t32
    side = value.compare(t64)
    return t32 if side == 0 else max(t32, other) if side > 0 else min(t32, other)


# The exact rung is rational arithmetic, a millisecond or so a ray; the same
# inputs (the benchmark grades the numpy and the compiled evaluators on the
# same vectors) are answered once.
_exact_roots = functools.lru_cache(maxsize=1 << 16)(exact_roots)


def round32(x):
    """x rounded once to binary32, as C's cast (+-inf past the range), kept as binary64."""
    with np.errstate(over="ignore"):
        return x.astype(np.float32).astype(np.float64)


def settle(hi, lo, bound, precision):
    """reference.rounded.settle per ray: the rounded root, or NaN where the test fails."""
    with np.errstate(invalid="ignore", over="ignore"):
        finite = np.isfinite(hi) & np.isfinite(lo) & (bound < np.inf)
        if precision == "binary32":
            width = bound * (1 + 2.0 ** -40) + 2.0 ** -50 * np.abs(hi) + 2.0 ** -1074
            below, above = round32(hi + (lo - width)), round32(hi + (lo + width))
            return np.where(finite & (below == above) & (above != 0), below, np.nan)
        big = np.abs(hi)
        half = (big - np.nextafter(big, 0)) / 2
        ok = finite & (2.0 ** -1000 <= big) & (np.abs(lo) + bound < half * (1 - 2.0 ** -20))
        return np.where(ok, hi, np.nan)


def two_sum(x, y):
    s = x + y
    y_part = s - x
    return s, (x - (s - y_part)) + (y - y_part)


def split(x):
    t = 134217729.0 * x
    hi = t - (t - x)
    return hi, x - hi


def two_product(x, y, x_parts=None, y_parts=None):
    """As reference.rounded.two_product; the splits may be passed in, computed once
    for a factor used several times (the same values, so the same bits)."""
    p = x * y
    xh, xl = split(x) if x_parts is None else x_parts
    yh, yl = split(y) if y_parts is None else y_parts
    return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl


class Scaled:
    """reference.rounded.Scaled over arrays: the stable steps in binary64."""

    def __init__(self, P, D, C, r):
        with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
            D, e = split_exponent(D)
            f = (P[0] - C[0], P[1] - C[1], P[2] - C[2])
            s = exponent(*f, r)
            *f, r = scaled((*f, r), -s)
            a = dot(D, D)
            b = 2 * dot(f, D)
            c = dot(f, f) - r * r
            h = b / (2 * a)
            l = (f[0] - D[0] * h, f[1] - D[1] * h, f[2] - D[2] * h)
            l_len = np.sqrt(dot(l, l))
            discrim = 4 * a * (r + l_len) * (r - l_len)
            big = np.abs(P[0])
            for x in (*P[1:], *C):
                big = np.maximum(big, np.abs(x))
            self.M = ldexp(big, -s)
            f_big = np.maximum(np.maximum(np.abs(f[0]), np.abs(f[1])), np.abs(f[2]))
            self.l_error = 2.0 ** -46 * (3 * f_big + r)
            self.f_big = f_big
            self.rho = 4 * U + self.l_error / np.abs(r - l_len)
        self.D, self.f, self.r, self.e, self.s = D, f, r, e, s
        self.a, self.b, self.c, self.l_len, self.discrim = a, b, c, l_len, discrim

    def decided(self):
        with np.errstate(invalid="ignore"):
            return np.isfinite(self.discrim) & (self.r != self.l_len) & (self.rho <= 2.0 ** -10)

    def roots(self):
        """(hit, [(tau, slope, bound)] * 2) as reference.rounded.Scaled.roots."""
        with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
            hit = ~(self.discrim < 0)
            R = np.sqrt(np.where(hit, self.discrim, 0))
            q = -0.5 * (self.b + np.copysign(R, self.b))
            t0, t1 = q / self.a, self.c / q
            swap = t1 < t0
            near, far = np.where(swap, t1, t0), np.where(swap, t0, t1)
            return hit, [(near, -R, self.bound(near, R)), (far, R, self.bound(far, R))]

    def bound(self, tau, R):
        kappa = 2 * self.r * (6 * self.M + 3 * np.abs(tau) + self.r) / R
        return 8 * U * kappa


def binary64_roots(P, D, C, r):
    """(decided, hit, roots) as reference.rounded.binary64_roots."""
    problem = Scaled(P, D, C, r)
    hit, roots = problem.roots()
    k = problem.e - problem.s
    zero = np.zeros_like(r)
    return problem.decided(), hit, [(unscale(tau, k), zero, unscale(bound, k))
                                    for tau, _, bound in roots]


def residual(f, f_error, D, r_square, tau, D_parts):
    """reference.rounded.residual; r_square = two_product(-r, r), the same for both roots."""
    hi, lo = r_square
    W = np.zeros_like(hi)
    tau_parts = split(tau)
    for i in range(3):
        p, p_error = two_product(D[i], tau, D_parts[i], tau_parts)
        w, w_error = two_sum(f[i], p)
        w_error = w_error + (f_error[i] + p_error)
        w_parts = split(w)
        square, square_error = two_product(w, w, w_parts, w_parts)
        hi, sum_error = two_sum(hi, square)
        lo = lo + (sum_error + square_error + (2 * w + w_error) * w_error)
        W = np.maximum(W, np.abs(w))
    return hi + lo, W


def norm(D):
    hi, lo = np.zeros_like(D[0]), np.zeros_like(D[0])
    for x in D:
        square, square_error = two_product(x, x)
        hi, sum_error = two_sum(hi, square)
        lo = lo + (sum_error + square_error)
    n = np.sqrt(hi)
    square, square_error = two_product(n, n)
    return n, ((hi - square) - square_error + lo) / (2 * n)


def refined_scaled_roots(P, D, C, r):
    """(problem, f_error, hit, [(hi, lo, bound)] * 2): refined_roots' two roots before
    they leave the scaled problem — each tau of |f + tau D| = r (f, r scaled by 2**-s, D
    by 2**-e: problem, a Scaled) within `bound` of hi + lo — with f_error, the parts of
    P - C that f rounded away (scaled too).  The bulk checker's fast path
    (conformance/bulk/fast_sphere.py) builds its normals on these."""
    problem = Scaled(P, D, C, r)
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        f_error = scaled(tuple(two_sum(p, -c)[1] for p, c in zip(P, C)), -problem.s)
        rho, a, r = problem.rho, problem.a, problem.r
        hit, stable = problem.roots()
        D_parts = [split(x) for x in problem.D]
        r_square = two_product(-r, r)
        roots = []
        for tau, slope, first in stable:
            g, W = residual(problem.f, f_error, problem.D, r_square, tau, D_parts)
            delta = -g / slope
            hi, lo = two_sum(tau, delta)
            R = np.abs(slope)
            g_error = 2.0 ** -100 * (r * r + 3 * W * (3 * problem.f_big + 3 * np.abs(tau) + 3 * W))
            bound = ((rho * first + 2 * a * first * first / R + 2 * g_error / R) * (1 + 2 * rho)
                     + 2.0 ** -50 * np.abs(delta) + 2.0 ** -1060)
            roots.append((hi, lo, bound))
    return problem, f_error, hit, roots


def refined_roots(P, D, C, r, normalize):
    """(decided, hit, roots) as reference.rounded.refined_roots."""
    problem, _, hit, scaled_roots = refined_scaled_roots(P, D, C, r)
    return problem.decided(), hit, unscaled_roots(problem, scaled_roots, normalize)


def unscaled_roots(problem, scaled_roots, normalize):
    """refined_scaled_roots' roots as t of the ray: [(hi, lo, bound)], the direction as
    given or (where normalize) made unit, each t within bound of hi + lo."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        n, n_lo = norm(problem.D) if normalize.any() else (None, None)
        roots = []
        for hi, lo, bound in scaled_roots:
            k = problem.e - problem.s
            if n is not None:
                p, p_error = two_product(hi, n)
                unit_hi, unit_lo = two_sum(p, p_error + (hi * n_lo + lo * n))
                unit_bound = bound * (n + np.abs(n_lo)) * (1 + 4 * U) + 2.0 ** -100 * np.abs(p)
                hi = np.where(normalize, unit_hi, hi)
                lo = np.where(normalize, unit_lo, lo)
                bound = np.where(normalize, unit_bound, bound)
                k = np.where(normalize, -problem.s, k)
            roots.append((unscale(hi, k), unscale(lo, k), unscale(bound, k) + 2.0 ** -1074))
    return roots

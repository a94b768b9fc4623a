"""Sphere roots that round once (spec/15-rounding-once.md), compiled: Dr.Jit kernels.

Fused kernels, each a fast rung of conformance.bulk.kernels.rounds_once (and so of
reference.rounded) operation for operation:

* binary32 answers, first (kernel_binary32_rung): the binary32 rung — the
  stable roots in binary32 on conformance.bulk.kernels.jit's common path,
  one Newton step in binary64 and the test that the residual's signs at
  the candidate's binary32 cell ends, each certified by its bound, enclose
  the root; the lanes it covers and leaves go to the next kernel;
* binary32 answers, then (kernel_binary32): chapter 5's stable formulation carried in binary64
  (Dr.Jit Float64) on the binary32 inputs, its error bound E_64 and the
  rounding test, here without a division: t's distance to the nearest
  binary32 midpoint must exceed E, a test stricter than the reference's
  (settle32);
* binary64 answers: the stable roots corrected by one Newton step on a
  residual evaluated with error-free transformations (double-word), the
  products' errors by dr.fma, and the test that t_lo + E stays inside
  t_hi's rounding cell.

A lane whose test fails, or that the kernel does not take (below), is
answered by conformance.bulk.kernels.rounds_once — the numpy evaluator, which climbs the
remaining rungs to the exact one — so every answer is the exact root
rounded once: the same bits as reference.rounded (tests/test_batch_jit_rounds_once.py).
The numpy evaluator is IEEE arithmetic throughout; those lanes are few on
ordinary rays (none on the benchmark's well-conditioned ones).

Dr.Jit's LLVM worker threads flush subnormal numbers to zero (FTZ) and
read subnormal operands as zero (DAZ): nanothread sets both for the pool
it runs kernels on, and Dr.Jit offers no switch.  The kernels are written
so that a flush cannot make a test pass wrongly (spec/12, "Compiled
kernels, and subnormal numbers"):

* a lane with an input that a flush would change goes to numpy: at
  binary32 a subnormal input; at binary64 a subnormal D_i or r, a nonzero
  |P_i| or |C_i| below 2**-969 (so that P - C and its error term, formed
  before any scaling, are exact), P - C past the range, or a scale factor
  that is not a normal power of two;
* every other value a flush can reach is formed in the scaled problem
  (largest |D_i| and largest of |f_i|, r in [1/2, 1)), where it is an
  absolute perturbation below 2**-1022; a lane the test can pass has
  r >= 2**-37 there (rho <= 2**-10 asks that of r - |l|), so its bound is
  at least 2**-125 / sqrt(disc) and a flush moves the root by less than
  2**-880 of it: inside the bound's slack;
* the unscaled answer must be at least 2**-125 at binary32, so that it and
  the neighbour below are normal binary32 numbers (a flushed end would be
  0), and at least 2**-900 at binary64 (the reference asks 2**-1000), so
  that a flushed low part or bound, at most 2**-1022, is far inside the
  test's margin of 2**-20 of half an ulp.
"""
import drjit as dr
import numpy as np
from drjit import llvm

from . import rounds_once as slow, rounds_once32
from .jit import dot, inputs_normal, lab_convention, largest, stable_roots, types
from .vector import hypot_steps

U = 2.0 ** -53
CODE = {"binary32": 3, "binary64": 1}
"""The rung the kernel stands for, as a code of conformance.bulk.kernels.rounds_once.RUNGS
(binary32 answers: the binary32 rung; the lanes it leaves take kernel_binary32, the
binary64 rung, code BINARY64_RUNG, then numpy)."""
BINARY64_RUNG = 0


# -- error-free transformations (spec/15, "Binary64 answers: one Newton step on an exact residual")

def two_sum(x, y):
    s = x + y
    y_part = s - x
    return s, (x - (s - y_part)) + (y - y_part)


def two_product(x, y):
    """(p, e), x y = p + e exactly: with a fused multiply-add, e = fma(x, y, -p).
    (The reference's Dekker product gives the same e wherever it is exact.)"""
    p = x * y
    return p, dr.fma(x, y, -p)


def _at_least(values, bits, least):
    """Whether every value (Dr.Jit arrays of one float type) is 0 or at least
    `least` (a normal power of two) in magnitude: from their bits, since a
    flushing thread compares a subnormal as zero.  Values of width 1 (one
    sphere for every ray) are checked here, once, not in the kernel."""
    UInt = llvm.UInt32 if bits == 32 else llvm.UInt64
    mant = 23 if bits == 32 else 52
    exponent = int(np.frexp(least)[1]) - 1 + (127 if bits == 32 else 1023)
    one = [abs(v[0]) for v in values if dr.width(v) == 1]
    if any(0 < x < least for x in one):
        return False
    low = None
    for v in values:
        if dr.width(v) == 1:
            continue
        # (|bits| << 1) - 1 as unsigned: 0 wraps to the top; below 2 least - 1
        # is a number below `least`, at or above it one at least `least` (or inf)
        x = (dr.reinterpret_array(UInt, v) << 1) - 1
        low = x if low is None else dr.minimum(low, x)
    return True if low is None else low >= (exponent << (mant + 1)) - 1


def _largest_of(values):
    """jit.largest of the |v|, those of width 1 (one sphere for every ray)
    taken once, here: the same number, as max is order-free without NaNs."""
    one = [abs(v[0]) for v in values if dr.width(v) == 1]
    many = [dr.abs(v) for v in values if dr.width(v) != 1]
    m = largest(many)
    if one and max(one) > 0:
        m = dr.select(max(one) > m, max(one), m)
    return m


def _pow2(k):
    """2**k as Float64 for a normal power (|k| <= 1022): the exponent field."""
    return dr.reinterpret_array(llvm.Float64, llvm.UInt64(llvm.Int64(k) + 1023) << 52)


def _exponent(x):
    """frexp(x)[1] for a normal Float64 x > 0."""
    return llvm.Int(llvm.Int64(dr.reinterpret_array(llvm.UInt64, x) >> 52)) - 1022


# -- the scaled problem (reference.rounded.Scaled) -----------------------------

def hypot3(w):
    """|w| as CPython's math.hypot computes it, for max |w_i| in [1/2, 1) (its
    scale is then 1): conformance.bulk.kernels.vector.hypot3 step for step."""
    return hypot_steps([dr.abs(x) for x in w], 134217729.0, dr.sqrt)


def _split_exponent(D):
    """(D 2**-e, e, ok): max |D_i 2**-e| in [1/2, 1), ok where 2**-e is a normal power."""
    e = _exponent(largest([dr.abs(c) for c in D]))
    return tuple(c * _pow2(-e) for c in D), e, (e >= -1021) & (e <= 1022)


def normalized(D):
    """D/|D| as reference.vector.normalized: scaled by a power of two, then
    divided by hypot (D has no subnormal component here, so 2**-e is normal)."""
    w, _, _ = _split_exponent(D)
    n = hypot3(w)
    return tuple(c / n for c in w)


class Scaled:
    """reference.rounded.Scaled on Dr.Jit Float64 arrays; `ok` where the scale
    factors are normal powers of two (the others are left to numpy)."""

    def __init__(self, P, D, C, r, f=None):
        D, e, ok_e = _split_exponent(D)
        f = tuple(P[i] - C[i] for i in range(3)) if f is None else f
        s = _exponent(largest([dr.abs(f[0]), dr.abs(f[1]), dr.abs(f[2]), r]))
        down = _pow2(-s)
        f, r = tuple(c * down for c in f), r * down
        a = dot(D, D)
        b = 2.0 * dot(f, D)
        c = dot(f, f) - r * r
        h = b / (2.0 * a)
        l = (f[0] - D[0] * h, f[1] - D[1] * h, f[2] - D[2] * h)
        l_len = dr.sqrt(dot(l, l))
        discrim = 4.0 * a * (r + l_len) * (r - l_len)
        self.M = _largest_of((*P, *C)) * down
        self.f_big = largest([dr.abs(x) for x in f])
        self.l_error = 2.0 ** -46 * (3.0 * self.f_big + r)
        self.rho = 4.0 * U + self.l_error / dr.abs(r - l_len)
        self.D, self.f, self.r, self.e, self.s, self.down = D, f, r, e, s, down
        self.a, self.b, self.c, self.l_len, self.discrim = a, b, c, l_len, discrim
        self.ok = ok_e & (s >= -1021) & (s <= 1022) & (s - e >= -1022) & (s - e <= 1022)

    def decided(self):
        return dr.isfinite(self.discrim) & (self.r != self.l_len) & (self.rho <= 2.0 ** -10)

    def stable_roots(self):
        """(hit, near, far, R): the stable roots, increasing, and R = sqrt(disc)."""
        hit = ~(self.discrim < 0)
        R = dr.sqrt(dr.select(hit, self.discrim, 0.0))
        q = -0.5 * (self.b + dr.copysign(R, self.b))
        t0, t1 = q / self.a, self.c / q
        swap = t1 < t0
        return hit, dr.select(swap, t1, t0), dr.select(swap, t0, t1), R

    def roots(self):
        """(hit, [(tau, slope, bound)] for the near and the far root)."""
        hit, near, far, R = self.stable_roots()
        return hit, [(near, -R, self.bound(near, R)), (far, R, self.bound(far, R))]

    def excess(self, tau):
        """8 u kappa R, the bound times R (kappa bounded as reference.rounded's)."""
        return (8.0 * U) * (2.0 * self.r * (6.0 * self.M + 3.0 * dr.abs(tau) + self.r))

    def bound(self, tau, R):
        kappa = 2.0 * self.r * (6.0 * self.M + 3.0 * dr.abs(tau) + self.r) / R
        return (8.0 * U) * kappa


# -- binary32 answers: the stable rung in binary64 -----------------------------

def round32(x):
    """The Float64 x rounded once to binary32 (+-inf past the range)."""
    return llvm.Float32(x)


def settle32(t, excess, R):
    """(value, ok): value = t rounded to binary32, and ok where every number
    within the bound E = excess / R of t rounds to it (excess = 8 u kappa R,
    from Scaled.excess), tested without a division: |t - value| + E below
    half the gap from value to its nearer neighbour (the smaller gap used on
    both sides), multiplied through by R > 0, with margins (E widened by
    2**-30, the half gap narrowed by 2**-20) that cover the test's own
    roundings and make it stricter than reference.rounded.settle's (which also
    widens E by 2**-50 |t| for the binary64 sums t -+ E, kept here): a lane
    this accepts, the reference accepts with the same value, and a lane it
    rejects goes to numpy, which asks the reference's question.  The value must
    be at least 2**-125, so that it and the neighbour below are normal
    binary32 numbers (a flushing thread reads a subnormal as 0)."""
    value = round32(t)
    big = dr.abs(value)
    below = dr.reinterpret_array(llvm.Float32, dr.reinterpret_array(llvm.UInt32, big) - 1)
    half = (llvm.Float64(big) - llvm.Float64(below)) * 0.5
    off = dr.abs(t - llvm.Float64(value))
    left = off * R + excess * (1.0 + 2.0 ** -30) + 2.0 ** -50 * dr.abs(t) * R
    ok = dr.isfinite(t) & (big >= 2.0 ** -125) & (big < np.inf) \
        & (left < half * (1.0 - 2.0 ** -20) * R)
    return value, ok


def kernel_binary32(P, D, C, r, normalize):
    """((count, t1, t2), todo) for Float32 inputs: the answers of the lanes the
    binary64 rung settles, and `todo`, the lanes left to conformance.bulk.kernels.rounds_once.
    normalize: a Python bool (one kernel for all rays) or a Bool array."""
    ok = _at_least((*P, *D, *C, r), 32, 2.0 ** -126)
    P, D, C = (tuple(llvm.Float64(c) for c in v) for v in (P, D, C))
    r = llvm.Float64(r)
    if normalize is True:
        D = normalized(D)
    elif normalize is not False:
        unit = normalized(D)
        D = tuple(dr.select(normalize, u, d) for u, d in zip(unit, D))
    problem = Scaled(P, D, C, r)
    hit, near, far, R = problem.stable_roots()
    back = _pow2(problem.s - problem.e)
    answers, settled = [], problem.decided() & ok
    for tau in (near, far):
        value, good = settle32(tau * back, problem.excess(tau) * back, R)
        answers.append(value)
        settled &= ~hit | good
    return lab_convention(types(np.float32), *answers, hit, hit), ~settled


# -- binary32 answers, mostly in binary32 (spec/15, reference.rounded.binary32_roots)

def _cell(v):
    """rounds_once32.cell: the binary32 midpoints either side of v, as Float64."""
    big = dr.abs(v)
    bits = dr.reinterpret_array(llvm.UInt32, big)
    below = llvm.Float64(dr.reinterpret_array(llvm.Float32, bits - 1))
    above = llvm.Float64(dr.reinterpret_array(llvm.Float32, bits + 1))
    big = llvm.Float64(big)
    lo, hi = (big + below) * 0.5, (big + above) * 0.5
    positive = v > 0
    return dr.select(positive, lo, -hi), dr.select(positive, hi, -lo)


def _certified_residual(f, x, r_square, m, with_bound):
    """rounds_once32.certified_residual: (g, bound), the bound only if asked for."""
    p = [xi * m for xi in x]
    w = [fi + pi for fi, pi in zip(f, p)]
    g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
    if not with_bound:
        return g, None
    A = [dr.abs(fi) + dr.abs(pi) for fi, pi in zip(f, p)]
    return g, rounds_once32.BOUND * (((A[0] * A[0] + A[1] * A[1]) + A[2] * A[2]) + r_square)


def kernel_binary32_rung(P, D, C, r, normalize):
    """((count, t1, t2), settled, covered) for Float32 inputs: the binary32 rung.
    `covered`: the lanes whose every value is the calling thread's (the stable
    binary32 roots on jit's common path; there both scale exponents e, s are
    at least jit's least_exponent, -96, so that with _flush_safe's 2**-29
    spread every nonzero D_i and r is a normal binary32 number, which a
    flushing thread converts to Float64 as it is; the binary64 values of the
    rest are never subnormal, spec/12); `settled`: covered lanes the rung
    settles, whose answers are the reference's."""
    T = types(np.float32)
    near, far, hit, tangent, covered = stable_roots(T, P, D, C, r)
    if dr.width(C[0]) == 1:
        # A shared sphere's guard leaves P unasked (a subnormal P_i is lost in the
        # binary32 P_i - C_i); f below is formed again in binary64, where it is not
        # lost and a flushing thread reads it as 0: such lanes are not covered.
        covered &= inputs_normal(T, P)
    ok = hit & ~tangent & dr.isfinite(near) & dr.isfinite(far)
    P, D, C = (tuple(llvm.Float64(c) for c in v) for v in (P, D, C))
    r = llvm.Float64(r)
    f = tuple(P[i] - C[i] for i in range(3))
    r_square = r * r
    if normalize is False:
        n, x = None, D
    else:
        n = dr.sqrt(dot(D, D))
        unit = tuple(d / n for d in D)
        if normalize is True:
            x = unit
        else:
            x = tuple(dr.select(normalize, u, d) for u, d in zip(unit, D))
            n = dr.select(normalize, n, 1.0)
    answers = []
    for sign, tau in ((1.0, near), (-1.0, far)):
        tau = llvm.Float64(tau)
        w = [fi + di * tau for fi, di in zip(f, D)]
        g = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]) - r_square
        slope = 2.0 * dot(w, D)
        t = tau - g / slope
        v = llvm.Float32(t if n is None else t * n)
        big = dr.abs(v)
        ok &= (big >= rounds_once32.LEAST) & (big < np.inf)
        lo, hi = _cell(v)
        positive = v > 0
        g_outer, bound = _certified_residual(f, x, r_square, dr.select(positive, hi, lo), True)
        g_inner, _ = _certified_residual(f, x, r_square, dr.select(positive, lo, hi), False)
        g_lo, g_hi = dr.select(positive, g_inner, g_outer), dr.select(positive, g_outer, g_inner)
        ok &= (sign * g_lo > bound) & (sign * g_hi < -bound)
        answers.append(v)
    return lab_convention(T, *answers, ok, ok), ok & covered, covered


# -- binary64 answers: one Newton step on a double-word residual ---------------

def residual(f, f_error, D, r_square, tau):
    """reference.rounded.residual: (g, W), g = |f + f_error + D tau|^2 - r^2 in
    double-word arithmetic, W the largest |w_i|."""
    hi, lo = r_square
    W = 0.0
    for i in range(3):
        p, p_error = two_product(D[i], tau)
        w, w_error = two_sum(f[i], p)
        w_error = w_error + (f_error[i] + p_error)
        square, square_error = two_product(w, w)
        hi, sum_error = two_sum(hi, square)
        lo = lo + (sum_error + square_error + (2.0 * w + w_error) * w_error)
        W = dr.select(dr.abs(w) > W, dr.abs(w), W)
    return hi + lo, W


def norm(D):
    """reference.rounded.norm: |D| as a double-word (n, n_lo)."""
    hi, lo = 0.0, 0.0
    for x in D:
        square, square_error = two_product(x, x)
        hi, sum_error = two_sum(hi, square)
        lo = lo + (sum_error + square_error)
    n = dr.sqrt(hi)
    square, square_error = two_product(n, n)
    return n, ((hi - square) - square_error + lo) / (2.0 * n)


def settle64(hi, lo, bound):
    """reference.rounded.settle for a binary64 answer: (hi, ok), asking for
    |hi| >= 2**-900 (the reference: 2**-1000) so that a flushed low part or
    bound cannot matter (see the module's docstring)."""
    big = dr.abs(hi)
    ok = dr.isfinite(hi) & dr.isfinite(lo) & (bound < np.inf) & (big >= 2.0 ** -900)
    below = dr.reinterpret_array(llvm.Float64, dr.reinterpret_array(llvm.UInt64, big) - 1)
    half = (big - below) / 2.0
    return hi, ok & (dr.abs(lo) + bound < half * (1.0 - 2.0 ** -20))


BOUND_MARGIN = 1.0 + 2.0 ** -30
"""kernel_binary64's bound times this is at least the reference's: the two differ by
a few roundings of positive terms, each at most 2**-53 relative."""


def kernel_binary64(P, D, C, r, normalize):
    """((count, t1, t2), todo) for Float64 inputs, as kernel_binary32."""
    f = tuple(P[i] - C[i] for i in range(3))
    # P - C and its error term (two_sum) are multiples of the least ulp of the
    # P_i, C_i: normal numbers when every nonzero |P_i|, |C_i| >= 2**-969
    ok = _at_least((*P, *C), 64, 2.0 ** -969) & _at_least((*D, r), 64, 2.0 ** -1022) \
        & dr.isfinite(f[0]) & dr.isfinite(f[1]) & dr.isfinite(f[2])
    problem = Scaled(P, D, C, r, f)
    down = problem.down
    f_error = tuple(two_sum(p, -c)[1] * down for p, c in zip(P, C))
    rho, a, r = problem.rho, problem.a, problem.r
    hit, near, far, R = problem.stable_roots()
    # The bound's three divisions by R per root as products by one reciprocal:
    # a few roundings apart from the reference's bound, which BOUND_MARGIN
    # covers, so a lane this accepts the reference accepts (spec/12)
    to_R = 1.0 / R
    stable = [(tau, slope, problem.excess(tau) * to_R) for tau, slope in ((near, -R), (far, R))]
    if normalize is not False:
        n, n_lo = norm(problem.D)
    r_square = two_product(-r, r)
    back = _pow2(problem.s - problem.e)
    answers, settled = [], problem.decided() & problem.ok & ok
    for tau, slope, first in stable:
        g, W = residual(problem.f, f_error, problem.D, r_square, tau)
        delta = -g / slope
        hi, lo = two_sum(tau, delta)
        g_error = 2.0 ** -100 * (r * r + 3.0 * W * (3.0 * problem.f_big + 3.0 * dr.abs(tau)
                                                    + 3.0 * W))
        bound = ((rho * first + (2.0 * a * first * first + 2.0 * g_error) * to_R)
                 * (1.0 + 2.0 * rho) + 2.0 ** -50 * dr.abs(delta) + 2.0 ** -1060) * BOUND_MARGIN
        given = (hi * back, lo * back, bound * back + 2.0 ** -1074)
        if normalize is not False:
            p, p_error = two_product(hi, n)
            unit_hi, unit_lo = two_sum(p, p_error + (hi * n_lo + lo * n))
            unit_bound = bound * (n + dr.abs(n_lo)) * (1.0 + 4.0 * U) + 2.0 ** -100 * dr.abs(p)
            up = _pow2(problem.s)
            unit = (unit_hi * up, unit_lo * up, unit_bound * up + 2.0 ** -1074)
            given = unit if normalize is True else \
                tuple(dr.select(normalize, x, y) for x, y in zip(unit, given))
        value, good = settle64(*given)
        answers.append(value)
        settled &= ~hit | good
    return lab_convention(types(np.float64), *answers, hit, hit), ~settled


KERNELS = {"binary32": kernel_binary32, "binary64": kernel_binary64}


# -- running them ---------------------------------------------------------------

def to_jit(P, D, C, r, normalize, precision):
    """numpy inputs as the kernel's Dr.Jit arrays (Float32 for binary32 answers);
    normalize a Python bool, or an (N,) array of them (a Bool array)."""
    dtype = np.float32 if precision == "binary32" else np.float64
    Float = llvm.Float32 if precision == "binary32" else llvm.Float64
    with np.errstate(over="ignore"):
        P, D, C = (np.asarray(x, dtype=dtype) for x in (P, D, C))
        r = np.atleast_1d(np.asarray(r, dtype))
    C = np.broadcast_to(C, (1, 3)) if C.ndim == 1 else C

    def columns(v):
        return tuple(Float(np.ascontiguousarray(v[:, i])) for i in range(3))
    normalize = np.asarray(normalize)
    if normalize.ndim == 0:
        normalize = bool(normalize)
    elif normalize.all() or not normalize.any():
        normalize = bool(normalize[0]) if len(normalize) else False
    else:
        normalize = llvm.Bool(normalize)
    return columns(P), columns(D), columns(C), Float(r), normalize


def intersections(precision, P, D, C, r, normalize):
    """((count, t1, t2), (index, rung)) for Dr.Jit inputs (see to_jit), evaluated:
    every answer the exact root rounded once to `precision`; `index` (numpy)
    the lanes numpy answered and `rung` the rung that settled each of them
    (codes of conformance.bulk.kernels.rounds_once.RUNGS; the kernel settled the others, with
    code CODE[precision])."""
    with dr.scoped_set_flag(dr.JitFlag.FastMath, False):
        if precision == "binary32":
            result, todo, again = _binary32_ladder(P, D, C, r, normalize)
        else:
            result, todo = KERNELS[precision](P, D, C, r, normalize)
            dr.eval(*result, todo)
            again = np.zeros(0, np.int64)
    index = dr.compress(todo) if dr.any(todo) else None
    if index is None:
        answered = (np.zeros(0, np.int64), np.zeros(0, np.int8))
    else:
        result, answered = _fallback(result, index, precision, P, D, C, r, normalize)
    # the lanes the binary64 rung settled after the binary32 rung left them
    again = np.setdiff1d(again, answered[0], assume_unique=True)
    return result, (np.concatenate([answered[0], again]),
                    np.concatenate([answered[1], np.full(len(again), BINARY64_RUNG, np.int8)]))


NUMPY_RETRY = 256
"""Up to this many lanes the binary32 rung covers and leaves go straight to numpy
(the same rungs: numpy's binary64 rung is kernel_binary32's), not to a second kernel."""


def _gather(x, index):
    return x if dr.width(x) == 1 else dr.gather(type(x), x, index)


def _binary32_ladder(P, D, C, r, normalize):
    """(result, todo, again): the binary32 rung on every lane; the binary64 rung
    (kernel_binary32) on the lanes it covered but did not settle, `again`
    (numpy indices); todo, the lanes left to numpy: those the binary32 rung
    did not cover (numpy's binary32 rung may settle them: the reference's rung)
    and those neither settled."""
    result, settled, covered = kernel_binary32_rung(P, D, C, r, normalize)
    retry = covered & ~settled
    dr.eval(*result, settled, covered, retry)
    todo = ~covered
    few = dr.count(retry)[0] if dr.width(retry) else 0
    if few <= NUMPY_RETRY:
        # a second kernel's tracing, gathers and launch cost more than numpy's
        # ladder on a few lanes, whose binary64 rung settles them as it would
        return result, todo | retry, np.zeros(0, np.int64)
    index = dr.compress(retry)
    flags = normalize if isinstance(normalize, bool) else dr.gather(llvm.Bool, normalize, index)
    args = tuple(tuple(_gather(c, index) for c in v) for v in (P, D, C))
    second, left = kernel_binary32(*args, _gather(r, index), flags)
    dr.eval(*second, left)
    for target, value in zip(result, second):
        dr.scatter(target, value, index)
    dr.scatter(todo, left, index)
    dr.eval(*result, todo)
    return result, todo, np.array(index, dtype=np.int64)


def _fallback(result, index, precision, P, D, C, r, normalize):
    """result with the lanes `index` answered by conformance.bulk.kernels.rounds_once (numpy)."""
    def take(x):
        x = x if dr.width(x) == 1 else dr.gather(type(x), x, index)
        return np.array(x, dtype=np.float64)
    n = dr.width(index)
    def rows(v):
        return np.broadcast_to(np.stack([take(c) for c in v], axis=-1), (n, 3))
    flags = np.broadcast_to(normalize if isinstance(normalize, bool)
                            else np.array(dr.gather(llvm.Bool, normalize, index)), (n,))
    radius = np.broadcast_to(take(r), (n,))
    count, t1, t2, rung = slow.kernel(rows(P), rows(D), rows(C), radius, flags, precision)
    for target, value in zip(result, (count, t1, t2)):
        dr.scatter(target, type(target)(value), index)
    dr.eval(*result)
    return result, (np.array(index, dtype=np.int64), rung)


def solve(P, D, C, r, normalize, precision):
    """conformance.bulk.kernels.rounds_once.solve, compiled: ((count, t1, t2), rung) as numpy
    arrays, the inputs checked as there (binary32 answers: inputs rounded to
    binary32)."""
    from .sphere import check_rays, check_spheres, rays, spheres
    if precision not in CODE:
        raise ValueError(f"precision must be 'binary32' or 'binary64', not {precision!r}")
    dtype = np.float32 if precision == "binary32" else np.float64
    P, D, n = rays(P, D, dtype)
    C, r = spheres(C, r, dtype, n)
    check_rays(P, D)
    check_spheres(C, r)
    normalize = np.broadcast_to(np.asarray(normalize), (n,))
    if normalize.dtype != bool:
        raise TypeError("normalize must be True, False or an (N,) array of them")
    out = dtype
    if n == 0:
        return (np.zeros(0, np.int8), np.zeros(0, out), np.zeros(0, out)), np.zeros(0, np.int8)
    (count, t1, t2), (index, fallback) = intersections(
        precision, *to_jit(P, D, C, r, normalize, precision))
    rung = np.full(n, CODE[precision], np.int8)
    rung[index] = fallback
    return (np.array(count, dtype=np.int8), np.array(t1, dtype=out),
            np.array(t2, dtype=out)), rung


def intersections_binary32(P, D, C, r, normalize=True):
    """(count, t1, t2) as numpy arrays: conformance.bulk.kernels.rounds_once.intersections_binary32, compiled."""
    return solve(P, D, C, r, normalize, "binary32")[0]


def intersections_binary64(P, D, C, r, normalize=True):
    """(count, t1, t2) as numpy arrays: conformance.bulk.kernels.rounds_once.intersections_binary64, compiled."""
    return solve(P, D, C, r, normalize, "binary64")[0]

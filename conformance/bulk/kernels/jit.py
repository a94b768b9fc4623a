"""The same evaluators as batch.sphere, compiled: one fused Dr.Jit LLVM kernel per call.

numpy runs each operation of the formula as its own pass over memory, so
its cost grows with the number of operations (the stable formula has about
three times the lab's) and it runs on one core.  Dr.Jit, which Mitsuba
already brings, traces the same operations and compiles them into a single
vectorized kernel over both cores: a ray's inputs are read once, its
results written once, and everything between stays in registers.  The
operations are those of batch.sphere in the same order — fast-math is off,
so LLVM neither fuses a*b + c into an fma nor reorders — but for a few that
give the same bits by a reason stated where they are (h = (b/2)/a, a +0
center coordinate not subtracted), and the functions return the same bits
(tests/test_batch_jit.py checks it).

Dr.Jit has no frexp or ldexp; they are built here from the bits of the
floats, rounding exactly as the C functions do.
"""
import drjit as dr
import numpy as np
from drjit import llvm

from .sphere import NO_HIT
from .vector import resolve_dtype


class Types:
    """The Dr.Jit array types, bit layout and constants of one precision."""

    def __init__(self, dtype):
        self.dtype = dtype
        info = np.finfo(dtype)
        self.mant = info.nmant                      # stored significand bits
        self.bias = info.maxexp - 1                 # exponent bias
        wide = dtype == np.float64
        self.Float = llvm.Float64 if wide else llvm.Float
        self.UInt = llvm.UInt64 if wide else llvm.UInt
        self.Int = llvm.Int64 if wide else llvm.Int
        self.Bool = llvm.Bool
        self.least_normal = float(info.tiny)
        # kernel_stable's flush guard: K, the least nonzero |P_i|, |C_i|, the least l.l
        self.flush_guard = (399, 2.0 ** -960, 2.0 ** -960) if wide else (29, 2.0 ** -100, 2.0 ** -98)
        # the guard's least scale exponents e, s (the largest |D_i|, and of |f_i|, r, at
        # least 2**(K + 1 - bias)) and least unscaling s - e
        self.least_exponent = self.flush_guard[0] + 2 - self.bias
        self.least_unscaling = -168 if wide else -40

    def frexp_exponent(self, x):
        """frexp(x)[1] for x >= 0 (0 for x = 0 and for inf, as C's frexp)."""
        lift = 64 if self.dtype == np.float64 else 32
        sub = x < float(np.finfo(self.dtype).tiny)
        y = dr.select(sub, x * float(2.0 ** lift), x)
        biased = self.Int(dr.reinterpret_array(self.UInt, y) >> self.mant)
        e = biased - (self.bias - 1) - dr.select(sub, lift, 0)
        return llvm.Int(dr.select((x == 0) | dr.isinf(x), 0, e))

    def exponent_of_normal(self, x):
        """frexp(x)[1] for a normal x > 0: the exponent field, unbiased.  (For
        a subnormal x it gives 1 - bias, for inf bias + 2: callers test it.)"""
        return llvm.Int(self.Int(dr.reinterpret_array(self.UInt, x) >> self.mant)) \
            - (self.bias - 1)

    def pow2_normal(self, k):
        """2**k for 1 - bias <= k <= bias: the exponent field k + bias."""
        return dr.reinterpret_array(self.Float, self.UInt(self.Int(k) + self.bias) << self.mant)

    def pow2(self, k):
        """2**k for integer k from the smallest subnormal to the largest normal power."""
        k = self.Int(k)
        normal = self.UInt(dr.clip(k + self.bias, 1, 2 * self.bias)) << self.mant
        subnormal = self.UInt(1) << self.UInt(dr.clip(k + self.bias - 1 + self.mant, 0, self.mant))
        return dr.reinterpret_array(self.Float, dr.select(k >= 1 - self.bias, normal, subnormal))

    def ldexp(self, v, k):
        """v * 2**k rounded once, as C's ldexp, for k down to -(bias + mant + 1):
        scaling up is exact in two steps; scaling down is `down`."""
        k = self.Int(k)
        k1 = k >> 1
        return dr.select(k < 0, self.down(v, k), v * self.pow2(k1) * self.pow2(k - k1))

    def down(self, v, k):
        """v * 2**k for k < 0, rounded once.  Where 2**k is subnormal, Dr.Jit's
        worker threads read it as 0 (they flush subnormals), so it is applied as
        two normal halves when v * 2**(k/2) is normal: that product is exact and
        the second rounds once, as the one product would.  (A subnormal result
        is flushed on those threads all the same: chapter 12.)"""
        k1 = k >> 1
        half = v * self.pow2(k1)
        two = (k < 1 - self.bias) & (k1 >= 1 - self.bias) \
            & (dr.abs(half) >= float(np.finfo(self.dtype).tiny))
        return dr.select(two, half * self.pow2(k - k1), v * self.pow2(k))

    def ldexp_many(self, values, k):
        """ldexp(v, k) for each value, all by the same k.  While 2**k is a binary
        number (normal or subnormal) one multiplication by it is C's ldexp —
        it rounds once, or is exact going up; the other k, rare, take a
        branch (see _branch) to `ldexp_any`."""
        k = self.Int(k)
        fast = tuple(dr.select(k < 0, self.down(v, k), v * self.pow2(k)) for v in values)
        rare = (k > self.bias) | (k < -(self.bias + self.mant))
        return _branch(rare, lambda k, *vs: tuple(self.ldexp_any(v, k) for v in vs),
                       (llvm.Int(k), *values), fast)

    def ldexp_any(self, v, k):
        """v * 2**k rounded once for any integer k (unscaling a root, where k
        spans twice the exponent range): v = m 2**E exactly with m in [1/2, 1),
        then m 2**(E + k), which rounds once or is below half the smallest
        subnormal (then +-0)."""
        E = self.frexp_exponent(dr.abs(v))
        m = self.ldexp(v, -E)
        j = self.Int(E) + self.Int(k)
        low = -(self.bias + self.mant)             # the smallest subnormal's exponent
        result = dr.select(j < low, v * 0.0, self.ldexp(m, dr.maximum(j, low)))
        return dr.select(dr.isfinite(v), result, v)


def dot(u, w):
    """u.w of two triples of Dr.Jit arrays, summed left to right."""
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def largest(values, numbers=False):
    """C's `m = 0; if (x > m) m = x;` over the values: skips NaNs.  (Not
    dr.maximum: LLVM 14's x86 backend cannot select its fmaximum.)  numbers:
    the values are magnitudes none of which is NaN, so m may start as the
    first (one comparison fewer, the same number)."""
    m = values[0] if numbers else 0.0
    for x in values[1 if numbers else 0:]:
        m = dr.select(x > m, x, m)
    return m


def _split_exponent(T, v):
    big = largest([dr.abs(c) for c in v])
    e = T.frexp_exponent(big)
    return T.ldexp_many(v, -e), e


def _plus_zero(t):
    """t + 0.0, which turns -0.0 into +0.0; Dr.Jit folds `t + 0.0` to t."""
    return dr.select(t == 0, 0.0, t)


def _branch(cond, compute, args, otherwise):
    """compute(*args) where cond holds, else `otherwise` (a value or a tuple of
    them, like compute's result): a symbolic conditional, which Dr.Jit's LLVM
    backend compiles to a branch taken only by packets with a lane that needs
    it (a select would compute it everywhere).  Every lane computes exactly
    what it would without the branch."""
    many = isinstance(otherwise, tuple)
    rest = otherwise if many else (otherwise,)
    n = len(rest)
    result = dr.if_stmt(args + rest, cond,
                        lambda *a: tuple(compute(*a[:-n])), lambda *a: a[-n:])
    result = tuple(result) if isinstance(result, (tuple, list)) else (result,)
    return result if many else result[0]


def lab_convention(T, first, second, has_first, has_second):
    valid1 = has_first & (first >= 0) & (first < np.inf)
    valid2 = has_second & (second >= 0) & (second < np.inf)
    valid2 = valid2 & ~(valid1 & (second == first))   # equal roots: one intersection
    count = llvm.Int(valid1) + llvm.Int(valid2)
    first, second = _plus_zero(first), _plus_zero(second)
    t1 = dr.select(valid1, first, dr.select(valid2, second, NO_HIT))
    t2 = dr.select(valid1 & valid2, second, NO_HIT)
    return count, T.Float(t1), T.Float(t2)


def kernel_naive(T, P, D, C, r):
    """The lab's formula on triples of Dr.Jit arrays: (count, t1, t2)."""
    a = dot(D, D)
    b = 2.0 * (dot(P, D) - dot(D, C))
    c = dot(P, P) + dot(C, C) - 2.0 * dot(P, C) - r * r
    disc = b * b - 4.0 * a * c
    hit = ~(disc < 0)
    tangent = disc == 0
    root = dr.sqrt(dr.select(hit, disc, 0.0))
    # One division for the near root, whichever branch: (-b)/(2a) and
    # (-b - root)/(2a) share their divisor, so selecting the dividend first
    # gives the same bits with one division less.
    near = dr.select(tangent, -b, -b - root) / (2.0 * a)
    far = (-b + root) / (2.0 * a)
    return lab_convention(T, near, far, hit, hit & ~tangent)


def _scale_sphere(T, f, r):
    """(f 2**-s, r 2**-s, s) with the largest of |f_i|, r in [1/2, 1)."""
    s = T.frexp_exponent(largest([dr.abs(f[0]), dr.abs(f[1]), dr.abs(f[2]), r]))
    *f, r = T.ldexp_many((*f, r), -s)
    return tuple(f), r, s


def roots(T, D, f, r):
    """Chapter 5's roots of the scaled problem: (near, far, hit, tangent, l.l),
    l.l for the flush guard (see kernel_stable)."""
    a = dot(D, D)
    half_b = dot(f, D)
    b = 2.0 * half_b
    c = dot(f, f) - r * r
    # h = b/2a as (b/2)/a: the same quotient, rounded once (b/2 and 2a are
    # exact in the scaled problem, where |f.D| <= 3), one product fewer
    h = half_b / a
    l = (f[0] - D[0] * h, f[1] - D[1] * h, f[2] - D[2] * h)
    squares = dot(l, l)
    return (*finish_roots(a, b, c, h, r, dr.sqrt(squares)), squares)


def finish_roots(a, b, c, h, r, l_len):
    """The roots from the coefficients, h = b/2a and |l| (l the vector from the
    center to the ray's closest point): the discriminant 4a(r + |l|)(r - |l|),
    then q and the two quotients.  bench.profile calls it with cheaper h, |l|."""
    discrim = 4.0 * a * (r + l_len) * (r - l_len)
    hit = ~(discrim < 0)
    tangent = discrim == 0
    q = -0.5 * (b + dr.copysign(dr.sqrt(dr.select(hit, discrim, 0.0)), b))
    t0, t1 = q / a, c / q
    swap = t1 < t0
    # -b/(2a) is -h exactly: negation commutes with correctly rounded division.
    near = dr.select(tangent, -h, dr.select(swap, t1, t0))
    far = dr.select(swap, t0, t1)
    return near, far, hit, tangent


def _difference(T, P, C, r):
    """(f, r 2**-p, p) as batch.sphere.difference: P/2 - C/2, r/2 and p = 1
    where P - C overflows.  (Halving r first, then scaling it by 2**-s, rounds
    once as ldexp(r, -1 - s) does: r/2 is inexact only for a subnormal r, and
    then, beside an |f| above 2**1022, r 2**-(1+s) is 0 either way.)"""
    f = [P[i] - C[i] for i in range(3)]
    over = ~(dr.isfinite(f[0]) & dr.isfinite(f[1]) & dr.isfinite(f[2]))
    f = tuple(dr.select(over, P[i] * 0.5 - C[i] * 0.5, f[i]) for i in range(3))
    return f, dr.select(over, r * 0.5, r), llvm.Int(dr.select(over, 1, 0))


def _stable_any(T, D, f, r, p):
    """The roots with frexp and ldexp as C's at every magnitude: subnormal or
    infinite largest components, scale factors beyond the normal powers."""
    D, e = _split_exponent(T, D)
    f, r, s = _scale_sphere(T, f, r)
    near, far, hit, tangent, _ = roots(T, D, f, r)
    near, far = T.ldexp_many((near, far), s + p - e)
    return near, far, hit, tangent


def _least_bits(T, magnitudes):
    """The least of bits(m) - 1 over the magnitudes |v|, as unsigned integers: a
    zero wrapped to the top, every other |v| in order — a subnormal too, since
    bits are integers, which no flushing thread touches."""
    low = None
    for m in magnitudes:
        x = dr.reinterpret_array(T.UInt, m) - 1
        low = x if low is None else dr.minimum(low, x)
    return low


def _bits_of(T, x):
    """The bits of the number x (a Python float) in T's format."""
    return int(np.array(x, T.dtype).view(np.uint64 if T.dtype == np.float64 else np.uint32))


def _shared(T, C):
    """The center of a sphere shared by every ray (C of width 1) as numpy, else None."""
    return np.array([x[0] for x in C], T.dtype) if dr.width(C[0]) == 1 else None


def _from_center(P, C, c):
    """f = P - C, as the kernel forms it (c: _shared's center).  A coordinate +0
    of a shared center subtracts nothing: P_i - (+0) is P_i exactly."""
    return tuple(P[i] if c is not None and c[i] == 0 and not np.signbit(c[i]) else P[i] - C[i]
                 for i in range(3))


def inputs_normal(T, values):
    """Where every nonzero |v| of `values` is at least the flush guard's least input
    (2**-100 at binary32): from their bits, as _flush_safe asks it of P and C."""
    return _least_bits(T, [dr.abs(x) for x in values]) >= _bits_of(T, T.flush_guard[1]) - 1


def _flush_safe(T, P, C, c, r, D_abs, f_abs, D_big, f_big, squares):
    """<<No flushed subnormal>>: margins (integer arrays) that are all >= 0 where
    no value kernel_stable computes is subnormal, or a subnormal one changes no
    result bit (spec/12, "Subnormals on Dr.Jit's threads"), so the worker
    threads, which flush subnormal results to 0 and read subnormal operands as
    0, give the calling thread's bits.  With stable_roots' least scale
    exponents (the largest |D_i|, and the largest of the |f_i| and r, at least
    2**(K + 1 - bias): 2**-97, 2**-623 at binary64) and least unscaling:

    * every nonzero |D_i| within 2**-K of the largest, and every nonzero |f_i|
      and r within 2**-K of theirs (K = 29, 399): the scaled problem's nonzero
      values are then at least 2**-(K+1), b and c 0 or at least 2**-83, h,
      the l_i 0 or at least 2**-115, the discriminant 0 or at least 2**-102
      and the roots 0 or at least 2**-86 (2**-854 at binary64);
      the products D_i h may be subnormal at binary64, where flushing one
      changes no l_i but one whose f_i is 0 — whose square is below the next;
    * l.l at least 2**-98 (2**-960): each l_i**2 is then normal or, flushed,
      lost in a sum it could not change;
    * f = P - C the calling thread's, 0 or normal, on every thread: for
      spheres of their own, every nonzero |P_i|, |C_i| at least 2**-100
      (2**-960 at binary64); for a sphere shared by every ray, checked once,
      here, every nonzero |C_i| at least that (a subnormal P_i is then lost in
      P_i - C_i, and a normal one leaves a difference 0 or normal), and where
      C_i is 0 the spread is asked of P_i's bits, not of f_i's (a flushing
      thread reads a subnormal P_i as 0).

    Every test is on bits (integers, which no thread flushes) or a comparison
    with a normal number, and where the worker threads pass them the calling
    thread's D_big, f_big, e and s are theirs: the tests are the calling
    thread's.  A margin is a difference of integers, all of them combined
    with one OR: its sign bit is set where any is negative."""
    K, inputs, squares_least = T.flush_guard
    spread = (K << T.mant) + 1
    if c is None:
        values = f_abs
        margins = [dr.select(inputs_normal(T, (*P, *C)), T.Int(0), T.Int(-1))]
    elif ((c != 0) & (np.abs(c) < T.dtype(inputs))).any():
        return [T.Int(-1)]
    else:
        values = [dr.abs(P[i]) if c[i] == 0 else f_abs[i] for i in range(3)]
        margins = []
    D_spread, f_spread = (T.Int(_least_bits(T, magnitudes)) - T.Int(dr.reinterpret_array(T.UInt, big))
                          for magnitudes, big in ((D_abs, D_big), (values + [r], f_big)))
    margins.append(dr.minimum(D_spread, f_spread) + spread)
    margins.append(T.Int(dr.reinterpret_array(T.UInt, squares)) - _bits_of(T, squares_least))
    return margins


def _all_nonnegative(margins):
    """Where every margin (integer arrays, of one width or two) is >= 0: one OR
    per width, and its sign."""
    by_type = {}
    for m in margins:
        by_type[type(m)] = m if type(m) not in by_type else by_type[type(m)] | m
    covered = None
    for m in by_type.values():
        covered = m >= 0 if covered is None else covered & (m >= 0)
    return covered


RARE = -1
"""kernel_stable's count on the rays it does not cover: marked in the count, which the
kernel writes anyway, they cost it no mask of their own."""


def kernel_stable(T, P, D, C, r):
    """The stable formula on the common path: ((count, t1, t2), rare), the count
    RARE on the rays it does not cover, which _redo_rare recomputes, and `rare`
    (count == RARE) those rays: evaluate the result first, and `rare` reads
    the count it wrote."""
    near, far, hit, tangent, covered = stable_roots(T, P, D, C, r)
    count, t1, t2 = lab_convention(T, near, far, hit, hit & ~tangent)
    count = dr.select(covered, count, RARE)
    return (count, t1, t2), count == RARE


def stable_roots(T, P, D, C, r):
    """(near, far, hit, tangent, covered): kernel_stable's roots before the lab's
    conventions, `covered` where they are the calling thread's bits (the
    others: see kernel_stable)."""
    c = _shared(T, C)
    f = _from_center(P, C, c)
    # (checked inputs: no NaN among them, nor in P - C)
    D_abs, f_abs = [dr.abs(x) for x in D], [dr.abs(x) for x in f]
    D_big = largest(D_abs, numbers=True)
    f_big = largest(f_abs + [r], numbers=True)
    e, s = T.exponent_of_normal(D_big), T.exponent_of_normal(f_big)
    # <<The common case>>: both largest magnitudes normal numbers and every
    # scale factor (2**-e, 2**-s, 2**(s - e)) a normal power of two.  Then
    # frexp's exponent is the exponent field, and C's ldexp is one product
    # with the power built from its bits: the very operations of _stable_any,
    # without its selects for subnormals and infinities.  The flush guard
    # asks more: e and s at least T.least_exponent, and the unscaling
    # 2**(s - e) at least 2**-40 (2**-168 at binary64), so that a root,
    # 0 or at least 2**-86 (2**-854) in the scaled problem, stays 0 or normal
    # (see _flush_safe).  The other rays, and those _flush_safe does not pass,
    # are marked `rare` and recomputed by _redo_rare.
    lo, hi = T.least_exponent, T.bias - 1
    common = [dr.minimum(e, s) - lo, hi - dr.maximum(e, s), (s - e) - T.least_unscaling,
              T.bias - (s - e)]
    to_D, to_f = T.pow2_normal(-e), T.pow2_normal(-s)
    near, far, hit, tangent, squares = roots(T, tuple(x * to_D for x in D),
                                              tuple(x * to_f for x in f), r * to_f)
    back = T.pow2_normal(s - e)
    margins = common + _flush_safe(T, P, C, c, r, D_abs, f_abs, D_big, f_big, squares)
    return near * back, far * back, hit, tangent, _all_nonnegative(margins)


def kernel_stable_rare(T, P, D, C, r):
    """The rays off the common path, by _stable_any, in a kernel of their own
    (the evaluator's rare rays take numpy's instead: see _redo_rare)."""
    f, r, p = _difference(T, P, C, r)
    near, far, hit, tangent = _stable_any(T, D, f, r, p)
    return lab_convention(T, near, far, hit, hit & ~tangent)


def _redo_rare(T, result, rare, P, D, C, r):
    """result with the rare rays recomputed by numpy's evaluator (batch.sphere),
    which keeps subnormal numbers: the bits the compiled one gives on the
    calling thread alone (tests/test_batch_jit.py), and on every thread.
    Not a branch inside the kernel: Dr.Jit's symbolic conditional, even when
    no packet takes it, cost a third of the kernel's throughput
    (bench.profile); the rare rays, compressed, cost nothing without them.
    Whether there are any is asked of the count (its least is RARE): one
    reduction over what the kernel wrote, no mask evaluated first."""
    if dr.min(result[0])[0] > RARE:
        return result
    from .sphere import kernel_stable as numpy_stable
    index = dr.compress(rare)
    n = dr.width(index)

    def take(x):
        x = x if dr.width(x) == 1 else dr.gather(type(x), x, index)
        return np.broadcast_to(np.array(x, dtype=T.dtype), (n,))
    count, t1, t2 = numpy_stable(tuple(map(take, P)), tuple(map(take, D)),
                                 tuple(map(take, C)), take(r))
    for target, value in zip(result, (count.astype(np.int32), t1, t2)):
        dr.scatter(target, type(target)(value), index)
    return result


KERNELS = {"naive": kernel_naive, "stable": kernel_stable}
_TYPES = {}


def types(dtype):
    dtype = resolve_dtype(dtype)
    if dtype not in _TYPES:
        _TYPES[dtype] = Types(dtype)
    return _TYPES[dtype]


def to_jit(P, D, C, r, dtype):
    """numpy inputs (already checked, e.g. by batch.sphere.rays/spheres) as Dr.Jit arrays."""
    T = types(dtype)
    P, D, C = (np.asarray(x, dtype=T.dtype) for x in (P, D, C))
    C = np.broadcast_to(C, (1, 3)) if C.ndim == 1 else C
    def columns(v):
        return tuple(T.Float(np.ascontiguousarray(v[:, i])) for i in range(3))
    return columns(P), columns(D), columns(C), T.Float(np.atleast_1d(np.asarray(r, T.dtype)))


def intersections(formula, P, D, C, r, dtype):
    """(count, t1, t2) as Dr.Jit arrays for Dr.Jit inputs (see to_jit), evaluated."""
    T = types(dtype)
    with dr.scoped_set_flag(dr.JitFlag.FastMath, False):
        if formula == "stable":
            result, rare = kernel_stable(T, P, D, C, r)
            dr.eval(*result)
            result = _redo_rare(T, result, rare, P, D, C, r)
        else:
            result = KERNELS[formula](T, P, D, C, r)
        dr.eval(*result)
    return result


def intersections_numpy(formula, P, D, C, r, dtype=np.float64):
    """The compiled evaluator on numpy inputs, returning numpy (count, t1, t2)."""
    from .sphere import check_rays, check_spheres, rays, spheres
    dtype = resolve_dtype(dtype)
    P, D, n = rays(P, D, dtype)
    C, r = spheres(C, r, dtype, n)
    check_rays(P, D)
    check_spheres(C, r)
    if n == 0:
        return np.zeros(0, np.int8), np.zeros(0, dtype), np.zeros(0, dtype)
    count, t1, t2 = intersections(formula, *to_jit(P, D, C, r, dtype), dtype)
    return (np.array(count, dtype=np.int8), np.array(t1, dtype=dtype),
            np.array(t2, dtype=dtype))

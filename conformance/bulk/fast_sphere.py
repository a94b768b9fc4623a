"""The sphere's cases on arrays: expected values, intervals and outcomes, settled with proof.

`columns(P, D, C, r, normalize, precision)` gives, for N sphere cases, the
arrays that conformance/bulk/columns.py's `from_cases` lays out from the
exact generator's records (conformance/generator/sphere.py) — the expected
answer (kind, count, value0, value1) and the outcome row of each case
(case, rank, error, flags, count, t_lo0, t_hi0, t_lo1, t_hi1) — and a mask
`settled`: on every settled row those arrays are the generator's, bit for
bit; the others are left for the exact generator (the caller rebuilds
them, and their outcome rows: a case the generator gives acceptable
outcomes is never settled, so a settled case has exactly one outcome row,
rank 0, no flag).

How a row is settled.  The generator's outcome of a case that is off
tangency, with each root certainly in or certainly out of [0, top] and two
kept roots whose intervals are apart, is the valid outcome alone
(sphere_fast.py, the branch `apart or gap > Ku * cond`); its intervals are
binary64 operations, in a fixed order (spec/13, "The bounds' arithmetic"),
on the roots and on operands some of which are exact quantities rounded
once — the normals at the hits, r / |w.D| — and the unit direction, which is
math.hypot's.  Two stages, as Ziv's, each settling only what it proves:

* the first (_bounds_stage) rounds the roots once (kernels/rounds_once.py's
  refined rung and its Ziv test) and only bounds every other operand, in
  binary64 with its rounding errors counted: the generator's operations,
  each monotone in those operands, are done from the low ends and from the
  high ends, and the row settles where both give the same interval ends.
  A faithful hypot is all it assumes of math.hypot, so its rows are the
  same under CPython 3.10/3.11's algorithm and 3.12's (which differ);
* the second (_exact_stage), on the rows the first leaves (far spheres,
  cases near the threshold of `apart`), works in double-word arithmetic
  (fast_double_word): the roots again by the chord where the refined rung
  fails, the normals and r / |w.D| bounded as in the first stage but to
  about 2**-100, and the tangency decision made as sphere_fast makes it —
  `apart`, then cond against g0, then the gap — on operands rounded once
  where Ziv's test proves it, hypot as the running Python's
  (kernels/vector.python_hypot3).

In both, each rule that decides the shape of the outcome is decided only
where it is proved on the row: tangency; the `exact` flag, ruled out by a
necessary condition of exactness.sphere_exact (an intermediate of the lab's
quadratic or of object space that is no number of the precision); no root
near 0 or past the precision's largest number (its interval on one side);
no merged or close roots (two intervals apart); no input outside
[2**-300, 2**300] (where sphere_fast may hand the case to the general path).
Everything else is left unsettled.
"""
from typing import NamedTuple

import numpy as np

from ..operations import ANSWER_KINDS, NO_HIT, OPERATIONS, OUTCOME_COLUMNS
from ..precision import BINARY32, BY_NAME
from ..generator.tolerance import K
from .columns import binary32_rows
from . import fast_double_word as dw
from .kernels.rounds_once import refined_scaled_roots, settle, two_product, two_sum, \
    unscaled_roots
from .kernels import chunks
from .kernels.vector import pow2, python_hypot3

_HITS = ANSWER_KINDS.index("hits")
_SMALL, _BIG = 2.0 ** -300, 2.0 ** 300     # inputs outside are left to the generator


def in_chunks(compute, arrays, grade, n, operation):
    """FastColumns of compute(*slices, grade, offset) -> FastColumns over slices of the rows
    (kernels/chunks.py: cache-sized slices, on every core; every operation is per row), in
    the operations table's columns of `operation`, the outcome rows' `case` numbering the
    rows of the whole."""
    form = OPERATIONS[operation].layout.form
    expected = ("kind", *(c.name for c in form.answer))
    outcomes = tuple(c.name for c in (*OUTCOME_COLUMNS, *form.outcome))
    kinds = [np.int64] + [_DTYPES[c.typecode] for c in (*form.answer, *OUTCOME_COLUMNS,
                                                          *form.outcome)] + [bool]

    def work(*slices):
        *parts, grade, offset = slices
        with np.errstate(all="ignore"):
            got = compute(*parts, grade, offset)
        return (*(got.expected[k] for k in expected), *(got.outcomes[k] for k in outcomes),
                got.settled)

    if n <= chunks.CHUNK:        # one slice: the arrays as computed, no copies
        with np.errstate(all="ignore"):
            got = compute(*arrays, grade, 0)
        got.outcomes["case"] = np.arange(n, dtype=np.int64)
        return got
    out = chunks.evaluate(work, n, arrays, (grade,), kinds)
    got = FastColumns(dict(zip(expected, out)), dict(zip(outcomes, out[len(expected):-1])),
                      out[-1])
    got.outcomes["case"] = np.arange(n, dtype=np.int64)
    return got


_DTYPES = {"d": np.float64, "q": np.int64}


class FastColumns(NamedTuple):
    """The fast path's arrays for N cases: `expected` and `outcomes` as columns.from_cases
    lays them out (one outcome row per case, rank 0), meaningful where `settled`."""
    expected: dict
    outcomes: dict
    settled: np.ndarray


# ---- the generator's binary64 pieces on arrays -----------------------------------

def _exponent(*xs):
    """math.frexp(max |x|)[1] per row."""
    big = np.abs(xs[0])
    for x in xs[1:]:
        big = np.maximum(big, np.abs(x))
    return np.frexp(big)[1]


def ulp(x):
    """precision.BINARY64.ulp (math.ulp) of finite x below the largest binary64, per row."""
    return np.spacing(np.abs(x))


def ulp32(x):
    """precision.ulp32 of finite x, per row (tests/test_bulk_fast_sphere.py ties the two)."""
    e = np.frexp(np.abs(x))[1]
    return np.where(x == 0, 2.0 ** -149, pow2(np.clip(e - 24, -149, 1000), np.float64))


def unit_direction(D0, D1, D2):
    """tolerance.unit_direction per row, for |D| within binary64's normal range:
    (|D|, D0/|D|, D1/|D|, D2/|D|), |D| = hypot(D 2**-e) 2**e."""
    e = _exponent(D0, D1, D2)
    down = pow2(-e, np.float64)
    length = python_hypot3(D0 * down, D1 * down, D2 * down) * pow2(e, np.float64)
    return length, D0 / length, D1 / length, D2 / length


def exact_ruled_out(P, D, C, r, precision, rows):
    """`rows` where the case is certainly not `exact` at the precision (below): the test of
    o = (P - C) / r first, which rules out nearly every case, then the rest on the rows
    it leaves."""
    out = rows.copy()
    narrow = precision is BINARY32
    first = np.zeros(len(r), bool)
    for i in range(3):
        f, f_error = two_sum(P[i], -C[i])
        o = f / r
        p, p_error = two_product(o, r)
        first |= _inexact(f, f_error, narrow) | _inexact(o, (p - f) + p_error, narrow)
    rest = np.flatnonzero(rows & ~first)
    out[rest] = _exactness_ruled_out(*(tuple(x[rest] for x in v) for v in (P, D, C)),
                                     r[rest], precision)
    return out


def _inexact(value, error, narrow):
    """The exact value + error (a binary64 number and its exact error term) is no number
    of the precision (binary32 where narrow)."""
    if not narrow:
        return error != 0
    return (error != 0) | (value.astype(np.float32).astype(np.float64) != value)


def _exactness_ruled_out(P, D, C, r, precision):
    """Necessary conditions of exactness.sphere_exact failing, per row, so that the row is
    not `exact` at the precision: some intermediate that a formulation of the catalogue
    always forms is no number of the precision — a product or a partial sum of the
    lab's quadratic (its dot products, b*b, a*c: exactness._lab_sphere), or a
    coordinate of f = P - C or of
    o = (P - C) / r (exactness._object_space_c).  The inputs are within [2**-300, 2**300]
    or 0, so each product, quotient and sum below and its error term are exact in
    binary64; at binary32 the inputs are binary32 numbers, and an exact binary64 value is
    a binary32 number exactly when casting it to binary32 keeps it."""
    narrow = precision is BINARY32

    def inexact(value, error):
        return _inexact(value, error, narrow)

    out = np.zeros(len(r), bool)
    dots = []
    for u, v in ((P, P), (C, C), (P, C), (D, D), (P, D), (D, C)):
        # the lab's dot products: each product, and every partial sum of every order
        # (exactness.Arithmetic.total; the sum of three given each pair's is exact)
        x = [two_product(u[i], v[i]) for i in range(3)]
        for value, error in x:
            out |= inexact(value, error)
        x = [value for value, _ in x]
        for i, j in ((0, 1), (0, 2), (1, 2)):
            out |= inexact(*two_sum(x[i], x[j]))
        out |= inexact(*two_sum(x[0] + x[1], x[2]))
        dots.append((x[0] + x[1]) + x[2])
    PP, CC, PC, a, PD, DC = dots
    rr = r * r
    out |= inexact(*two_product(r, r))
    # and the lab's b*b and a*c (exactness._lab_sphere).  Each float here is the exact
    # intermediate unless one of the sums or products it was formed by is inexact —
    # then a partial sum of the lab's is no number of the precision, and the row is
    # ruled out by that — so an inexact product of them rules the row out.
    b = 2 * (PD - DC)
    c = ((PP + CC) + -2 * PC) + -rr
    out |= inexact(*two_product(b, b)) | inexact(*two_product(a, c))
    for i in range(3):
        f, f_error = two_sum(P[i], -C[i])
        o = f / r
        p, p_error = two_product(o, r)
        out |= inexact(f, f_error) | inexact(o, (p - f) + p_error)
    return out


def of_inputs(inputs, precision):
    """`columns` of the sphere's input columns (operations.Layout's names)."""
    vector = lambda name: np.stack([inputs[f"{name}{i}"] for i in range(3)], axis=1)
    return columns(vector("origin"), vector("direction"), vector("center"), inputs["radius"],
                   inputs["normalize"] == 1, precision)


def columns(P, D, C, r, normalize, precision):
    """FastColumns of the N cases Sphere(C[i], r[i]).intersections(Ray(P[i], D[i],
    normalize[i])) at `precision` ('binary32' or 'binary64'): P, D, C (N, 3) binary64
    arrays (binary32 numbers at binary32), r (N,), normalize (N,) bools."""
    grade, arrays = checked(precision, {"P": P, "D": D, "C": C}, "r", r, normalize)
    return in_chunks(_columns, arrays, grade, len(arrays[-1]), "sphere")


def in_range(values, grade, offset):
    """(per row, whether every nonzero one of `values` is within [_SMALL, _BIG], where the
    fast path's scalings are exact; per row, whether all are binary32 numbers), ValueError at
    binary32 for a row that is not binary32 numbers (row `offset` + i of the caller's)."""
    narrow = binary32_rows(values)
    if grade is BINARY32 and not narrow.all():
        row = int(np.argmin(narrow))
        raise ValueError(f"at binary32 the inputs must be binary32 numbers (row {row + offset} "
                         "is not)")
    big, least = np.zeros(len(values[0])), np.full(len(values[0]), np.inf)
    for x in values:
        m = np.abs(x)
        big = np.maximum(big, m)
        least = np.minimum(least, np.where(m == 0, np.inf, m))
    return (big <= _BIG) & (least >= _SMALL), narrow


def checked(precision, vectors, name, numbers, normalize):
    """(the precision graded, the arrays: `vectors` {name: (n, 3)}, `numbers` (n,) and
    `normalize` (n,) bools, as binary64 arrays) for a fast path's `columns`, or ValueError
    naming the argument that has another shape or type."""
    if precision not in BY_NAME:
        raise ValueError(f"precision must be 'binary32' or 'binary64', not {precision!r}")
    numbers = np.asarray(numbers, np.float64)
    normalize = np.asarray(normalize)
    n = len(numbers)
    arrays = []
    for key, v in vectors.items():
        v = np.asarray(v, np.float64)
        if v.shape != (n, 3):
            raise ValueError(f"{key} must have shape ({n}, 3), got {v.shape}")
        arrays.append(v)
    if numbers.shape != (n,):
        raise ValueError(f"{name} must have shape (N,), got {numbers.shape}")
    if normalize.shape != (n,) or normalize.dtype != bool:
        raise ValueError(f"normalize must be an ({n},) array of bools")
    return BY_NAME[precision], (*arrays, numbers, normalize)


class Stage(NamedTuple):
    """What a stage proves of its rows: `settled`, and there whether the ray hits (two
    real roots), the roots t1 < t2 rounded once, their intervals and whether each is in
    [0, top]."""
    settled: np.ndarray
    hit: np.ndarray
    t1: np.ndarray
    t2: np.ndarray
    lo1: np.ndarray
    hi1: np.ndarray
    lo2: np.ndarray
    hi2: np.ndarray
    in1: np.ndarray
    in2: np.ndarray


def _conditioning(P, C, r, narrow, grade):
    """sphere_fast's scalings and sums, the same binary64 operations: (eS, 2**-eS, 2**eS,
    rs, PC, sum PC, K u, the largest K u graded, the precision's largest number)."""
    aP, aC = [np.abs(x) for x in P], [np.abs(x) for x in C]
    eS = _exponent(*aP, *aC, r)
    down, up = pow2(-eS, np.float64), pow2(eS, np.float64)
    rs = r * down
    PC = [aP[i] * down + aC[i] * down for i in range(3)]
    PCs = PC[0] + PC[1] + PC[2]
    Ku_max = np.where(narrow, K * BINARY32.u, K * BY_NAME["binary64"].u)
    return eS, down, up, rs, PC, PCs, K * grade.u, Ku_max, grade.max


def ulp_at(t, grade):
    """The ulp sphere_fast adds to a root's half-width at the precision: math.ulp(t), or at
    binary32 precision.ulp32(t) (as 2**29 binary64 ulps where t is normal there)."""
    u = ulp(t)
    if grade is BINARY32:
        return np.where(np.abs(t) >= 2.0 ** -125, u * 536870912.0, ulp32(t))
    return u


def widen_bounds(t, half_lo, half_hi):
    """tolerance.widen(t, half) for every half in [half_lo, half_hi] (t finite, not 0):
    (lo, hi, known), known where every such half gives the same two ends (each end is
    monotone in half)."""
    lo, hi = np.nextafter(t - half_hi, -np.inf), np.nextafter(t + half_hi, np.inf)
    known = (lo == np.nextafter(t - half_lo, -np.inf)) & (hi == np.nextafter(t + half_lo, np.inf))
    return lo, hi, known


def _bounds_stage(P, D, C, r, normalize, narrow, grade):
    """The first stage: the roots rounded once (rounds_once's refined rung); every other
    operand of the intervals — the normals, r / |w.D|, the unit direction — only bounded,
    in binary64 with its rounding errors counted, and the intervals formed by
    sphere_fast's operations from the low ends and from the high ends (each operation is
    monotone in them): a row settles where both give the same interval ends, and
    tangency is ruled out by a bound on discrim / (a r^2) (sphere_fast's `apart`)."""
    n = len(r)
    Pc, Dc, Cc = P, D, C
    problem, f_error, _, scaled = refined_scaled_roots(Pc, Dc, Cc, r)
    decided = problem.decided()
    t1, t2 = (settle(hi, lo, bound, "binary64") + 0.0
              for hi, lo, bound in unscaled_roots(problem, scaled, normalize))
    f, fe, d, rs_p = problem.f, f_error, problem.D, problem.r
    eps = 2.0 ** -52                        # a rounding's relative error, with room

    # Q = a r^2 - |f x D|^2 (discrim, scaled), with a bound on its error
    a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2]
    r2 = rs_p * rs_p
    aR = a * r2
    cross, cross_err = [], []
    for i, j in ((1, 2), (2, 0), (0, 1)):
        x, y = f[i] * d[j], f[j] * d[i]
        c = x - y
        cross.append(c)
        cross_err.append(eps * (np.abs(x) + np.abs(y) + np.abs(c))
                         + np.abs(fe[i] * d[j]) + np.abs(fe[j] * d[i]))
    X2 = (cross[0] * cross[0] + cross[1] * cross[1]) + cross[2] * cross[2]
    X2_err = sum((2 * np.abs(c) + e) * e for c, e in zip(cross, cross_err)) * dw.ROOM \
        + 4 * eps * X2
    Q = aR - X2
    Q_err = (4 * eps * aR + X2_err + eps * np.abs(Q)) * dw.ROOM
    rel = Q_err / np.abs(Q)
    hit = (Q > Q_err) & decided
    miss = Q < -Q_err
    g0 = Q / aR                              # discrim / (a r^2), to (rel + 3 eps)
    g0_err = (rel + 4 * eps) * dw.ROOM

    eS, down, up, rs, PC, PCs, Ku, Ku_max, top = _conditioning(P, C, r, narrow, grade)
    # apart (sphere_fast): g0 at its least; a miss: gap = |g0| / (1 + h/r) rs at its least
    g0_low = np.abs(g0) * (1 - g0_err) * (1 - eps)
    apart = hit & ((g0_low * 0.5) * rs > Ku_max * (
        rs + PCs + (PCs * (1 + 2.0 ** -48) + 2.0 ** -1000) * 1.7320508075689))
    h_rel_hi = np.sqrt((X2 + X2_err) / (a * (1 - 4 * eps))) / rs_p * (1 + 4 * eps)
    gap_lo = (g0_low / (1.0 + h_rel_hi)) * rs * (1 - 4 * eps)
    cond_hi = ((rs + PCs * dw.ROOM) + PCs * 1.7320508075689 * dw.ROOM) * dw.ROOM + 2.0 ** -1000
    miss_off = miss & (gap_lo > Ku * cond_hi) & (g0_err < 0.5)

    # r / |w.D| = r (|D| for a unit direction) / sqrt(Q), within a relative ratio_err
    length = np.sqrt(a)                      # |D| 2**-e, within 2 eps
    ratio = np.where(normalize, rs_p * length, rs_p) / np.sqrt(Q)
    ratio_err = (0.5 * rel + 6 * eps) * dw.ROOM
    ratio_lo, ratio_hi = ratio * (1 - ratio_err - eps), ratio * (1 + ratio_err + eps)
    # |Dhat_i| = |D_i| / hypot(D): CPython's hypot is faithful (spec/13's bounds need no
    # more), so within 2**-48 of the exact |D| whichever version computes it
    H_lo, H_hi = length * (1 - 2.0 ** -48), length * (1 + 2.0 ** -48)
    aD = [np.abs(x) for x in Dc]
    ad = [np.abs(x) for x in d]
    Du_lo = [np.where(normalize, x / H_hi, y) for x, y in zip(ad, aD)]
    Du_hi = [np.where(normalize, x / H_lo, y) for x, y in zip(ad, aD)]
    eD = _exponent(*Dc)
    up_half = np.where(normalize, up, pow2(np.clip(eS - eD, -1000, 1000), np.float64))

    ends = []
    known = hit & apart & np.isfinite(t1) & np.isfinite(t2) & (t1 != 0) & (t2 != 0) & (t1 < t2) \
        & (np.abs(t1) < 2.0 ** 1000) & (np.abs(t2) < 2.0 ** 1000) & (rel < 2.0 ** -10) \
        & (np.abs(eS - eD) < 1000)
    # the largest |f_i| and |f_i's error|; |D_i| < 1 (D is scaled by 2**-e)
    f_big = np.maximum(np.maximum(np.abs(f[0]), np.abs(f[1])), np.abs(f[2]))
    fe_big = np.maximum(np.maximum(np.abs(fe[0]), np.abs(fe[1])), np.abs(fe[2]))
    for (hi, lo, bound), t in zip(scaled, (t1, t2)):
        # the normal (f + tau D) / r: w_i = f_i + hi D_i, two roundings, is within
        # |fe_i| + |D_i| (|lo| + bound) + u (|hi D_i| + |w_i|) of f + tau D — below w_err for
        # every i — and the quotient by r rounds once more (u |n_i|, the eps term)
        w_err = (fe_big + (np.abs(lo) + bound) + eps * (f_big + 2 * np.abs(hi))) * dw.ROOM
        n_err = w_err / rs_p * dw.ROOM
        n_lo, n_hi = [], []
        for i in range(3):
            normal = np.abs((f[i] + hi * d[i]) / rs_p)
            room = n_err + eps * normal
            n_lo.append(np.maximum(normal - room, 0))
            n_hi.append(normal + room)
        T = np.abs(t)
        X = []
        for ratio_b, nb, Du in ((ratio_lo, n_lo, Du_lo), (ratio_hi, n_hi, Du_hi)):
            X.append(ratio_b * (((nb[0] * (PC[0] + T * Du[0] * down)
                                  + nb[1] * (PC[1] + T * Du[1] * down))
                                 + nb[2] * (PC[2] + T * Du[2] * down)) + rs))
        known &= np.maximum(X[0], X[1]) * 0 == 0        # finite
        extra = ulp_at(t, grade)
        end_lo, end_hi, same = widen_bounds(t, Ku * X[0] * up_half + extra,
                                            Ku * X[1] * up_half + extra)
        known &= same
        ends.append((end_lo, end_hi))
    (lo1, hi1), (lo2, hi2) = ends
    in1, in2 = (lo1 >= 0) & (hi1 <= top), (lo2 >= 0) & (hi2 <= top)
    out1, out2 = (hi1 < 0) | (lo1 > top), (hi2 < 0) | (lo2 > top)
    overlap = np.where(lo2 < lo1, hi2 >= lo1, hi1 >= lo2)
    settled = (known & (in1 | out1) & (in2 | out2) & ~(in1 & in2 & overlap)) | miss_off
    return Stage(settled, hit & ~miss_off, t1, t2, lo1, hi1, lo2, hi2, in1, in2)


def _columns(P, D, C, r, normalize, grade, offset):
    n = len(normalize)
    # (the ten inputs as contiguous columns: every operation below is per row)
    P, D, C = (tuple(np.ascontiguousarray(v[:, i]) for i in range(3)) for v in (P, D, C))
    big_d = np.maximum(np.maximum(np.abs(D[0]), np.abs(D[1])), np.abs(D[2]))
    ok, narrow = in_range((*P, *D, *C, r), grade, offset)
    ok &= (r > 0) & (big_d > 0)
    # (the hypot's squares exact as CPython's fma or Veltkamp forms them: no component of
    # D below 2**-400 of the largest, unless 0)
    for x in D:
        ok &= (x == 0) | (np.abs(x) >= big_d * 2.0 ** -400)
    ok &= exact_ruled_out(P, D, C, r, grade, ok)

    # Two stages, as Ziv's: bounds in binary64 first, then, on the rows they leave,
    # double-word values rounded once; each settles only what it proves.
    # (a stage given every row works on the arrays themselves, not on copies)
    if ok.all():
        whole = _bounds_stage(P, D, C, r, normalize, narrow, grade)
        todo = np.flatnonzero(~whole.settled)
    else:
        whole = Stage(np.zeros(n, bool), np.zeros(n, bool), *(np.full(n, np.nan) for _ in range(6)),
                      np.zeros(n, bool), np.zeros(n, bool))
        todo = np.flatnonzero(ok)
    for stage in (_bounds_stage, _exact_stage)[1 if ok.all() else 0:]:
        if not len(todo):
            break
        got = stage(*(tuple(x[todo] for x in v) for v in (P, D, C)), r[todo], normalize[todo],
                    narrow[todo], grade)
        done = todo[got.settled]
        for mine, part in zip(whole, got):
            mine[done] = part[got.settled]
        todo = todo[~got.settled]
    settled, hit, t1, t2, lo1, hi1, lo2, hi2, in1, in2 = whole

    # ---- the arrays, as columns.from_cases lays out the generator's records ----
    hits = settled & hit
    valid1, valid2 = t1 >= 0, t2 >= 0
    count = np.where(hits & valid2, np.where(valid1, 2, 1), 0)
    value0 = np.where(count == 2, t1, np.where(count == 1, t2, NO_HIT))
    value1 = np.where(count == 2, t2, NO_HIT)
    expected = {"kind": np.full(n, _HITS, np.int64), "count": count.astype(np.int64),
                "value0": value0, "value1": value1}
    kept = np.where(hits, in1.astype(np.int64) + in2, 0)
    first_lo = np.where(in1, lo1, lo2)
    first_hi = np.where(in1, hi1, hi2)
    nan = np.full(n, np.nan)
    outcomes = {"case": np.arange(n, dtype=np.int64), "rank": np.zeros(n, np.int64),
                "error": np.zeros(n, np.int64), "flags": np.zeros(n, np.int64),
                "count": kept,
                "t_lo0": np.where(kept >= 1, first_lo, nan), "t_hi0": np.where(kept >= 1, first_hi, nan),
                "t_lo1": np.where(kept == 2, lo2, nan), "t_hi1": np.where(kept == 2, hi2, nan)}
    return FastColumns(expected, outcomes, settled)


def _magnitudes(A):
    """(low, high): floats bounding |A rounded once| — that value itself where Ziv's test
    proves it (an exact value, a coordinate far from a rounding boundary), else floats
    bounding |A| (rounding is monotone)."""
    lo, hi = dw.span(A)
    low = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    high = np.maximum(np.abs(lo), np.abs(hi))
    value = np.abs(dw.rounded(A))
    known = ~np.isnan(value)
    return np.where(known, value, low), np.where(known, value, high)


def _exact_stage(P, D, C, r, normalize, narrow, grade):
    """The second stage: the roots and the operands of the tangency decision (g0, f.Dhat,
    1 + h/r) rounded once in double-word where Ziv's test proves it, the normals and
    r / |w.D| bounded in double-word (the first stage's argument, at about 2**-100)."""
    n = len(r)
    Pc, Dc, Cc = P, D, C
    # ---- the exact quantities, in the scaled problem of rounds_once (f, r by 2**-s, D by
    # 2**-e: every value below is invariant under those scalings or carries them) ----
    problem, f_error, hit_guess, roots = refined_scaled_roots(Pc, Dc, Cc, r)
    f = [(problem.f[i], f_error[i], np.zeros(n)) for i in range(3)]
    d = problem.D
    rs_problem = dw.exact(problem.r)
    a = dw.add(dw.add(dw.product(d[0], d[0]), dw.product(d[1], d[1])),
             dw.product(d[2], d[2]))
    aR = dw.mul(a, dw.product(problem.r, problem.r))
    # discrim / a^2 ... as Q = a r^2 - |f x D|^2 = (f.D)^2 - a c (Lagrange), |w.D|^2 at a hit
    cross = [dw.add(dw.times(f[i], d[j]), dw.neg(dw.times(f[j], d[i]))) for i, j in ((1, 2), (2, 0), (0, 1))]
    X2 = dw.add(dw.add(dw.mul(cross[0], cross[0]), dw.mul(cross[1], cross[1])), dw.mul(cross[2], cross[2]))
    Q = dw.add(aR, dw.neg(X2))
    Q_lo, Q_hi = dw.span(Q)
    hit = Q_lo > 0           # discrim > 0, proved
    miss = Q_hi < 0

    eS, down, up, rs, PC, PCs, Ku, Ku_max, top = _conditioning(P, C, r, narrow, grade)

    # ---- the roots, normals and r / |w.D| of a hit, each rounded once where proved ----
    decided = problem.decided()
    length, Dh0, Dh1, Dh2 = unit_direction(*Dc)
    # t of the ray as given is tau 2**(s - e); of the unit direction tau |D| 2**s, |D|
    # 2**-e = sqrt(a) (rounds_once.refined_roots' unscalings)
    to_raw = pow2(problem.s - problem.e, np.float64)
    to_unit = pow2(problem.s, np.float64)
    norm_D = dw.sqrt(a)
    # The closest point of the line, l = f - (f.D / a) D, and the half-chord sqrt(Q) / a:
    # the roots are tau = -f.D / a -+ sqrt(Q) / a, and w = f + tau D = l -+ (sqrt(Q) / a)
    # D, the normal w / r.  Formed so, w has an error of about 2**-104 |f| (not |tau D|
    # times the roots' error bound, which a far sphere's cancellation in f + tau D would
    # leave far above an ulp of the normal).
    fD = dw.add(dw.add(dw.times(f[0], d[0]), dw.times(f[1], d[1])), dw.times(f[2], d[2]))
    centre = dw.div(fD, a)
    line = [dw.add(f[i], dw.neg(dw.times(centre, d[i]))) for i in range(3)]
    chord = dw.div(dw.sqrt(Q), a)
    t_values, normals = [], []
    for tau, sign in zip(roots, (-1, 1)):
        # the root by the refined rung, else as -f.D / a -+ sqrt(Q) / a
        chorded = dw.add(dw.neg(centre), chord if sign > 0 else dw.neg(chord))
        values = []
        for candidate in (tau, chorded):
            raw = tuple(x * to_raw for x in candidate)
            united = dw.times(dw.mul(candidate, norm_D), to_unit)
            values.append(dw.rounded(tuple(np.where(normalize, u, w) for u, w in zip(united, raw))))
        refined = np.where(decided, values[0], np.nan)    # its bound holds where decided
        t_values.append(np.where(np.isnan(refined), values[1], refined))
        normal = []
        for i in range(3):       # n = (f + tau D) / r, sphere_exact's normal
            along = dw.times(chord, d[i])
            w = dw.add(line[i], along if sign > 0 else dw.neg(along))
            zero = (w[0] == 0) & (w[1] == 0) & (w[2] == 0)
            normal.append(_magnitudes(dw.div(w, rs_problem)))
        normals.append(normal)
    t1, t2 = t_values[0] + 0.0, t_values[1] + 0.0
    # r / |w.D| = r / sqrt(Q), times |D| for the unit direction (SphereConditioning's ratio)
    numerator = tuple(np.where(normalize, u, w) for u, w in zip(dw.times(norm_D, problem.r), rs_problem))
    ratio = _magnitudes(dw.div(numerator, dw.sqrt(Q)))

    # ---- tangency, as sphere_fast decides it: every operand rounded once where proved,
    # then its binary64 operations.  `apart` first; where it fails, the conditioning
    # cond and, unless g0 settles it against cond, the gap (r - h) / r rs ----
    g0 = dw.rounded(dw.div(Q, aR)) + 0.0              # discrim / (a r^2)
    apart = hit & ((g0 * 0.5) * rs > Ku_max * (
        rs + PCs + (PCs * (1 + 2.0 ** -48) + 2.0 ** -1000) * 1.7320508075689))
    aDh = (np.abs(Dh0), np.abs(Dh1), np.abs(Dh2))
    zeros = np.zeros(n)
    across = (python_hypot3(Dh1, Dh2, zeros), python_hypot3(Dh0, Dh2, zeros),
              python_hypot3(Dh0, Dh1, zeros))   # math.hypot of two: the same steps
    fD_zero = (fD[0] == 0) & (fD[1] == 0) & (fD[2] == 0)
    fD_scaled = np.where(fD_zero, 0.0, dw.rounded(dw.div(fD, norm_D))) * \
        pow2(np.clip(problem.s - eS, -1000, 1000), np.float64)     # f.Dhat 2**-eS
    cond = ((rs + (PC[0] * across[0] + PC[1] * across[1] + PC[2] * across[2]))
            + np.abs(fD_scaled) * (aDh[0] * across[0] + aDh[1] * across[1] + aDh[2] * across[2]))
    settles = hit & ((g0 * 0.5) * rs > Ku_max * cond)
    # 1 + h / r: h / r (rounded once) enters only there, so where the ends of a span of
    # h / r give one sum, that is it (rounding is monotone: h / r rounds to a float
    # between the two ends); elsewhere h / r rounded once where proved
    h_r = dw.div(dw.sqrt(dw.div(X2, a)), rs_problem)
    h_lo, h_hi = dw.span(h_r)
    one_plus = np.where(1.0 + h_lo == 1.0 + h_hi, 1.0 + h_hi, 1.0 + dw.rounded(h_r))
    through = (X2[0] == 0) & (X2[1] == 0) & (X2[2] == 0)    # h = 0 exactly: the line meets C
    one_plus = np.where(through, 1.0, one_plus)
    gap = np.where(settles, np.inf, np.abs(g0 / one_plus) * rs)
    off = apart | (gap > Ku * cond)
    known = ~np.isnan(g0) & (apart | (~np.isnan(cond) & (settles | ~np.isnan(one_plus))))
    off &= known & (np.abs(problem.s - eS) < 1000)

    # ---- the intervals, in sphere_fast's binary64 operations and order ----
    eD = _exponent(*Dc)
    up_half = np.where(normalize, up, pow2(np.clip(eS - eD, -1000, 1000), np.float64))
    Du = [np.where(normalize, np.abs(x), np.abs(y)) for x, y in zip((Dh0, Dh1, Dh2), Dc)]
    T1, T2 = np.abs(t1), np.abs(t2)
    Du_max = np.maximum(np.maximum(Du[0], Du[1]), Du[2])
    finite_products = np.maximum(T1, T2) * Du_max < np.inf
    # the normals and r / |w.D| enter only through the intervals, each operation monotone in
    # them: their bounds, low ends and high ends, give the interval where both agree
    intervals, agree = [], np.ones(n, bool)
    for t, T, nn in ((t1, T1, normals[0]), (t2, T2, normals[1])):
        half = []
        for end in (0, 1):
            X = ratio[end] * (((nn[0][end] * (PC[0] + T * Du[0] * down)
                                + nn[1][end] * (PC[1] + T * Du[1] * down))
                               + nn[2][end] * (PC[2] + T * Du[2] * down)) + rs)
            half.append(Ku * X * up_half + ulp_at(t, grade))
        lo, hi, same = widen_bounds(t, *half)
        intervals.append((lo, hi))
        agree &= same
    (lo1, hi1), (lo2, hi2) = intervals
    in1, in2 = (lo1 >= 0) & (hi1 <= top), (lo2 >= 0) & (hi2 <= top)
    out1, out2 = (hi1 < 0) | (lo1 > top), (hi2 < 0) | (lo2 > top)
    overlap = np.where(lo2 < lo1, hi2 >= lo1, hi1 >= lo2)
    finite = np.isfinite(t1) & np.isfinite(t2) & (np.abs(t1) < 2.0 ** 1000) & \
        (np.abs(t2) < 2.0 ** 1000) & (t1 != 0) & (t2 != 0) & (t1 < t2)
    finite &= agree
    for x in (*(b for nn in normals for ends in nn for b in ends), *ratio, lo1, hi1, lo2, hi2):
        finite &= ~np.isnan(x)
    hits_settled = (hit & off & finite & finite_products
                    & (in1 | out1) & (in2 | out2) & ~(in1 & in2 & overlap))
    settled = (hits_settled | (miss & off)) & np.isfinite(length) & (np.abs(eS - eD) < 1000)
    return Stage(settled, hit, t1, t2, lo1, hi1, lo2, hi2, in1, in2)



def with_exact(fast, exact, rows):
    """(expected, outcomes): the columns of all the cases of `fast` (a FastColumns of either
    operation's fast path), its
    settled rows as they are and the others from `exact` — the exact generator's columns
    (columns.from_cases, or a Columns' expected and outcomes) of the cases at `rows`, the
    unsettled rows in order — laid out as from_cases lays out the whole: outcome rows
    grouped by case, in case order, `case` numbering the whole."""
    rows = np.asarray(rows, dtype=np.int64)
    if not np.array_equal(rows, np.flatnonzero(~fast.settled)):
        raise ValueError("rows must be the unsettled rows of the fast columns, in order")
    expected_exact, outcomes_exact = (exact.expected, exact.outcomes) \
        if hasattr(exact, "expected") else exact
    expected = {}
    for name, column in fast.expected.items():
        whole = column.copy()
        whole[rows] = expected_exact[name]
        expected[name] = whole
    # one row per settled case, then the exact ones; a stable sort by case puts each case's
    # outcomes together in their ranks' order
    mine = np.flatnonzero(fast.settled)
    case = np.concatenate([mine, rows[outcomes_exact["case"]]])
    order = np.argsort(case, kind="stable")
    outcomes = {}
    for name, column in fast.outcomes.items():
        joined = np.concatenate([column[mine], outcomes_exact[name]])[order]
        outcomes[name] = joined
    outcomes["case"] = case[order]
    return expected, outcomes

"""Exact expected values for the benchmark's own rays: integer arithmetic, one rounding.

The benchmark measures errors on rays of its own (a million random ones, a
distance sweep, a picture) as well as on the committed conformance vectors.
For its own rays it needs the same kind of truth the vectors carry: the
roots of |P + D t - C|^2 = r^2 for the binary inputs, computed exactly and
rounded once to binary64.  Every binary64 number is an integer times a power
of two, so with f = P - C, alpha = D.D, beta = f.D, gamma = f.f - r^2 (all
exact integers at a common scale) the roots are

    t = (-beta -+ sqrt(beta^2 - alpha gamma)) / alpha,

and sqrt(Delta) * 2**K lies in [isqrt(Delta 4**K), isqrt(Delta 4**K) + 1]:
rounding both ends of that bracket (Python's int / int rounds correctly)
gives the answer as soon as they agree.  No floating-point operation is on
the way.  This is deliberately independent of conformance/generator, so
that a bug in one does not hide in the other (spec/13, "The independent
exact computations", lists every such computation: do not merge them).
"""
from math import isqrt

INF = float("inf")


def _ints(values):
    """The floats as integers at the smallest common power of two, and that power."""
    parts = []
    for x in values:
        n, d = x.as_integer_ratio()
        parts.append((n, 1 - d.bit_length()))
    E = min([e for n, e in parts if n] + [0])
    return [n << (e - E) for n, e in parts], E


def _round(num, den):
    """num / den to the nearest binary64, inf beyond the range (den > 0)."""
    if num == 0:
        return 0.0
    try:
        return num / den
    except OverflowError:
        return INF if num > 0 else -INF


def sphere_roots(P, D, C, r):
    """The real roots of the ray P + D t against the sphere (C, r), t >= 0, exact,
    each rounded once to binary64, in increasing order: a tuple of 0, 1 or 2.

    A tangent ray has one root, and so do two roots that round to the same
    binary64 (decision 1); a root that rounds beyond the largest binary64 is
    dropped (the lab's convention).
    """
    ints, _ = _ints([*P, *D, *C, r])
    p, d, c, R = ints[0:3], ints[3:6], ints[6:9], ints[9]
    f = [p[i] - c[i] for i in range(3)]
    alpha = sum(x * x for x in d)                       # scale 2**(2E)
    beta = sum(f[i] * d[i] for i in range(3))           # scale 2**(2E)
    gamma = sum(x * x for x in f) - R * R               # scale 2**(2E)
    # t = (-beta -+ sqrt(beta^2 - alpha gamma)) / alpha: the scale cancels.
    delta = beta * beta - alpha * gamma
    if delta < 0:
        return ()
    if delta == 0:
        roots = [(-beta, 0)]
    else:
        roots = [(-beta, -1), (-beta, 1)]
    out = []
    for rational, s in roots:
        if not _nonnegative(rational, s, delta):
            continue
        t = _root(rational, s, delta, alpha)
        if t < INF and t not in out:      # two roots that round alike are one (decision 1)
            out.append(t)
    return tuple(out)


def _nonnegative(x, s, delta):
    """Whether x + s sqrt(delta) >= 0, exactly."""
    if s == 0:
        return x >= 0
    if s > 0:
        return x >= 0 or delta >= x * x
    return x >= 0 and x * x >= delta


def _root(x, s, delta, alpha):
    """(x + s sqrt(delta)) / alpha, rounded once to binary64."""
    if s == 0:
        return _round(x, alpha)
    k = max(64, 64 + (alpha.bit_length() - delta.bit_length() // 2))
    while True:
        root = isqrt(delta << (2 * k))
        if root * root == delta << (2 * k):
            return _round((x << k) + s * root, alpha << k)
        lo = _round((x << k) + s * root, alpha << k)
        hi = _round((x << k) + s * (root + 1), alpha << k)
        if lo == hi:
            return lo
        k *= 2


def closest(P, D, C, r):
    """The smallest root t >= 0, or None: what a closest-hit query should return."""
    roots = sphere_roots(P, D, C, r)
    return roots[0] if roots else None


def condition(P, D, C, r, t):
    """The componentwise condition number of the root t: how far it moves,
    relative to itself, when every input moves by one part in 1/u.

    From g(t) = |P + D t - C|^2 - r^2 = 0: dt = -(dg)/(dg/dt), with
    dg/dt = 2 (X - C).D at the hit point X.  Computed in binary64: it sizes a
    tolerance and flags ill-conditioned cases, it is not an expected value.
    """
    X = [P[i] + D[i] * t for i in range(3)]
    w = [X[i] - C[i] for i in range(3)]
    slope = abs(sum(w[i] * D[i] for i in range(3)))
    spread = sum(abs(w[i]) * (abs(P[i]) + abs(C[i]) + abs(D[i] * t)) for i in range(3)) + r * r
    if slope == 0 or t == 0:
        return INF
    return spread / (slope * abs(t))

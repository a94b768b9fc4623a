"""The exact point P + D t of a ray (Ray.point_at), D exactly normalized when asked.

With integers at a common exponent E <= 0 and a = dv.dv,
X_i = (p_i a + dv_i tt sqrt(a)) / a * 2**E for a unit direction and
X_i = (p_i 2**-E + dv_i tt) * 2**(2E) for the raw one.
"""
from .exact import Value, common_scale


def point_at(P, D, t, normalize):
    ints, E = common_scale((*P, *D, t))
    p, dv, tt = ints[0:3], ints[3:6], ints[6]
    if normalize:
        a = sum(x * x for x in dv)
        return tuple(Value([(p[i] * a, 1), (dv[i] * tt, a)], a, E).to_float() for i in range(3))
    return tuple(Value([((p[i] << -E) + dv[i] * tt, 1)], 1, 2 * E).to_float() for i in range(3))

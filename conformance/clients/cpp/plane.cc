#include "plane.h"

Plane::Plane(float d, const Vector3F &n)
    : distance(requireFinite(d, "distance")), normal(requireFinite(n, "normal")) {
    if (normal.isZero()) throw std::invalid_argument("normal must not be the zero vector");
}

#if SCENERY_STABLE == 1
namespace {

// u.v + extra = s 2^E, returned as s with E in `E`: each product formed from
// frexp mantissas (in [1/4, 1): it cannot overflow or underflow), the terms
// scaled by 2^(e_i - E) and summed left to right (spec/04, 'Range').
float scaledDot(const Vector3F &u, const Vector3F &v, float extra, int &E) {
    float m[4];
    int e[4];
    const float us[3] = {u.x, u.y, u.z}, vs[3] = {v.x, v.y, v.z};
    for (int i = 0; i < 3; ++i) {
        int a, b;
        float x = std::frexp(us[i], &a), y = std::frexp(vs[i], &b);
        m[i] = x * y;
        e[i] = a + b;
    }
    m[3] = std::frexp(extra, &e[3]);
    bool any = false;
    E = 0;
    for (int i = 0; i < 4; ++i)   // a zero term has no exponent worth scaling to
        if (m[i] != 0 && (!any || e[i] > E)) {
            E = e[i];
            any = true;
        }
    float total = 0;
    for (int i = 0; i < 4; ++i) total += std::ldexp(m[i], e[i] - E);
    return total;
}

}  // namespace
#endif

// t = -(P.N + d) / (D.N), a hit when t >= 0; none when D.N = 0.
float Plane::intersection(const Ray &r) const {
    const Vector3F &P = r.getOrigin();
#if SCENERY_STABLE == 2
    // spec/16, "The plane's t": the exact t for these float inputs, rounded once
    // (NaN for a parallel ray, which validT refuses like a t < 0).
    float t = roundedPlaneT(P, r.getGivenDirection(), r.isNormalized(), normal, distance);
#else
    const Vector3F &D = r.getDirection();
#if SCENERY_STABLE
    // n = P.N + d and m = D.N in range at any magnitude, t = -(n/m) scaled back
    int eM, eN, g, h;
    float m = scaledDot(D, normal, 0.0f, eM);
    if (m == 0) return NO_INTERSECTION;
    float n = scaledDot(P, normal, distance, eN);
    n = std::frexp(n, &h);
    m = std::frexp(m, &g);
    float t = std::ldexp(-n / m, eN + h - eM - g);
#else
    float m = D.dot(normal);
    if (m == 0) return NO_INTERSECTION;
    float t = -(P.dot(normal) + distance) / m;
#endif
#endif
    return validT(t) ? t + 0.0f : NO_INTERSECTION;
}

Vector3F Plane::getSurfaceNormal(const Vector3F &point) const {
    requireFinite(point, "point");
#if SCENERY_STABLE == 2
    return roundedUnit(normal, Vector3F());   // N/|N|, rounded once
#else
    return normalized(normal);
#endif
}

#if SCENERY_STABLE == 2
float Plane::firstHit(const Ray &r, ExactHit &hit) const {
    hit.sphere = false;
    hit.v = normal;
    hit.s = distance;
    return intersection(r);
}

Vector3F Plane::getHitNormal(const Ray &r) const { return getSurfaceNormal(r.getOrigin()); }
#endif

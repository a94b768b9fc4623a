#include "plane.h"

Plane::Plane(float d, const Vector3F &n)
    : distance(requireFinite(d, "distance")), normal(requireFinite(n, "normal")) {
    if (normal.isZero()) throw std::invalid_argument("normal must not be the zero vector");
}

// t = -(P.N + d) / (D.N), a hit when t >= 0; none when D.N = 0.
float Plane::intersection(const Ray &r) const {
    const Vector3F &P = r.getOrigin();
#if SCENERY_STABLE
    int e;   // D = 2^e D': D'.N can neither overflow nor lose digits to underflow
    Vector3F D = splitExponent(r.getDirection(), e);
#else
    const Vector3F &D = r.getDirection();
#endif
    float m = D.dot(normal);
    if (m == 0) return NO_INTERSECTION;
    float t = -(P.dot(normal) + distance) / m;
#if SCENERY_STABLE
    t = std::ldexp(t, -e);
#endif
    return validT(t) ? t + 0.0f : NO_INTERSECTION;
}

Vector3F Plane::getSurfaceNormal(const Vector3F &point) const {
    requireFinite(point, "point");
    return normalized(normal);
}

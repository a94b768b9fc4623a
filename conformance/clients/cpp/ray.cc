#include "ray.h"

#if SCENERY_STABLE == 2
#include "rounded.h"
#endif

Ray::Ray(const Vector3F &o, const Vector3F &d, bool normalize)
    : orig(requireFinite(o, "origin")), dir(requireFinite(d, "direction")) {
    if (dir.isZero()) throw std::invalid_argument("direction must not be the zero vector");
#if SCENERY_STABLE == 2
    given = dir;
    unit = normalize;
#endif
    if (normalize) dir = normalized(dir);
}

Vector3F Ray::getPointAtT(float t) const {
    requireFinite(t, "t");
    if (t < 0) throw std::invalid_argument("t must be >= 0");
#if SCENERY_STABLE == 2
    Vector3F X = roundedPointAt(orig, given, unit, t);   // spec/16, "A point on the ray"
#else
    Vector3F X(orig.x + dir.x * t, orig.y + dir.y * t, orig.z + dir.z * t);
#endif
    if (!X.isFinite()) throw std::invalid_argument("getPointAtT(t) overflows float");
    return X;
}

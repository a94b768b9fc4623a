// Rays P + D t, t >= 0 (spec/02-ray.md).
#ifndef SCENERY_RAY_H
#define SCENERY_RAY_H

#include "vector3f.h"

class Ray {
    Vector3F orig, dir;
#if SCENERY_STABLE == 2
    Vector3F given;   // the direction as given: the rounded build's sphere solves with it
    bool unit;        // whether dir is given / |given|
#endif

public:
    // Throws std::invalid_argument for a non-finite component or a zero direction
    // (with or without normalization: the sphere's a = D.D must not be zero).
    Ray(const Vector3F &orig, const Vector3F &dir, bool normalize = true);

    const Vector3F &getOrigin() const { return orig; }
    const Vector3F &getDirection() const { return dir; }
#if SCENERY_STABLE == 2
    // The rounded build's sphere rounds the exact root for the inputs: for a
    // normalized ray, that of the exactly normalized direction, not of dir.
    const Vector3F &getGivenDirection() const { return given; }
    bool isNormalized() const { return unit; }
#endif

    // P + D t.  The lab asserts t >= 0; an assert would abort the driver, so
    // t < 0, a non-finite t and a point past FLT_MAX throw instead.
    Vector3F getPointAtT(float t) const;
};

#endif

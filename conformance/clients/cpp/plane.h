// Infinite planes X.N + d = 0 (spec/04-plane.md).
#ifndef SCENERY_PLANE_H
#define SCENERY_PLANE_H

#include "scene_object.h"

class Plane : public SceneObject {
    float distance;
    Vector3F normal;

public:
    // N as given (not normalized: rounding N/|N| would move the plane); N = 0 throws.
    Plane(float distance, const Vector3F &normal);

    float getDistance() const { return distance; }
    const Vector3F &getNormal() const { return normal; }

    float intersection(const Ray &r) const override;
    Vector3F getSurfaceNormal(const Vector3F &point) const override;
#if SCENERY_STABLE == 2
    float firstHit(const Ray &r, ExactHit &hit) const override;
    Vector3F getHitNormal(const Ray &r) const override;
#endif
};

#endif

// Spheres |X - C| = r (spec/05-sphere.md).
#ifndef SCENERY_SPHERE_H
#define SCENERY_SPHERE_H

#include "scene_object.h"

class Sphere : public SceneObject {
    Vector3F center;
    float radius;

public:
    // radius must be > 0 (decision 5); throws otherwise.
    Sphere(const Vector3F &center, float radius);

    const Vector3F &getCenter() const { return center; }
    float getRadius() const { return radius; }

    // The number of valid intersections (0, 1 or 2); t1 < t2 when two, t2 =
    // NO_INTERSECTION when one, both NO_INTERSECTION when none.
    int getIntersections(const Ray &r, float &t1, float &t2) const;

#if SCENERY_STABLE == 2
    // Which of spec/15's rungs settled this thread's last getIntersections:
    // "binary64", "double-word" or "exact" (for measuring how often each runs).
    static const char *lastRung();
#endif

    float intersection(const Ray &r) const override;
    Vector3F getSurfaceNormal(const Vector3F &point) const override;
#if SCENERY_STABLE == 2
    float firstHit(const Ray &r, ExactHit &hit) const override;
    Vector3F getHitNormal(const Ray &r) const override;
#endif
};

#endif

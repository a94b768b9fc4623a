// The abstract scene object (spec/03-scene-objects.md).
#ifndef SCENERY_SCENE_OBJECT_H
#define SCENERY_SCENE_OBJECT_H

#include "ray.h"
#include "vector3f.h"
#if SCENERY_STABLE == 2
#include "rounded.h"
#endif

// Returned in place of t when a ray meets nothing; every valid t is >= 0.
const float NO_INTERSECTION = -1.0f;

class SceneObject {
    Color surfaceColor;

public:
    SceneObject() : surfaceColor(0.5f, 0.5f, 0.5f) {}
    explicit SceneObject(const Color &c) : surfaceColor(requireColor(c, "color")) {}
    virtual ~SceneObject() {}

    const Color &getSurfaceColor() const { return surfaceColor; }
    void setSurfaceColor(const Color &c) { surfaceColor = requireColor(c, "color"); }

    // The lowest t >= 0 where r meets the surface, or NO_INTERSECTION.
    virtual float intersection(const Ray &r) const = 0;

    // The outward unit normal of the surface through point.
    virtual Vector3F getSurfaceNormal(const Vector3F &point) const = 0;

#if SCENERY_STABLE == 2
    // The rounded build's scene (spec/16, "The closest hit"): the closest hit's
    // t, as intersection() rounds it, with what an exact comparison of two
    // hits needs in `hit`; and the exact unit normal at the exact closest hit,
    // rounded once (the ray must hit).
    virtual float firstHit(const Ray &r, ExactHit &hit) const = 0;
    virtual Vector3F getHitNormal(const Ray &r) const = 0;
#endif

    // The color at point: the surface color everywhere, for now.
    virtual Color getColor(const Vector3F &point) const {
        requireFinite(point, "point");
        return surfaceColor;
    }
};

// The lab's rule for roots: keep those with 0 <= t < inf (a t past FLT_MAX has
// no name), in increasing order; + 0.0f turns -0 into +0.
inline bool validT(float t) { return t >= 0 && t < INFINITY; }

#endif

// Point lights: a position and a color (spec/06-point-light.md).
#ifndef SCENERY_POINT_LIGHT_H
#define SCENERY_POINT_LIGHT_H

#include "vector3f.h"

class PointLight {
    Vector3F position;
    Color color;

public:
    PointLight(const Vector3F &position, const Color &color)
        : position(requireFinite(position, "position")), color(requireColor(color, "color")) {}

    const Vector3F &getPosition() const { return position; }
    const Color &getColor() const { return color; }
};

#endif

// Vector3F and Color: the lab's float triples (last week's classes, the parts this lab uses).
#ifndef SCENERY_VECTOR3F_H
#define SCENERY_VECTOR3F_H

#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

// float arithmetic must be float: no excess precision (x86-64 SSE evaluates
// float in float; x87 would not, and every rounding the vectors assume would move).
static_assert(FLT_EVAL_METHOD == 0, "float expressions must be evaluated in float");

#ifndef SCENERY_STABLE
#define SCENERY_STABLE 0   // 0: the lab's formulas exactly; 1: spec/05's stable ones;
                           // 2: spec/15-16's answers that round once (rounded.cc)
#endif

class Vector3F {
public:
    float x, y, z;

    Vector3F() : x(0), y(0), z(0) {}
    Vector3F(float x, float y, float z) : x(x), y(y), z(z) {}

    Vector3F operator+(const Vector3F &v) const { return Vector3F(x + v.x, y + v.y, z + v.z); }
    Vector3F operator-(const Vector3F &v) const { return Vector3F(x - v.x, y - v.y, z - v.z); }
    Vector3F operator*(float s) const { return Vector3F(x * s, y * s, z * s); }
    Vector3F operator/(float s) const { return Vector3F(x / s, y / s, z / s); }
    bool operator==(const Vector3F &v) const { return x == v.x && y == v.y && z == v.z; }

    // Left to right, as spec/01's Vec3.dot: the roundings the tolerances assume.
    float dot(const Vector3F &v) const { return x * v.x + y * v.y + z * v.z; }

    // The textbook magnitude: overflows once |v| > 1.8e19 and underflows below 1e-19.
    float magnitude() const { return std::sqrt(dot(*this)); }

    bool isZero() const { return x == 0 && y == 0 && z == 0; }
    bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }
};

// v = v' * 2^e exactly, with the largest |v'_i| in [1/2, 1) (spec/01, "Scaling by a power of two").
inline Vector3F splitExponent(const Vector3F &v, int &e) {
    std::frexp(std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z))), &e);
    return Vector3F(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
}

// |v| without overflow or underflow of the squares: scale, measure, unscale.
inline float scaledLength(const Vector3F &v) {
    if (v.isZero()) return 0;
    int e;
    Vector3F w = splitExponent(v, e);
    return std::ldexp(w.magnitude(), e);
}

// v/|v| as the build's formulas compute it; v must not be zero.
inline Vector3F normalized(const Vector3F &v) {
#if SCENERY_STABLE
    int e;
    Vector3F w = splitExponent(v, e);
    return w / w.magnitude();
#else
    return v / v.magnitude();
#endif
}

// The check every constructor makes: a finite number, or an error naming it.
inline float requireFinite(float value, const std::string &name) {
    if (!std::isfinite(value)) throw std::invalid_argument(name + " must be finite");
    return value;
}

inline const Vector3F &requireFinite(const Vector3F &v, const std::string &name) {
    requireFinite(v.x, name + "[0]");
    requireFinite(v.y, name + "[1]");
    requireFinite(v.z, name + "[2]");
    return v;
}

class Color {
public:
    float r, g, b;
    Color() : r(0), g(0), b(0) {}
    Color(float r, float g, float b) : r(r), g(g), b(b) {}
};

// Channels finite and >= 0 (a light may exceed 1), or an error naming the argument.
inline const Color &requireColor(const Color &c, const std::string &name) {
    const float channels[3] = {c.r, c.g, c.b};
    for (int i = 0; i < 3; ++i) {
        std::string channel = name + "[" + std::to_string(i) + "]";
        if (requireFinite(channels[i], channel) < 0) throw std::invalid_argument(channel + " must be >= 0");
    }
    return c;
}

#endif

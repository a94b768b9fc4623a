#include "sphere.h"

#include <algorithm>

#if SCENERY_STABLE == 2
#include "rounded.h"

namespace {
thread_local int lastRungSettled = -1;
}

const char *Sphere::lastRung() { return rungName(lastRungSettled); }
#endif

Sphere::Sphere(const Vector3F &c, float r)
    : center(requireFinite(c, "center")), radius(requireFinite(r, "radius")) {
    if (radius <= 0) throw std::invalid_argument("radius must be > 0");
}

namespace {

// The lab's convention applied to the real roots, given in increasing order.
int labConvention(const float *roots, int n, float &t1, float &t2) {
    float valid[2];
    int count = 0;
    for (int i = 0; i < n; ++i)
        if (validT(roots[i])) valid[count++] = roots[i] + 0.0f;
    if (count == 2 && valid[0] == valid[1]) count = 1;   // two equal t are one point (decision 1)
    t1 = count > 0 ? valid[0] : NO_INTERSECTION;
    t2 = count > 1 ? valid[1] : NO_INTERSECTION;
    return count;
}

#if SCENERY_STABLE == 1
// (P - C) 2^-p: p = 0 unless a component of P - C overflows; then P/2 - C/2
// (which fits: spec/05, 'The top of the range') and p = 1.
Vector3F difference(const Vector3F &P, const Vector3F &C, int &p) {
    Vector3F f = P - C;
    p = 0;
    if (std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z)) return f;
    p = 1;
    return P * 0.5f - C * 0.5f;
}
#endif

}  // namespace

int Sphere::getIntersections(const Ray &r, float &t1, float &t2) const {
    const Vector3F &P = r.getOrigin();
    float roots[2];
    int n;
#if SCENERY_STABLE == 2
    // spec/15: the exact roots for these float inputs, each rounded once to float.
    n = roundedRoots(P, r.getGivenDirection(), r.isNormalized(), center, radius, roots, lastRungSettled);
#elif SCENERY_STABLE
    // spec/05, 'A formulation that keeps its accuracy'.
    int e;                                          // D = 2^e D'
    Vector3F D = splitExponent(r.getDirection(), e);
    int p;                                          // f0 = (P - C) 2^-p, in range
    Vector3F f0 = difference(P, center, p);         // relative to the center
    int s;                                          // f = 2^s f', rho = 2^s rho': no square over- or underflows
    std::frexp(std::fmax(std::fmax(std::fabs(f0.x), std::fabs(f0.y)),
                         std::fmax(std::fabs(f0.z), std::ldexp(radius, -p))), &s);
    Vector3F f(std::ldexp(f0.x, -s), std::ldexp(f0.y, -s), std::ldexp(f0.z, -s));
    float rho = std::ldexp(radius, -p - s);
    float a = D.dot(D);
    float b = 2 * f.dot(D);
    float c = f.dot(f) - rho * rho;
    Vector3F l = f - D * (b / (2 * a));             // center to the line's closest point
    float lLen = scaledLength(l);
    float discrim = 4 * a * (rho + lLen) * (rho - lLen);   // = b^2 - 4ac, no cancellation
    if (discrim < 0) return labConvention(roots, 0, t1, t2);
    if (discrim == 0) {
        roots[0] = -b / (2 * a);
        n = 1;
    } else {
        float q = -0.5f * (b + std::copysign(std::sqrt(discrim), b));
        roots[0] = q / a;
        roots[1] = c / q;
        if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
        n = 2;
    }
    for (int i = 0; i < n; ++i) roots[i] = std::ldexp(roots[i], s + p - e);   // tau = 2^(e-s-p) t
#else
    // The lab's a, b, c and (-b -+ sqrt(b^2 - 4ac)) / 2a, exactly as the lab gives them.
    const Vector3F &D = r.getDirection();
    const Vector3F &C = center;
    float a = D.dot(D);
    float b = 2 * (P.dot(D) - D.dot(C));
    float c = P.dot(P) + C.dot(C) - 2 * (P.dot(C)) - radius * radius;
    float disc = b * b - 4 * a * c;
    if (disc < 0) return labConvention(roots, 0, t1, t2);
    if (disc == 0) {
        roots[0] = -b / (2 * a);
        n = 1;
    } else {
        // An overflowed b*b makes disc inf or NaN; so are the roots, and validT drops them.
        float root = std::sqrt(disc);
        roots[0] = (-b - root) / (2 * a);
        roots[1] = (-b + root) / (2 * a);
        n = 2;
    }
#endif
    return labConvention(roots, n, t1, t2);
}

#if SCENERY_STABLE == 2
float Sphere::firstHit(const Ray &r, ExactHit &hit) const {
    float roots[2];
    int n = roundedRoots(r.getOrigin(), r.getGivenDirection(), r.isNormalized(), center, radius, roots,
                         lastRungSettled);
    hit.sphere = true;
    hit.v = center;
    hit.s = radius;
    for (int i = 0; i < n; ++i)
        if (validT(roots[i])) {
            hit.which = i;
            return roots[i] + 0.0f;
        }
    return NO_INTERSECTION;
}

Vector3F Sphere::getHitNormal(const Ray &r) const {
    ExactHit hit;
    if (firstHit(r, hit) < 0) throw std::invalid_argument("the ray misses the sphere: no normal at a hit");
    return roundedHitNormal(r.getOrigin(), r.getGivenDirection(), r.isNormalized(), center, radius, hit.which);
}
#endif

float Sphere::intersection(const Ray &r) const {
    // t1 is either the closest intersection point or NO_INTERSECTION.
    float t1, t2;
    getIntersections(r, t1, t2);
    return t1;
}

// (X - C)/|X - C|, the outward normal (decision 3); the center has none.
Vector3F Sphere::getSurfaceNormal(const Vector3F &point) const {
    requireFinite(point, "point");
    if (point == center) throw std::invalid_argument("point is the sphere's center, where no normal is defined");
#if SCENERY_STABLE == 2
    return roundedUnit(point, center);   // spec/16, "The normal": rounded once
#elif SCENERY_STABLE
    int p;
    return normalized(difference(point, center, p));
#else
    return normalized(point - center);
#endif
}

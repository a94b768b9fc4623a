// Answers that round once (spec/15-rounding-once.md), for the rounded build
// (SCENERY_STABLE=2): binary32 answers that are the exact values for the float
// inputs — sphere roots, a plane's t, points, normals, a scene's closest hit —
// each rounded once to float.
#ifndef SCENERY_ROUNDED_H
#define SCENERY_ROUNDED_H

#include "vector3f.h"

// Which rung settled a case: spec/15's three, in order.
enum Rung { RUNG_BINARY64 = 0, RUNG_DOUBLE_WORD = 1, RUNG_EXACT = 2 };

const char *rungName(int rung);

// Whether SCENERY_EXACT is set: every answer then comes from its exact rung
// alone, and the scene compares every pair of hits exactly (for the tests).
bool roundedExactOnly();

// The real roots of |P + d t - C| = radius that round to t >= 0 or to a
// negative value, each the exact root rounded once to float, in increasing
// order, into roots[0..n); n is returned.  d is D as given (normalize =
// false) or D / |D| computed exactly (normalize = true).  A negative root
// is returned as -inf, a root past FLT_MAX as +inf: the lab's convention
// then drops both.  `rung` says which rung settled them.
int roundedRoots(const Vector3F &P, const Vector3F &D, bool normalize, const Vector3F &C, float radius,
                 float roots[2], int &rung);

// The plane X.N + d = 0's t = -(P.N + d)/(D.N) (times |D| when normalize: the
// t of D/|D| exactly), rounded once to float: -inf if negative, +inf past
// FLT_MAX, NaN where D.N = 0 exactly (parallel).
float roundedPlaneT(const Vector3F &P, const Vector3F &D, bool normalize, const Vector3F &N, float d);

// P + D t (D/|D| exactly when normalize), each coordinate rounded once to
// float (+-inf past FLT_MAX).  t >= 0.
Vector3F roundedPointAt(const Vector3F &P, const Vector3F &D, bool normalize, float t);

// (X - C)/|X - C| rounded once per component (a plane's N/|N|: X = N, C = 0).  X != C.
Vector3F roundedUnit(const Vector3F &X, const Vector3F &C);

// The sphere's unit normal (X - C)/r at the exact point of its root `which`
// (0: the near one, or a tangent's; 1: the far one), rounded once per component.
Vector3F roundedHitNormal(const Vector3F &P, const Vector3F &D, bool normalize, const Vector3F &C, float radius,
                          int which);

// One object's closest hit, as an exact comparison needs it: a sphere (center,
// radius) and which of its roots, or a plane (normal, distance).
struct ExactHit {
    bool sphere = false;
    Vector3F v;       // the center, or the normal
    float s = 0;      // the radius, or the distance
    int which = 0;    // a sphere's root: 0 near (or a tangent's), 1 far
};

// sign(t_A - t_B) for the exact t of two hits of the ray P + D t (D as given:
// a normalized ray's t are these times |D|, in the same order).
int compareHits(const Vector3F &P, const Vector3F &D, const ExactHit &A, const ExactHit &B);

#endif

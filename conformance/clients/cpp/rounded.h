// Sphere roots that round once (spec/15-rounding-once.md), for the rounded
// build (SCENERY_STABLE=2): binary32 answers that are the exact roots for the
// float inputs, rounded once to float.
#ifndef SCENERY_ROUNDED_H
#define SCENERY_ROUNDED_H

#include "vector3f.h"

// Which rung settled a case: spec/15's three, in order.
enum Rung { RUNG_BINARY64 = 0, RUNG_DOUBLE_WORD = 1, RUNG_EXACT = 2 };

const char *rungName(int rung);

// The real roots of |P + d t - C| = radius that round to t >= 0 or to a
// negative value, each the exact root rounded once to float, in increasing
// order, into roots[0..n); n is returned.  d is D as given (normalize =
// false) or D / |D| computed exactly (normalize = true).  A negative root
// is returned as -inf, a root past FLT_MAX as +inf: the lab's convention
// then drops both.  `rung` says which rung settled them.
int roundedRoots(const Vector3F &P, const Vector3F &D, bool normalize, const Vector3F &C, float radius,
                 float roots[2], int &rung);

#endif

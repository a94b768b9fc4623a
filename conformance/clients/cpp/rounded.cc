// spec/15-16's rounds-once formulation for binary32 answers, in C++ (the rounded
// build, SCENERY_STABLE=2).  For a sphere's roots, three rungs, the first whose
// test passes for every root answering (Ziv's strategy):
//
//   1. binary64: spec/05's stable formulation carried in double on the float
//      inputs (the direction normalized in double), with spec/15's bound
//      8 u kappa and its rounding test;
//   2. double-word: the same roots after one Newton step on a residual
//      evaluated with error-free transformations (TwoSum, and TwoProduct by
//      std::fma), spec/15's bound E_dw and the same test;
//   3. exact: every decision made by the sign of an exact expression — the
//      count by b^2 - ac, each root's sign by c and b, and each rounding by
//      the sign of the quadratic (and of its derivative) at the binary32
//      midpoints around the root — evaluated exactly as floating-point
//      expansions (Shewchuk's arithmetic).
//
// The other operations (spec/16: a plane's t, a point,
// the normals, a scene's closest hit) have rungs 1 and 3: the lab's formula in
// double with a bound, then the exact signs — a plane's t against a midpoint
// m by m (D.N) + (P.N + d), a point's or a normal's by squaring away its one
// square root, a normal at a hit and a scene's tied hits through the
// quadratics (a rational against a root: a u^2 + 2 b u v + c v^2; two roots of
// one ray: the linear difference of their quadratics).  With float inputs
// (multiples of 2^-149 below 2^128) and midpoints (multiples of 2^-150 below
// 2^128) every one of these expressions is of degree at most 6 in them, so
// every term of every expansion lies below 2^800 and is a multiple of 2^-900,
// and double holds each one exactly: no overflow, no underflow, no rounding.
// The exact rungs are always correctly rounded.
//
// Rungs 1 and 2 are the reference's (reference/rounded.py) operation for
// operation, so they settle the same cases; rung 3 answers what the
// reference's integer rung answers, by other means (one of the exact
// computations kept apart on purpose: spec/13, "The independent exact
// computations").
#include "rounded.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

const double U = 0x1p-53;   // binary64's unit roundoff

// SCENERY_EXACT set: every answer by its exact rung alone, so that the tests can
// hold the exact rungs to the reference's answers on every case, not only on the
// few the fast rungs leave them.
bool exactOnly() {
    static const bool only = std::getenv("SCENERY_EXACT") != nullptr;
    return only;
}

// ---- error-free transformations -----------------------------------------

// s = fl(x + y), x + y = s + e exactly (Knuth).
inline void twoSum(double x, double y, double &s, double &e) {
    s = x + y;
    double yPart = s - x;
    e = (x - (s - yPart)) + (y - yPart);
}

// p = fl(x y), x y = p + e exactly when e is representable (std::fma: one rounding).
inline void twoProduct(double x, double y, double &p, double &e) {
    p = x * y;
    e = std::fma(x, y, -p);
}

inline double max3(double x, double y, double z) { return std::fmax(std::fmax(x, y), z); }

// The e with max |x_i| in [2^(e-1), 2^e).
inline int exponentOf(double x, double y, double z, double w) {
    int e;
    std::frexp(std::fmax(max3(std::fabs(x), std::fabs(y), std::fabs(z)), std::fabs(w)), &e);
    return e;
}

// CPython 3.11's math.hypot for three components of a vector whose largest
// |component| is in [1/2, 1) (its scale factor is then 1): the reference
// normalizes with it, so the binary64 rung starts from the same unit vector.
double hypot3(const double v[3]) {
    const double T27 = 134217729.0;   // 2^27 + 1
    double csum = 1.0, frac1 = 0.0, frac2 = 0.0, frac3 = 0.0, old, x, t, hi, lo;
    for (int i = 0; i < 3; ++i) {
        x = std::fabs(v[i]);
        t = x * T27;
        hi = t - (t - x);
        lo = x - hi;
        x = hi * hi;
        old = csum;
        csum += x;
        frac1 += (old - csum) + x;
        x = 2.0 * hi * lo;
        old = csum;
        csum += x;
        frac2 += (old - csum) + x;
        frac3 += lo * lo;
    }
    double h = std::sqrt(csum - 1.0 + (frac1 + frac2 + frac3));
    x = h;
    t = x * T27;
    hi = t - (t - x);
    lo = x - hi;
    x = -hi * hi;
    old = csum;
    csum += x;
    frac1 += (old - csum) + x;
    x = -2.0 * hi * lo;
    old = csum;
    csum += x;
    frac2 += (old - csum) + x;
    x = -lo * lo;
    old = csum;
    csum += x;
    frac3 += (old - csum) + x;
    x = csum - 1.0 + (frac1 + frac2 + frac3);
    return h + x / (2.0 * h);
}

// ---- rung 1: the stable formulation in binary64 (spec/15, "Binary32 answers: the stable formulation in binary64") ----

// Chapter 5's scaled problem |f + D tau| = r as the stable steps compute it in
// double, with what the bounds need (the reference's Scaled).
struct Scaled {
    double D[3], f[3], r, a, b, c, lLen, discrim, M, lError, rho = 0;
    int e, s;

    Scaled(const double P[3], const double Din[3], const double C[3], double radius) {
        std::frexp(max3(std::fabs(Din[0]), std::fabs(Din[1]), std::fabs(Din[2])), &e);
        for (int i = 0; i < 3; ++i) D[i] = std::ldexp(Din[i], -e);
        double f0[3] = {P[0] - C[0], P[1] - C[1], P[2] - C[2]};
        s = exponentOf(f0[0], f0[1], f0[2], radius);
        for (int i = 0; i < 3; ++i) f[i] = std::ldexp(f0[i], -s);
        r = std::ldexp(radius, -s);
        a = D[0] * D[0] + D[1] * D[1] + D[2] * D[2];
        b = 2 * (f[0] * D[0] + f[1] * D[1] + f[2] * D[2]);
        c = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) - r * r;
        double h = b / (2 * a), l[3];
        for (int i = 0; i < 3; ++i) l[i] = f[i] - D[i] * h;
        lLen = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        discrim = 4 * a * (r + lLen) * (r - lLen);
        double big = 0;
        for (int i = 0; i < 3; ++i) big = std::fmax(big, std::fmax(std::fabs(P[i]), std::fabs(C[i])));
        M = std::ldexp(big, -s);
        lError = 0x1p-46 * (3 * max3(std::fabs(f[0]), std::fabs(f[1]), std::fabs(f[2])) + r);
    }

    // Whether the discriminant's sign is certain and rho small enough.
    bool decided() {
        if (!(std::isfinite(discrim) && r != lLen)) return false;
        rho = 4 * U + lError / std::fabs(r - lLen);
        return rho <= 0x1p-10;
    }

    // 8 u kappa, kappa bounded from computed quantities.
    double bound(double tau, double R) const {
        double kappa = 2 * r * (6 * M + 3 * std::fabs(tau) + r) / R;
        return 8 * U * kappa;
    }

    // The stable roots (near, far), g'(tau) there and each one's bound; 0 or 2.
    int roots(double tau[2], double slope[2], double first[2]) const {
        if (discrim < 0) return 0;
        double R = std::sqrt(discrim);
        double q = -0.5 * (b + std::copysign(R, b));
        double x = q / a, y = c / q;
        tau[0] = std::fmin(x, y);
        tau[1] = std::fmax(x, y);
        slope[0] = -R;
        slope[1] = R;
        for (int i = 0; i < 2; ++i) first[i] = bound(tau[i], R);
        return 2;
    }
};

// Ziv's test at binary32 (the reference's settle): the float every value
// within `bound` of hi + lo rounds to, if there is one and it is not zero.
bool settle(double hi, double lo, double bound, float &out) {
    if (!(std::isfinite(hi) && std::isfinite(lo) && bound < HUGE_VAL)) return false;
    double width = bound * (1 + 0x1p-40) + 0x1p-50 * std::fabs(hi) + 0x1p-1074;
    float below = static_cast<float>(hi + (lo - width)), above = static_cast<float>(hi + (lo + width));
    if (!(below == above && above != 0)) return false;
    out = below;
    return true;
}

// Rung 1: -1 if the discriminant is undecided, else the number of roots, each
// in t with its bound.
int binary64Roots(const double P[3], const double unit[3], const double C[3], double radius,
                  double t[2], double bound[2]) {
    Scaled problem(P, unit, C, radius);
    if (!problem.decided()) return -1;
    double tau[2], slope[2], first[2];
    int n = problem.roots(tau, slope, first);
    int k = problem.e - problem.s;
    for (int i = 0; i < n; ++i) {
        t[i] = std::ldexp(tau[i], -k);
        bound[i] = std::ldexp(first[i], -k);
    }
    return n;
}

// ---- rung 2: one Newton step on a double-word residual ----------------------

// g = |f + f_error + D tau|^2 - r^2 in double-word arithmetic; W = max |w_i|.
double residual(const double f[3], const double fError[3], const double D[3], double r, double tau,
                double &W) {
    double hi, lo;
    twoProduct(-r, r, hi, lo);
    W = 0;
    for (int i = 0; i < 3; ++i) {
        double p, pError, w, wError, square, squareError, sumError;
        twoProduct(D[i], tau, p, pError);
        twoSum(f[i], p, w, wError);
        wError += fError[i] + pError;
        twoProduct(w, w, square, squareError);
        twoSum(hi, square, hi, sumError);
        lo += sumError + squareError + (2 * w + wError) * wError;
        W = std::fmax(W, std::fabs(w));
    }
    return hi + lo;
}

// |D| as a double-word (n, nLo), for a scaled D.
void norm(const double D[3], double &n, double &nLo) {
    double hi = 0, lo = 0;
    for (int i = 0; i < 3; ++i) {
        double square, squareError, sumError;
        twoProduct(D[i], D[i], square, squareError);
        twoSum(hi, square, hi, sumError);
        lo += sumError + squareError;
    }
    n = std::sqrt(hi);
    double square, squareError;
    twoProduct(n, n, square, squareError);
    nLo = ((hi - square) - squareError + lo) / (2 * n);
}

// Rung 2: -1 if undecided, else the number of roots, each a double-word
// (hi, lo) in t (of the unit direction when normalize) with its bound.
int refinedRoots(const double P[3], const double D[3], const double C[3], double radius, bool normalize,
                 double hiOut[2], double loOut[2], double boundOut[2]) {
    Scaled problem(P, D, C, radius);
    if (!problem.decided()) return -1;
    double fError[3], s, e;
    for (int i = 0; i < 3; ++i) {
        twoSum(P[i], -C[i], s, e);
        fError[i] = std::ldexp(e, -problem.s);
    }
    double Mf = max3(std::fabs(problem.f[0]), std::fabs(problem.f[1]), std::fabs(problem.f[2]));
    double rho = problem.rho, a = problem.a, r = problem.r;
    double tau[2], slope[2], first[2];
    int n = problem.roots(tau, slope, first);
    for (int i = 0; i < n; ++i) {
        double W, g = residual(problem.f, fError, problem.D, r, tau[i], W);
        double delta = -g / slope[i];
        double hi, lo;
        twoSum(tau[i], delta, hi, lo);
        double R = std::fabs(slope[i]);
        double gError = 0x1p-100 * (r * r + 3 * W * (3 * Mf + 3 * std::fabs(tau[i]) + 3 * W));
        double bound = ((rho * first[i] + 2 * a * first[i] * first[i] / R + 2 * gError / R) * (1 + 2 * rho)
                        + 0x1p-50 * std::fabs(delta) + 0x1p-1060);
        int k;
        if (normalize) {
            double m, mLo, p, pError;
            norm(problem.D, m, mLo);
            twoProduct(hi, m, p, pError);
            twoSum(p, pError + (hi * mLo + lo * m), hi, lo);
            bound = bound * (m + std::fabs(mLo)) * (1 + 4 * U) + 0x1p-100 * std::fabs(p);
            k = -problem.s;
        } else {
            k = problem.e - problem.s;
        }
        hiOut[i] = std::ldexp(hi, -k);
        loOut[i] = std::ldexp(lo, -k);
        boundOut[i] = std::ldexp(bound, -k) + 0x1p-1074;
    }
    return n;
}

// ---- rung 3: exact signs, by floating-point expansions -----------------------

// An exact sum of doubles, kept nonoverlapping in increasing magnitude with no
// zero components (empty: 0), as Shewchuk's Grow-Expansion and Compress keep
// it.  Exact as long as no component overflows or underflows, which the
// magnitudes here guarantee (the header comment).
class Expansion {
    std::vector<double> h;

public:
    Expansion() {}
    explicit Expansion(double x) { add(x); }

    // h + b (Grow-Expansion, zero-eliminating).
    Expansion &add(double b) {
        std::vector<double> out;
        out.reserve(h.size() + 1);
        double Q = b;
        for (double component : h) {
            double sum, error;
            twoSum(Q, component, sum, error);
            if (error != 0) out.push_back(error);
            Q = sum;
        }
        if (Q != 0) out.push_back(Q);
        h.swap(out);
        return *this;
    }

    // Shewchuk's Compress: the same value in fewer components.
    void compress() {
        if (h.size() < 2) return;
        std::vector<double> g(h.size());
        size_t bottom = h.size() - 1;
        double Q = h[bottom];
        for (size_t i = h.size() - 1; i-- > 0;) {
            double sum, error;
            twoSum(Q, h[i], sum, error);
            if (error != 0) {
                g[bottom--] = sum;
                Q = error;
            } else {
                Q = sum;
            }
        }
        std::vector<double> out;
        for (size_t i = bottom + 1; i < g.size(); ++i) {
            double sum, error;
            twoSum(g[i], Q, sum, error);
            if (error != 0) out.push_back(error);
            Q = sum;
        }
        if (Q != 0) out.push_back(Q);
        h.swap(out);
    }

    Expansion operator+(const Expansion &o) const {
        Expansion sum = *this;
        for (double component : o.h) sum.add(component);
        sum.compress();
        return sum;
    }
    Expansion operator-() const {
        Expansion n = *this;
        for (double &component : n.h) component = -component;
        return n;
    }
    Expansion operator-(const Expansion &o) const { return *this + (-o); }
    Expansion operator*(double b) const {
        Expansion product;
        for (double component : h) {
            double p, e;
            twoProduct(component, b, p, e);
            product.add(e);
            product.add(p);
        }
        product.compress();
        return product;
    }
    Expansion operator*(const Expansion &o) const {
        Expansion product;
        for (double x : h)
            for (double y : o.h) {
                double p, e;
                twoProduct(x, y, p, e);
                product.add(e);
                product.add(p);
            }
        product.compress();
        return product;
    }

    // The sign of the exact value: that of its largest component.
    int sign() const { return h.empty() ? 0 : (h.back() > 0 ? 1 : -1); }
};

// sign(A sqrt(a) + B), for a > 0, exactly.
int signWithRoot(const Expansion &A, const Expansion &B, const Expansion &a) {
    int sA = A.sign(), sB = B.sign();
    if (sA == 0) return sB;
    if (sB == 0 || sA == sB) return sA;
    return sA * (A * A * a - B * B).sign();
}

// The quadratic g(t) = a t^2 + 2 b t + c (b the half coefficient) of |f + D t|^2 = r^2,
// exactly, in t for D as given or, when `unit`, in t for D/|D|:
// g_u(t) = t^2 + 2 t b/sqrt(a) + c.
struct Exact {
    Expansion a, b, c;
    bool unit;

    Exact(const double P[3], const double D[3], const double C[3], double r, bool normalize)
        : unit(normalize) {
        for (int i = 0; i < 3; ++i) {
            double s, e;
            twoSum(P[i], -C[i], s, e);            // f_i = s + e exactly
            Expansion f(e);
            f.add(s);
            a = a + Expansion(D[i]) * D[i];
            b = b + f * D[i];
            c = c + f * f;
        }
        c = c - Expansion(r) * r;
    }

    // sign(m - t_v), t_v = the vertex (-b/a, or -b/sqrt(a) in unit t), for m >= 0.
    int vertexSide(double m) const {
        if (!unit) return (a * m + b).sign();
        return signWithRoot(Expansion(m), b, a);
    }

    // sign(g(m)).
    int value(double m) const {
        double m2, m2Error;
        twoProduct(m, m, m2, m2Error);
        Expansion square(m2Error);
        square.add(m2);
        if (!unit) return (a * square + b * (2 * m) + c).sign();
        return signWithRoot(square + c, b * (2 * m), a);
    }
};

enum Which { NEAR, FAR, TANGENT };

// sign(m - t*) for the root t* of kind `which`, m >= 0, exactly.
int compareToRoot(const Exact &q, Which which, double m) {
    int side = q.vertexSide(m);
    if (which == TANGENT) return side;
    if (which == NEAR) return side >= 0 ? 1 : -q.value(m);
    return side <= 0 ? -1 : q.value(m);
}

const uint32_t INF_BITS = 0x7f800000u;

float fromBits(uint32_t k) {
    float x;
    std::memcpy(&x, &k, sizeof x);
    return x;
}

uint32_t toBits(float x) {
    uint32_t k;
    std::memcpy(&k, &x, sizeof k);
    return k;
}

// sign(the midpoint above the float with bits k - v*), `compare` giving
// sign(m - v*) for a double m; +1 above FLT_MAX's.
template <class Compare>
int aboveMidpoint(const Compare &compare, uint32_t k) {
    if (k >= INF_BITS) return 1;
    double x = static_cast<double>(fromBits(k));
    double next = k + 1 == INF_BITS ? 0x1p128 : static_cast<double>(fromBits(k + 1));
    return compare((x + next) / 2);   // exact: 25 bits
}

// The positive exact value v* rounded to float (ties to even; +inf past FLT_MAX's
// midpoint), found from `guess` by the smallest k whose upper midpoint is >= v*;
// compare(m) = sign(m - v*), exactly.
template <class Compare>
float roundPositive(const Compare &compare, double guess) {
    if (!(guess >= 0)) guess = 1;
    float g = static_cast<float>(std::fmin(guess, static_cast<double>(FLT_MAX)));
    int64_t k0 = toBits(g), lo, hi;   // the answer is in (lo, hi]: up(lo) false, up(hi) true
    if (aboveMidpoint(compare, static_cast<uint32_t>(k0)) >= 0) {
        hi = k0;
        for (int64_t step = 1;; step *= 2) {
            int64_t k = k0 - step;
            if (k < 0) {
                lo = -1;
                break;
            }
            if (aboveMidpoint(compare, static_cast<uint32_t>(k)) < 0) {
                lo = k;
                break;
            }
            hi = k;
        }
    } else {
        lo = k0;
        for (int64_t step = 1;; step *= 2) {
            int64_t k = k0 + step;
            if (k >= INF_BITS) {
                hi = INF_BITS;
                break;
            }
            if (aboveMidpoint(compare, static_cast<uint32_t>(k)) >= 0) {
                hi = k;
                break;
            }
            lo = k;
        }
    }
    while (hi - lo > 1) {
        int64_t mid = lo + (hi - lo) / 2;
        if (aboveMidpoint(compare, static_cast<uint32_t>(mid)) >= 0)
            hi = mid;
        else
            lo = mid;
    }
    uint32_t k = static_cast<uint32_t>(hi);
    if (k < INF_BITS && (k & 1) && aboveMidpoint(compare, k) == 0) ++k;   // a tie: to even
    return fromBits(k);
}

// The positive exact root t* of kind `which` rounded to float.
float roundRoot(const Exact &q, Which which, double guess) {
    return roundPositive([&](double m) { return compareToRoot(q, which, m); }, guess);
}

// Rung 3: the roots decided and rounded exactly; guesses (t of the roots, in
// the answer's units, or NaN) only start the search.
int exactRoots(const double P[3], const double D[3], const double C[3], double r, bool normalize,
               const double guess[2], float roots[2]) {
    Exact q(P, D, C, r, normalize);
    int delta = (q.b * q.b - q.a * q.c).sign();
    if (delta < 0) return 0;
    int sc = q.c.sign(), sb = q.b.sign();
    if (delta == 0) {   // tangent: one root, -b/a, of the sign of -b
        roots[0] = sb > 0 ? -INFINITY : sb == 0 ? 0.0f : roundRoot(q, TANGENT, guess[0]);
        return 1;
    }
    // Signs of the near and far roots: c < 0, one each side of 0; c = 0, one is
    // 0 and the other has the sign of -b; c > 0, both the sign of -b.
    int nearSign = sc < 0 ? -1 : sc == 0 ? (sb < 0 ? 0 : -1) : -sb;
    int farSign = sc < 0 ? 1 : sc == 0 ? (sb < 0 ? 1 : 0) : -sb;
    roots[0] = nearSign < 0 ? -INFINITY : nearSign == 0 ? 0.0f : roundRoot(q, NEAR, guess[0]);
    roots[1] = farSign < 0 ? -INFINITY : farSign == 0 ? 0.0f : roundRoot(q, FAR, guess[1]);
    return 2;
}

// ---- the other operations (spec/16) ------------------------------------------
//
// Each is rounded once as the roots are: a fast rung, the reference's binary64
// formula on the float inputs with a bound of its error and settle's test, then
// an exact rung that rounds by the signs of exact expansions at float midpoints
// (roundSigned).  Their expressions are of degree at most 6 in the inputs and
// the midpoint (the header comment): every component a multiple of 2^-900
// below 2^800.

// v / |v| as chapter 1's normalized computes it in double: scaled by a power of
// two, hypot (CPython's, hypot3), divided.  v != 0.
void normalizedDouble(const double v[3], double out[3]) {
    int e;
    std::frexp(max3(std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])), &e);
    double w[3];
    for (int i = 0; i < 3; ++i) w[i] = std::ldexp(v[i], -e);
    double length = hypot3(w);
    for (int i = 0; i < 3; ++i) out[i] = w[i] / length;
}

// |v| as CPython's math.hypot(*v) computes it (the same scaling, exact here).
double lengthDouble(const double v[3]) {
    int e;
    std::frexp(max3(std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])), &e);
    double w[3];
    for (int i = 0; i < 3; ++i) w[i] = std::ldexp(v[i], -e);
    return std::ldexp(hypot3(w), e);
}

// settle() for a value whose sign needs no certifying: also an exact 0.
bool settleValue(double x, double bound, float &out) {
    if (x == 0 && bound == 0) {
        out = 0.0f;
        return true;
    }
    return settle(x, 0.0, bound, out);
}

// The exact value v* of either sign rounded to float (ties to even), +0 for 0;
// compare(m) = sign(m - v*) for any double m, exactly.
template <class Compare>
float roundSigned(const Compare &compare, double guess) {
    int sign = -compare(0.0);
    if (sign == 0) return 0.0f;
    if (sign > 0) return roundPositive(compare, guess);
    return -roundPositive([&](double m) { return -compare(-m); }, -guess) + 0.0f;
}

// An expansion holding x - y exactly.
Expansion difference(double x, double y) {
    double s, e;
    twoSum(x, -y, s, e);
    Expansion out(e);
    out.add(s);
    return out;
}

// -- the plane's t --

// The fast rung (the reference's plane_binary64): t = -(P.N + d)/(D.N) in
// double, times |D| for a normalized ray, and its bound; false where the sign
// of D.N is not certain.
bool planeBinary64(const double P[3], const double D[3], const double N[3], double d, bool normalize,
                   double &t, double &bound) {
    double n = (P[0] * N[0] + P[1] * N[1] + P[2] * N[2]) + d, m = D[0] * N[0] + D[1] * N[1] + D[2] * N[2];
    double sizeN = std::fabs(P[0] * N[0]) + std::fabs(P[1] * N[1]) + std::fabs(P[2] * N[2]) + std::fabs(d);
    double sizeM = std::fabs(D[0] * N[0]) + std::fabs(D[1] * N[1]) + std::fabs(D[2] * N[2]);
    double errorN = 4 * U * sizeN, errorM = 4 * U * sizeM;
    if (!(std::fabs(m) > errorM)) return false;
    t = -n / m;
    bound = U * std::fabs(t) + (errorN + std::fabs(t) * (1 + 2 * U) * errorM) / (std::fabs(m) - errorM);
    if (normalize) {
        double length = lengthDouble(D);
        bound = length * ((1 + 2 * U) * bound + 2 * U * std::fabs(t)) + 2 * U * std::fabs(t * length);
        t = t * length;
    }
    return true;
}

// The plane's t exactly: n = P.N + d and M = D.N; t* = -n/M, times sqrt(a) =
// |D| for the unit direction.
struct PlaneExact {
    Expansion n, M, a;
    bool unit;

    PlaneExact(const double P[3], const double D[3], const double N[3], double d, bool normalize)
        : unit(normalize) {
        for (int i = 0; i < 3; ++i) {
            n = n + Expansion(P[i]) * N[i];
            M = M + Expansion(D[i]) * N[i];
            a = a + Expansion(D[i]) * D[i];
        }
        n = n + Expansion(d);
    }

    // sign(m - t*) = sign(M) sign(m M + n), or sign(M) sign(n sqrt(a) + m M); M != 0.
    int compare(double m) const {
        int sM = M.sign();
        return unit ? sM * signWithRoot(n, M * m, a) : sM * (M * m + n).sign();
    }
};

// -- a sphere's root against a rational --

// sign(u/v - t*) for the root t* of kind `which` of q (for D as given), v != 0:
// as compareToRoot, with a t/v - t_v of the sign of v (a u + b v) and g(u/v) of
// the sign of a u^2 + 2 b u v + c v^2.
int compareToRootRational(const Exact &q, Which which, const Expansion &u, const Expansion &v) {
    int side = v.sign() * (q.a * u + q.b * v).sign();
    if (which == TANGENT) return side;
    if (which == NEAR && side >= 0) return 1;
    if (which == FAR && side <= 0) return -1;
    int value = (q.a * u * u + q.b * u * v * 2.0 + q.c * v * v).sign();
    return which == NEAR ? -value : value;
}

// The kind of the sphere's root `which` (0 near, 1 far), a tangent's where b^2 = ac.
Which kindOf(const Exact &q, int which) {
    if ((q.b * q.b - q.a * q.c).sign() == 0) return TANGENT;
    return which == 0 ? NEAR : FAR;
}

}  // namespace

bool roundedExactOnly() { return exactOnly(); }

const char *rungName(int rung) {
    static const char *const names[] = {"binary64", "double-word", "exact"};
    return rung >= 0 && rung <= 2 ? names[rung] : "none";
}

int roundedRoots(const Vector3F &origin, const Vector3F &direction, bool normalize, const Vector3F &center,
                 float radius, float roots[2], int &rung) {
    const double P[3] = {origin.x, origin.y, origin.z}, C[3] = {center.x, center.y, center.z};
    const double D[3] = {direction.x, direction.y, direction.z};
    const double r = radius;
    // The unit direction in double, as the reference's Ray normalizes it.
    double unit[3] = {D[0], D[1], D[2]};
    if (normalize) normalizedDouble(D, unit);
    double guess[2] = {NAN, NAN};
    double t[2], lo[2], bound[2];
    int n = exactOnly() ? -1 : binary64Roots(P, unit, C, r, t, bound);
    if (n >= 0) {
        rung = RUNG_BINARY64;
        bool settled = true;
        for (int i = 0; i < n && settled; ++i) settled = settle(t[i], 0.0, bound[i], roots[i]);
        if (settled) return n;
        guess[0] = t[0];
        guess[1] = t[1];
    }
    n = exactOnly() ? -1 : refinedRoots(P, D, C, r, normalize, t, lo, bound);
    if (n >= 0) {
        rung = RUNG_DOUBLE_WORD;
        bool settled = true;
        for (int i = 0; i < n && settled; ++i) settled = settle(t[i], lo[i], bound[i], roots[i]);
        if (settled) return n;
        guess[0] = t[0] + lo[0];
        guess[1] = t[1] + lo[1];
    }
    if (std::isnan(guess[0])) {   // no rung found roots: start from the vertex, in double
        Scaled problem(P, unit, C, r);
        double tau[2], slope[2], first[2];
        int k = problem.e - problem.s;
        if (problem.roots(tau, slope, first) == 2) {
            guess[0] = std::ldexp(tau[0], -k);
            guess[1] = std::ldexp(tau[1], -k);
        } else {
            guess[0] = guess[1] = std::ldexp(-problem.b / (2 * problem.a), -k);
        }
    }
    rung = RUNG_EXACT;
    return exactRoots(P, D, C, r, normalize, guess, roots);
}

float roundedPlaneT(const Vector3F &origin, const Vector3F &direction, bool normalize, const Vector3F &normal,
                    float distance) {
    const double P[3] = {origin.x, origin.y, origin.z}, D[3] = {direction.x, direction.y, direction.z};
    const double N[3] = {normal.x, normal.y, normal.z}, d = distance;
    double t = NAN, bound;
    float out;
    if (!exactOnly() && planeBinary64(P, D, N, d, normalize, t, bound) && settle(t, 0.0, bound, out)) return out;
    PlaneExact q(P, D, N, d, normalize);
    int sM = q.M.sign();
    if (sM == 0) return NAN;                       // parallel: no hit (decision 8)
    int sign = -sM * q.n.sign();                   // t* = -n/M, sqrt(a) > 0
    if (sign < 0) return -INFINITY;
    if (sign == 0) return 0.0f;
    return roundPositive([&](double m) { return q.compare(m); }, t);
}

Vector3F roundedPointAt(const Vector3F &origin, const Vector3F &direction, bool normalize, float t) {
    const double P[3] = {origin.x, origin.y, origin.z}, D[3] = {direction.x, direction.y, direction.z};
    const double tt = t + 0.0f;
    // The fast rung: the reference's Ray(P, D, normalize).point_at(t) in double.
    double u[3] = {D[0], D[1], D[2]}, X[3];
    if (normalize) normalizedDouble(D, u);
    float out[3];
    bool settled = !exactOnly();
    for (int i = 0; i < 3 && settled; ++i) {
        X[i] = P[i] + u[i] * tt;
        double bound = normalize ? 5 * U * std::fabs(u[i] * tt) + 2 * U * std::fabs(X[i]) : 2 * U * std::fabs(X[i]);
        settled = settleValue(X[i], bound, out[i]);
    }
    if (!settled) {   // exactly: P_i + t D_i, or sign(m - X_i) = sign((m - P_i) sqrt(a) - t D_i)
        Expansion a;
        for (int j = 0; j < 3; ++j) a = a + Expansion(D[j]) * D[j];
        for (int i = 0; i < 3; ++i) {
            Expansion tD = Expansion(D[i]) * tt, value = Expansion(P[i]) + tD, minus = -tD;
            double guess = P[i] + u[i] * tt;
            if (normalize)
                out[i] = roundSigned([&](double m) { return signWithRoot(difference(m, P[i]), minus, a); }, guess);
            else
                out[i] = roundSigned([&](double m) { return (Expansion(m) - value).sign(); }, guess);
        }
    }
    return Vector3F(out[0], out[1], out[2]);
}

Vector3F roundedUnit(const Vector3F &X, const Vector3F &C) {
    // The fast rung: chapter 5's normal_at in double, (X - C) rounded once, normalized.
    const double x[3] = {X.x, X.y, X.z}, c[3] = {C.x, C.y, C.z};
    const double w[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    double n[3];
    normalizedDouble(w, n);
    float out[3];
    bool settled = !exactOnly();
    for (int i = 0; i < 3 && settled; ++i) settled = settleValue(n[i], 6 * U * std::fabs(n[i]), out[i]);
    if (!settled) {   // exactly: sign(m - w_i/sqrt(S)) = sign(m sqrt(S) - w_i), S = w.w
        Expansion exact[3], S;
        for (int i = 0; i < 3; ++i) {
            exact[i] = difference(x[i], c[i]);
            S = S + exact[i] * exact[i];
        }
        for (int i = 0; i < 3; ++i) {
            Expansion minus = -exact[i];
            out[i] = roundSigned([&](double m) { return signWithRoot(Expansion(m), minus, S); }, n[i]);
        }
    }
    return Vector3F(out[0], out[1], out[2]);
}

Vector3F roundedHitNormal(const Vector3F &origin, const Vector3F &direction, bool normalize,
                          const Vector3F &center, float radius, int which) {
    const double P[3] = {origin.x, origin.y, origin.z}, C[3] = {center.x, center.y, center.z};
    const double D[3] = {direction.x, direction.y, direction.z}, r = radius;
    double unit[3] = {D[0], D[1], D[2]}, n[3] = {NAN, NAN, NAN};
    if (normalize) normalizedDouble(D, unit);
    // The fast rung: the sphere's binary64 rung, (f + D tau)/r in its scaled units.
    Scaled problem(P, unit, C, r);
    float out[3];
    bool settled = false;
    double tau[2], slope[2], first[2];
    if (!exactOnly() && problem.decided() && problem.roots(tau, slope, first) == 2) {
        settled = true;
        for (int i = 0; i < 3 && settled; ++i) {
            double w = problem.f[i] + problem.D[i] * tau[which];
            n[i] = w / problem.r;
            double error = 2 * U * std::fabs(problem.f[i]) + 5 * U * std::fabs(problem.D[i] * tau[which])
                           + (1 + 0x1p-40) * std::fabs(problem.D[i]) * first[which];
            settled = settleValue(n[i], (error + 2 * U * std::fabs(w)) / problem.r + 2 * U * std::fabs(n[i]), out[i]);
        }
    }
    if (!settled) {   // exactly: sign(m - n_i) = sign(m r - f_i - D_i t*), t* for D as given
        Exact q(P, D, C, r, false);
        Which kind = kindOf(q, which);
        for (int i = 0; i < 3; ++i) {
            Expansion f = difference(P[i], C[i]), v(D[i]);
            int sD = v.sign();
            out[i] = roundSigned([&](double m) {
                Expansion u = Expansion(m) * r - f;          // m r - f_i = D_i (u/D_i)
                return sD == 0 ? u.sign() : sD * compareToRootRational(q, kind, u, v);
            }, n[i]);
        }
    }
    return Vector3F(out[0], out[1], out[2]);
}

int compareHits(const Vector3F &origin, const Vector3F &direction, const ExactHit &A, const ExactHit &B) {
    const double P[3] = {origin.x, origin.y, origin.z}, D[3] = {direction.x, direction.y, direction.z};
    auto vec = [](const Vector3F &v, double out[3]) {
        out[0] = v.x;
        out[1] = v.y;
        out[2] = v.z;
    };
    double va[3], vb[3];
    vec(A.v, va);
    vec(B.v, vb);
    if (!A.sphere && !B.sphere) {   // -nA/MA + nB/MB = (nB MA - nA MB) / (MA MB)
        PlaneExact a(P, D, va, A.s, false), b(P, D, vb, B.s, false);
        return a.M.sign() * b.M.sign() * (b.n * a.M - a.n * b.M).sign();
    }
    if (A.sphere != B.sphere) {     // the plane's t = -n/M against the sphere's root
        const ExactHit &S = A.sphere ? A : B, &L = A.sphere ? B : A;
        const double *c = A.sphere ? va : vb, *normal = A.sphere ? vb : va;
        Exact q(P, D, c, S.s, false);
        PlaneExact plane(P, D, normal, L.s, false);
        int planeMinusSphere = compareToRootRational(q, kindOf(q, S.which), -plane.n, plane.M);
        return A.sphere ? -planeMinusSphere : planeMinusSphere;
    }
    // Two spheres, one a: g_B(t_A) = g_B(t_A) - g_A(t_A) = 2 beta t_A + gamma says
    // whether t_A lies between B's roots, and the side of B's vertex which one.
    Exact qa(P, D, va, A.s, false), qb(P, D, vb, B.s, false);
    Which wa = kindOf(qa, A.which), wb = kindOf(qb, B.which);
    Expansion beta = qb.b - qa.b, gamma = qb.c - qa.c;
    int s = beta.sign() == 0 ? gamma.sign()
                             : beta.sign() * -compareToRootRational(qa, wa, -gamma, beta * 2.0);
    // sign(t_A - vertex_B) = sign(a t_A + b_B) = sign(beta + sigma sqrt(delta_A))
    int side = wa == TANGENT ? beta.sign()
                             : signWithRoot(Expansion(wa == NEAR ? -1.0 : 1.0), beta, qa.b * qa.b - qa.a * qa.c);
    if (s < 0) return wb == NEAR ? 1 : -1;      // t_A strictly between B's roots
    if (s > 0) return side;                     // outside them: left or right of both
    if (wb == TANGENT) return side;             // t_A is one of B's roots: which one
    return wb == NEAR ? (side < 0 ? 0 : 1) : (side > 0 ? 0 : -1);
}

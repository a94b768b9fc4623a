"""Disagreements whose cause is known, the bugs the oracles found, and the oracles' own.

EXPLAINED maps a case id to the reason an oracle disagrees with it that is
not a fault of the vector (each entry must say what was checked).
REGRESSIONS lists cases where an oracle exposed a bug in the generator, a
vector or the reference: {"id": ..., "finding": ...}; the vectors' owner
keeps such cases in a regression family.
ORACLE_DEFECTS maps the cause an adapter records for an `oracle_defect`
verdict — a rule on the inputs, never a list of ids — to what the defect is
and how the rule decides it; a defect cause without an entry here is
reported as an unexplained disagreement.
"""
from ..oracles.mitsuba_oracle import ZERO_OVER_ZERO

EXPLAINED = {}

REGRESSIONS = []

ORACLE_DEFECTS = {
    ZERO_OVER_ZERO:
        "Mitsuba 3.9.1 (every variant) loses a double root: Sphere::ray_intersect_preliminary_impl "
        "(src/shapes/sphere.cpp) moves the origin to the foot of the perpendicular from the "
        "centre, and where that point is on the sphere in Mitsuba's own arithmetic, B = C = 0; "
        "math::solve_quadratic (include/mitsuba/core/math.h) then has discrim = 0, temp = 0 and "
        "its Vieta root x1p = c / temp = 0/0 = NaN, which dr::minimum and dr::maximum pass to "
        "near_t and far_t, so the NaN-aware out_bounds test reports a miss for the tangent hit "
        "at plane_t >= 0.  Decided from the inputs by MitsubaOracle.zero_over_zero, which "
        "repeats Mitsuba's steps in the variant's precision; tests/test_mitsuba_defect.py "
        "checks the rule against the wheel.  "
        "spec/10, 'Where Mitsuba's answer is its own defect', has the details.",
}

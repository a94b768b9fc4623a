"""Batch evaluators: the reference's equations over numpy arrays of rays.

The plain-Python reference (reference/) evaluates one ray at a time and is
the specification; these functions evaluate the same operations, in the same
order, over arrays — the lab's formulas and the stable ones, at binary32 or
binary64 — for the benchmark (the rest of bench/) and for calibrating tolerances.  At
binary64 they return the reference's bits (tests/test_batch.py checks it).
"""
from .plane import intersection as plane_intersection
from .sphere import NO_HIT, intersections_naive, intersections_stable
from .vector import hypot3, normalize

__all__ = ["NO_HIT", "hypot3", "intersections_naive", "intersections_stable",
           "normalize", "plane_intersection"]

"""The oracles' rounding constants, and the error a ray picks up on its way into an oracle."""

import numpy as np

from ..precision import BINARY32, BINARY64

U32 = BINARY32.u           # binary32 unit roundoff (conformance/precision.py)
U64 = BINARY64.u           # binary64 unit roundoff
FLUSH32 = BINARY32.tiny    # Mitsuba and Embree run with flush-to-zero: below the smallest normal, 0
EMBREE_LARGE = 1.844e18    # Embree drops primitives with coordinates beyond this
"""Embree 3 API, rtcCommitScene(3): "Embree silently ignores primitives during
spatial acceleration structure construction that would cause numerical
issues, e.g. primitives containing NaNs, INFs, or values greater than
1.844E18f"."""
BUDGET_SAFETY = 2.0
"""Safety factor on every oracle's error budget (not the vectors' tolerance
constant K): each budget is a first-order sum of worst-case rounding bounds
(spec/10); the factor covers the second-order terms and
the few operations whose exact count inside the library is not visible.
The report's "worst multiple" shows how much of it was used."""


def to_f32(values):
    """The float32 numbers a float32 API receives (round to nearest)."""
    with np.errstate(over="ignore"):
        return np.asarray(values, dtype=np.float64).astype(np.float32)


def rounding_error32(values):
    """|fl32(x) - x| per component (inf where fl32 overflows)."""
    x = np.asarray(values, dtype=np.float64)
    y = to_f32(x).astype(np.float64)
    err = np.abs(y - x)
    return np.where(np.isfinite(y), err, np.inf)


def sideways(e, d):
    """How far a per-component displacement bound e moves a point off the
    line of unit direction d, and along it: (sum e_i sqrt(1-d_i^2), sum e_i |d_i|)."""
    e = np.asarray(e, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        lat = e * np.sqrt(np.maximum(0.0, 1.0 - d * d))
        along = e * np.abs(d)
    # an infinite bound times a zero factor is still no bound at all
    lat, along = (np.where(np.isnan(v), np.inf, v) for v in (lat, along))
    return float(np.sum(lat)), float(np.sum(along))


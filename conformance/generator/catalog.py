"""What the headers say: the tolerance model and every flag's meaning."""
from ..precision import PRECISIONS
from .tolerance import K

FLAGS = {
    "binary64-range": "an input is not a binary32 number (on purpose: the family needs "
                      "binary64 range or resolution); the case has no binary32 results",
    "near-tangent": "the ray is within the tolerance of tangency: inputs perturbed by K u "
                    "may give 0, 1 or 2 intersections; every count is acceptable, with t in "
                    "an interval widened by the perturbed discriminant",
    "close-roots": "the two roots are within each other's tolerance: an implementation may "
                   "compute them equal, which is one intersection (decision 1), or distinct",
    "root-near-zero": "a root is within its tolerance of t = 0: whether it counts "
                      "(t >= 0) may flip under a perturbation of the inputs by K u",
    "binary32-overflow": "a t is within its tolerance of the largest binary32 number: a "
                         "binary32 implementation may find it, or (decision 10) report no hit",
    "t-overflow": "a t is within its tolerance of the largest finite number of the precision",
    "parallel-undecided": "D.N is within its rounding error of 0: the ray may be reported "
                          "parallel (no hit) or hitting at any t beyond the bound given",
    "near-tie": "two objects' t intervals overlap: either may be reported as the closest hit",
    "exact-tie": "two objects have exactly the same t: the first added wins (decision 6)",
}

TOLERANCE_MODEL = {
    "formula": "accept |t_hat - t*| <= K * u * kappa + ulp(t*) for each t, where kappa = "
               "sum_i |dt/dx_i| |x_i| is the componentwise condition number of the root t* "
               "of g(t; x) = 0, dt/dx_i = -(dg/dx_i)/(dg/dt), over every input x_i",
    "K": K,
    "u": {p.name: p.u for p in PRECISIONS},
    "ulp": "one unit in the last place of t* at the precision graded (2^-149 or 2^-1074 at 0)",
    "intervals": "the bounds of each [lo, hi] are rounded outward to binary64; null means "
                 "unbounded; a valid root's interval is clipped to [0, largest finite]",
    "outcomes": "results.<precision>[0] is the valid outcome; later ones are acceptable, "
                "each with the flags that say why",
    "reference": "spec/09-conformance.md, 'Tolerances'",
}


def header(families, cases):
    """The header fields: tolerance model, the families in this file, the flags used."""
    used = sorted({f for c in cases for f in c["flags"]} - set(families))
    return {"tolerance_model": TOLERANCE_MODEL,
            "families": {name: fam.description for name, fam in families.items()},
            "flags": {**{name: f"family: {fam.description}" for name, fam in families.items()},
                      **{f: FLAGS[f] for f in used}}}

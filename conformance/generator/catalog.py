"""What the headers say: the tolerance model, and the meaning of every family and flag used."""
from ..flags import FLAGS
from ..precision import PRECISIONS
from .tolerance import K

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
    # The committed headers carry this text byte for byte; the section moves to
    # spec/13-exact-values-and-tolerances.md, and the next change of the vectors
    # (issue 10) says so here.
    "reference": "spec/09-conformance.md, 'Tolerances'",
}


def header(families, cases):
    """The header fields: tolerance model, the families in this file, the flags used."""
    used = sorted({f for c in cases for f in c["flags"]} - set(families))
    return {"tolerance_model": TOLERANCE_MODEL,
            "families": {name: fam.description for name, fam in families.items()},
            "flags": {**{name: f"family: {fam.description}" for name, fam in families.items()},
                      **{f: FLAGS[f].description for f in used}}}

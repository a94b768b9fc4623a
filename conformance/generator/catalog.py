"""What the headers say: the tolerance model, and the meaning of every family and flag used."""
from ..flags import FAMILIES, FLAGS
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
                "each with the flags that say why; a valid outcome flagged exact has none",
    "normals": "per coordinate: the exact unit normal rounded once, +- (K * u * kappa_i + "
               "ulp), kappa_i = sum_j |delta_ij - n_i n_j| (|X_j| + |C_j|) / |X - C| + |n_i|; "
               "at a scene hit, the hull over the outcome's t interval",
    # spec/09's section states the model and cites chapter 13 for its derivation.
    "reference": "spec/09-conformance.md, 'Tolerances'",
}


def flag_record(flag):
    """A flag as the headers write it, Wycheproof-style: what it means, what it does
    to grading, and where the spec explains it."""
    return {"description": flag.description, "effect": flag.effect, "section": str(flag.section)}


def header(families, cases):
    """The header fields: tolerance model, the families in this file, the flags used.

    Each family is a flag of its own cases too, with no effect on grading."""
    used = sorted({f for c in cases for f in c["flags"]} - set(families))
    family_flag = {"effect": "none: it names the case's family", "section": str(FAMILIES)}
    return {"tolerance_model": TOLERANCE_MODEL,
            "families": {name: fam.description for name, fam in families.items()},
            "flags": {**{name: {"description": f"family: {fam.description}", **family_flag}
                         for name, fam in families.items()},
                      **{f: flag_record(FLAGS[f]) for f in used}}}

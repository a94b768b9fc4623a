"""The outcomes a grader accepts, per precision: the valid one, then the acceptable ones.

A case's *valid* outcome is its exact result with an interval around each t.
Where an input perturbation of the tolerance's size can change the outcome
itself — a root crossing t = 0, the count at tangency, a t crossing the
largest finite number of the precision — every other result a correct
implementation may return is listed as `acceptable`, with the flags saying
why (Wycheproof's `acceptable`).
"""
from itertools import product

IN, OUT, EITHER = "in", "out", "either"


def clip(interval, precision):
    lo, hi = interval
    return [max(lo, 0.0), min(hi, precision.max)]


def status(interval, precision):
    """Whether a root in `interval` is certainly valid, certainly not, or may be either."""
    lo, hi = interval
    if lo >= 0 and hi <= precision.max:
        return IN
    if hi < 0 or lo > precision.max:
        return OUT
    return EITHER


def flip_flag(interval, precision):
    lo, hi = interval
    if lo < 0 <= hi:
        return "root-near-zero"
    return "binary32-overflow" if precision.name == "binary32" else "t-overflow"


def root_outcomes(exact, configurations, precision, merged=False, zero_certain=False):
    """The outcomes list from real-root configurations.

    `exact` is [(valid, interval)] for the exact roots, `valid` meaning
    t* >= 0 and t* within the precision's range; `merged` says that the two
    valid roots round to the same number at this precision, which is one
    intersection (decision 1).  `configurations` is a list of
    (flags, [interval, ...]) — every arrangement of real roots that inputs
    within the tolerance may have, the exact one included, each interval in
    the order of its root (increasing t); an outcome lists them in that order.

    Two valid roots whose intervals overlap may be computed equal, and then
    are one intersection, or distinct: both counts are listed (`close-roots`).

    `zero_certain` says that the exact root t = 0 is computed as exactly 0 by
    every implementation (exactness.zero_root_certain_*): the one interval of a
    configuration around 0 is then a root that counts, not a `root-near-zero`.
    """
    valid_roots = [clip(iv, precision) for ok, iv in exact if ok]
    if merged and len(valid_roots) == 2:
        configurations = [((), [iv for ok, iv in exact])] + configurations
        valid_roots = [_hull(valid_roots)]
    valid = {"result": "valid", "count": len(valid_roots), "t": valid_roots}
    seen = {_key(valid): None}
    outcomes = [valid]
    for flags, roots in configurations:
        around_zero = [iv for iv in roots if iv[0] < 0 <= iv[1]]
        settled = around_zero[0] if zero_certain and len(around_zero) == 1 else None
        choices, undecided = [], []
        for iv in roots:
            s = IN if iv is settled else status(iv, precision)
            choices.append([True] if s == IN else [False] if s == OUT else [True, False])
            if s == EITHER:
                undecided.append(iv)
        for pick in product(*choices):
            # in the configuration's order, the roots' own (t1 <= t2): not sorted by the
            # lower ends, which two roots on either side of a binade have the other way
            # round (the larger root's ulp, and so its interval, is the wider)
            kept = [clip(iv, precision) for iv, keep in zip(roots, pick) if keep]
            why = set(flags)
            why.update(flip_flag(iv, precision) for iv in undecided)
            variants = [(kept, why)]
            if len(kept) == 2 and kept[0][1] >= kept[1][0]:
                variants += [([_hull(kept)], why | {"close-roots"}), (kept, why | {"close-roots"})]
            for roots_kept, reasons in variants:
                _add(outcomes, seen, roots_kept, reasons)
    return outcomes


def _add(outcomes, seen, kept, why):
    outcome = {"result": "acceptable", "count": len(kept), "t": kept}
    key = _key(outcome)
    if key in seen:
        if seen[key] is not None and why:
            seen[key]["flags"] = sorted(set(seen[key]["flags"]) | why)
        return
    if not why:
        return
    outcome["flags"] = sorted(why)
    seen[key] = outcome
    outcomes.append(outcome)


def _hull(intervals):
    return [min(iv[0] for iv in intervals), max(iv[1] for iv in intervals)]


def _key(outcome):
    return (outcome["count"], tuple(tuple(iv) for iv in outcome["t"]))


def exact_only(outcomes):
    """The valid outcome alone, flagged `exact`: every intermediate is exact at the
    precision (exactness.py), so a correct implementation has one answer."""
    return [{**outcomes[0], "flags": ["exact"]}]

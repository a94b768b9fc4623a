"""Answer lines near a right one, so that a grader meets each outcome on its edges and just
past them: what the batch and bulk grading tests feed both graders."""
import math


def variants(line, outcomes, numbers=(math.nan, -1.0), malformed=0):
    """Answer lines about `line` (a right answer): itself, `error`, -1 one to `malformed`
    times (some answer of every form, or a malformed one), and each of its words replaced —
    a count or index one off; a number by its neighbours, each of `numbers`, and the ends of
    the outcomes' intervals nearest it with the numbers on either side of them."""
    case_id, *words = line.split()
    ends = sorted({e for o in outcomes for e in interval_ends(o)})
    out = [words, ["error"], *(["-1"] * k for k in range(1, malformed + 1))]
    for i, word in enumerate(words):
        if word == "error":
            continue
        if word.lstrip("-").isdigit():
            swaps = [str(int(word) - 1), str(int(word) + 1)]
        else:
            v = float(word)
            swaps = [repr(x) for x in (math.nextafter(v, -math.inf), math.nextafter(v, math.inf),
                                       *numbers)]
            # the ends nearest the word, below and above: the edges of its intervals
            near = [e for e in (max((e for e in ends if e <= v), default=None),
                                min((e for e in ends if e >= v), default=None)) if e is not None]
            swaps += [repr(x) for e in near for x in (e, math.nextafter(e, -math.inf),
                                                      math.nextafter(e, math.inf))]
        out += [words[:i] + [w] + words[i + 1:] for w in swaps]
    return [f"{case_id} {' '.join(w)}" for w in out]


def interval_ends(outcome):
    """Every finite end of an outcome's intervals (its t's, point's and normal's)."""
    for key in ("t", "point", "normal"):
        value = outcome.get(key) or []
        intervals = value if value and isinstance(value[0], list) else [value] if value else []
        yield from (e for iv in intervals for e in iv if e is not None)

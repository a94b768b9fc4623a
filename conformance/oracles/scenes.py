"""Scenes: which object an oracle may report first, under its own error.

Each object contributes the first-hit outcomes it may produce (outcomes.py,
in first-hit form, centred on the geometry); an object can be the one
reported if it may be hit at some t that no object sure to be hit beats for
certain.  The expected outcome is the vector's (index, t), its interval the
error the oracle allows for that object.
"""
import math
from dataclasses import dataclass

from . import outcomes


@dataclass
class ObjectOutcomes:
    exact: tuple            # exact first-hit label: () or (label,)
    outs: dict              # label tuple -> intervals (first-hit form)
    centre: dict            # label -> where the geometry puts that t
    causes: list
    verdict: dict = None    # label -> the interval that decides which hit is first


@dataclass
class ScenePrediction:
    expected: tuple         # (index, interval) or (-1, None)
    expected_t: float
    alternatives: list      # [(index, interval)], (-1, None) for a miss
    causes: list

    @property
    def ambiguous(self):
        return bool(self.alternatives)


def sphere_object(g, budget):
    reasons = set()
    exact, outs, _, iv_v = outcomes.sphere_alternatives(g, budget, True, reasons)
    centre = {("near",): g.t_mid - g.h, ("far",): g.t_mid + g.h, ("merged",): g.t_mid}
    verdict = {k: (iv_v[k[0]],) for k in outs if k}
    causes = sorted(reasons) + list(budget.causes) if len(outs) > 1 else list(budget.causes)
    return ObjectOutcomes(exact, outs, centre, causes, verdict)


def plane_object(g, budget):
    exact, outs, _, iv_v = outcomes.plane_alternatives(g, budget)
    return ObjectOutcomes(exact, outs, {("hit",): g.t}, list(budget.causes),
                          {k: (iv_v,) for k in outs if k})


def _beaten_for_sure(interval, others):
    """True if some object in `others` is sure to be hit before `interval`
    starts, at the precision that decides which hit the oracle reports first."""
    for obj in others:
        if () in obj.outs:
            continue
        if all(iv[0][1] < interval[0] for iv in obj.verdict.values()):
            return True
    return False


def scene_prediction(objects, expected_index, expected_t):
    possible = []
    for k, obj in enumerate(objects):
        others = objects[:k] + objects[k + 1:]
        for labels, iv in obj.outs.items():
            if labels and not _beaten_for_sure(obj.verdict[labels][0], others):
                possible.append((k, labels, iv[0]))
    miss_possible = all(() in obj.outs for obj in objects)
    if expected_index >= 0:
        obj = objects[expected_index]
        label = obj.exact if obj.exact else min(
            (lab for lab in obj.outs if lab), default=None,
            key=lambda lab: abs(obj.centre.get(lab, math.inf) - expected_t))
        iv = obj.outs.get(label, ((expected_t, expected_t),))[0] if label else (expected_t, expected_t)
        centre = obj.centre.get(label, expected_t) if label else expected_t
        if not math.isfinite(centre):
            centre = expected_t
        expected = (expected_index, outcomes.recentre(iv, centre, expected_t))
        expected_key = (expected_index, label)
    else:
        expected, expected_key = (-1, None), (-1, ())
    # as for one object: alternatives exist only if the oracle's error
    # leaves more than one outcome possible
    alternatives = []
    if len(possible) + miss_possible > 1:
        alternatives = [(k, iv) for k, labels, iv in possible if (k, labels) != expected_key]
        if miss_possible and expected_key != (-1, ()):
            alternatives.append((-1, None))
    causes = []
    if alternatives:
        indices = {k for k, _ in alternatives}
        if -1 in indices:
            causes.append("the oracle may miss every object")
        if indices - {-1, expected_index}:
            causes.append("another object's hit is within the oracle's error of the first")
        if expected_index in indices:
            causes.append("the first object's own outcome is ambiguous")
        for k in sorted(indices - {-1}):
            causes += objects[k].causes
    return ScenePrediction(expected, expected_t, alternatives, sorted(set(causes)))


def scene_verdict(prediction, index, t):
    """(verdict, error multiple) for an observed (index, t); index -1 = miss."""
    def match(outcome):
        k, iv = outcome
        return k == index and (k == -1 or iv[0] <= t <= iv[1])

    multiple = None
    k, iv = prediction.expected
    if k >= 0 and k == index:
        multiple = outcomes.error_multiple((t,), (prediction.expected_t,), (iv,))
    if match(prediction.expected):
        return (outcomes.AMBIGUOUS if prediction.ambiguous else outcomes.AGREED), multiple
    if any(match(o) for o in prediction.alternatives):
        return outcomes.AMBIGUOUS, multiple
    return outcomes.DISAGREED, multiple

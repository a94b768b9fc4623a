"""Scene cases: the closest hit over a few objects, with the tie rule.

The exact winner is found by comparing the objects' exact first roots
(exact.compare on the raw-direction t, which orders them as the unit one
does); a later object replaces the best only when strictly closer
(decision 6).  At each precision every object contributes the first-hit
intervals and misses its own outcomes allow (sphere_case, plane_case); an
object is an acceptable winner if each other object can miss or can be hit
no closer (`near-tie`).  An object that repeats an earlier one's geometry
exactly computes the same t, so the tie rule, not rounding, decides: it is
never an acceptable winner.
"""
from .exact import compare
from .plane_cases import plane_case
from .planes import solve_plane
from .precision import PRECISIONS, is_binary32
from .sphere_cases import sphere_case
from .spheres import solve_sphere


def _object_parts(P, D, normalize, obj):
    """(exact first root Value or None, sub-case dict) for one object."""
    if "sphere" in obj:
        s = obj["sphere"]
        sol = solve_sphere(P, D, s["center"], s["radius"], normalize)
        valid = sol.valid
        first = valid[0].raw if valid else None
        sub = sphere_case("scene", "", P, D, normalize, s["center"], s["radius"])
    else:
        p = obj["plane"]
        sol = solve_plane(P, D, p["normal"], p["distance"], normalize)
        first = sol.raw if sol.valid else None
        sub = plane_case("scene", "", P, D, normalize, p["normal"], p["distance"])
    return first, sub


def _geometry(obj):
    kind = "sphere" if "sphere" in obj else "plane"
    return kind, repr(obj[kind])


def scene_case(family, comment, P, D, normalize, objects, lights, flags=()):
    P, D = tuple(map(float, P)), tuple(map(float, D))
    parts = [_object_parts(P, D, normalize, obj) for obj in objects]
    winner, tied = -1, False
    for i, (first, _) in enumerate(parts):
        if first is None:
            continue
        if winner < 0 or compare(first, parts[winner][0]) < 0:
            winner = i
    if winner >= 0:
        tied = any(j != winner and f is not None and compare(f, parts[winner][0]) == 0
                   for j, (f, _) in enumerate(parts))
    if winner >= 0:
        sub = parts[winner][1]["expected"]
        expected = {"index": winner, "t": sub["t"][0], "point": sub["points"][0],
                    "normal": sub["normals"][0], "color": list(map(float, objects[winner]["color"]))}
    else:
        expected = {"index": -1}
    repeats = {i for i in range(len(objects))
               if any(_geometry(objects[j]) == _geometry(objects[i]) for j in range(i))}
    results = {}
    narrow = (all("binary32" in sub["results"] for _, sub in parts)
              and all(is_binary32(float(x)) for x in _numbers(objects, lights)))
    for precision in PRECISIONS:
        if precision.name == "binary32" and not narrow:
            continue
        results[precision.name] = _outcomes([sub["results"][precision.name] for _, sub in parts],
                                            winner, repeats)
    case_flags = [family, *flags] + ([] if narrow else ["binary64-range"])
    if tied:
        case_flags.append("exact-tie")
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    return {
        "family": family, "flags": case_flags, "comment": comment,
        "input": {"ray": {"origin": list(P), "direction": list(D), "normalize": normalize},
                  "scene": {"objects": objects, "lights": lights}},
        "expected": expected,
        "results": results,
    }


def _numbers(objects, lights):
    for obj in objects:
        kind = obj["sphere"] if "sphere" in obj else obj["plane"]
        for value in kind.values():
            yield from value if isinstance(value, list) else (value,)
        yield from obj["color"]
    for light in lights:
        yield from light["position"]
        yield from light["color"]


def _options(outcomes):
    """[(hit interval or None for a miss, flags, from the valid outcome)] of one object."""
    return [(o["t"][0] if o["count"] else None, tuple(o.get("flags", ())), o["result"] == "valid")
            for o in outcomes]


def _outcomes(per_object, winner, repeats):
    options = [_options(outs) for outs in per_object]
    if winner >= 0:
        valid_iv = next(iv for iv, _, v in options[winner] if v)
        valid = {"result": "valid", "index": winner, "t": valid_iv}
    else:
        valid = {"result": "valid", "index": -1}
    outcomes, seen = [valid], {(valid["index"], tuple(valid.get("t", ())))}
    for i, opts in enumerate(options):
        if i in repeats:
            continue
        for iv, flags, _ in opts:
            if iv is None:
                continue
            why = set(flags)
            feasible = True
            for j, other in enumerate(options):
                if j == i:
                    continue
                allow = [(o_iv, o_flags) for o_iv, o_flags, _ in other
                         if o_iv is None or (o_iv[1] > iv[0] if j < i else o_iv[1] >= iv[0])]
                if not allow:
                    feasible = False
                    break
                if not any(o_iv is None and not o_flags for o_iv, o_flags in allow):
                    # j must be judged a miss by a flagged outcome, or hit no closer.
                    misses = [o_flags for o_iv, o_flags in allow if o_iv is None]
                    why |= set(misses[0]) if misses else {"near-tie"}
            key = (i, tuple(iv))
            if feasible and key not in seen and why:
                seen.add(key)
                outcomes.append({"result": "acceptable", "index": i, "t": iv, "flags": sorted(why)})
    if winner >= 0 and all(any(iv is None for iv, _, _ in opts) for opts in options):
        why = set()
        for opts in options:
            miss = [flags for iv, flags, _ in opts if iv is None]
            if miss and miss[0]:
                why |= set(miss[0])
        if why:
            outcomes.append({"result": "acceptable", "index": -1, "flags": sorted(why)})
    return outcomes

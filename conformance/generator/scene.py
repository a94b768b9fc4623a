"""The scene: Scene.closest_hit(Ray(P, D, normalize)) over a few objects — families, cases.

Each scene is shot with rays from one origin along a grid of directions.
Colors and lights do not change which object is hit; they are carried so
that the expected color at the hit can be checked.  They are binary32
numbers like every other input.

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
from ..precision import PRECISIONS, is_binary32
from .exact import compare
from .family import BulkDraw, Choice, Draw, Spec, f32, ray_tree, registrar, scale, v32
from .normal_at import hit_normal_intervals
from .outcomes import exact_only
from .tolerance import direction_used
from .plane import plane_case, solve_plane
from .sphere import sphere_case
from .sphere_exact import solve_sphere

FAMILIES = {}
family = registrar(FAMILIES, "scene")


# ---- the families ----------------------------------------------------------

GRID = [x / 7 for x in range(-7, 8)]        # 15 x 15 directions


def sphere(C, r, color):
    return {"sphere": {"center": list(map(float, C)), "radius": float(r)},
            "color": list(v32(color))}


def plane(N, d, color):
    return {"plane": {"normal": list(map(float, N)), "distance": float(d)},
            "color": list(v32(color))}


def light(X, color):
    return {"position": list(v32(X)), "color": list(v32(color))}


def case(comment, P, D, objects, lights, normalize=True):
    return Spec(comment, {"P": P, "D": D, "normalize": normalize, "objects": objects,
                          "lights": lights})


def _grid(name, P, objects, lights, forward, right, up, spread):
    """A view (name, P, objects, lights, forward, right, up, spread) shot on the grid."""
    for i, gx in enumerate(GRID):
        for j, gy in enumerate(GRID):
            yield _aimed(f"{name}, grid direction ({i}, {j})", P, objects, lights, forward, right,
                         up, spread, gx, gy, (i + j) % 4 != 0)


def _aimed(comment, P, objects, lights, forward, right, up, spread, gx, gy, normalize):
    return case(comment, P, aim(f32, forward, right, up, spread, gx, gy), objects, lights,
                normalize)


def aim(rounded, forward, right, up, spread, gx, gy):
    """The direction forward + spread (gx right + gy up), each coordinate `rounded`."""
    return tuple(rounded(forward[k] + spread * (gx * right[k] + gy * up[k])) for k in range(3))


def draw_view(rand, view):
    """A ray of `view` (_grid's) in a random direction across its grid's square: the draw
    of a scene family, whose committed schedule shoots each view of the draw's Choice on
    the grid."""
    name, P, objects, lights, forward, right, up, spread = view
    gx, gy = rand.uniform(-1, 1), rand.uniform(-1, 1)
    return _aimed(f"{name}, direction ({gx:.6f}, {gy:.6f}) of the grid's square", P, objects,
                  lights, forward, right, up, spread, gx, gy, rand.random() < 0.75)


ROOM = [plane((0.0, 1.0, 0.0), 1.0, (0.8, 0.8, 0.8)),           # floor y = -1
        plane((0.0, 0.0, 1.0), 20.0, (0.2, 0.3, 0.9)),          # back wall z = -20
        plane((1.0, 0.0, 0.0), 10.0, (0.9, 0.2, 0.2)),          # left wall x = -10
        sphere((0.0, 0.0, -8.0), 1.0, (1.0, 0.0, 0.0)),
        sphere((2.5, 0.5, -10.0), 1.5, (0.0, 1.0, 0.0)),
        sphere((-3.0, -0.25, -6.0), 0.75, (0.0, 0.0, 1.0))]
LIGHTS = [light((-5.0, 10.0, 5.0), (1.0, 1.0, 1.0)), light((5.0, 3.0, 0.0), (0.3, 0.3, 2.5))]


def on_the_grid(draw):
    """A scene family's committed schedule: each view of its draw's Choice on the grid."""
    views, = draw.ranges
    for view in views:
        yield from _grid(*view)


def room_views():
    return [("room", (0.0, 1.0, 2.0), ROOM, LIGHTS, (0.0, -0.1, -1.0),
             (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.6)]


def bulk_view(view):
    """The bulk draw of a scene family of one view (_grid's): words 0 and 1 the grid
    coordinates gx, gy, 2 normalize (75%), as draw_view draws them."""
    name, P, objects, lights, forward, right, up, spread = view

    def bulk(bits):
        gx, gy = bits.uniform(0, -1, 1), bits.uniform(1, -1, 1)
        D = aim(bits.binary32, forward, right, up, spread, gx, gy)
        return case(f"{name}, a direction across the grid's square, bulk draw", P, D, objects,
                    lights, bits.below(2, 0.75))
    return bulk


@family("room", "three spheres in front of a floor and two walls, two point lights, "
        "rays from (0, 1, 2) on a 15 x 15 grid",
        Draw(draw_view, Choice(tuple(room_views()))),
        fresh="the committed room, a ray in a random direction across its grid's square",
        bulk=BulkDraw("from the case's Philox bits: the committed room, a ray at grid "
                      "coordinates gx, gy uniform on a 2^-23 grid of [-1, 1) across its grid's "
                      "square; normalize 75%", bulk_view(room_views()[0])))
def room(_, draw):
    yield from on_the_grid(draw)


@family("sphere-on-plane", "a unit sphere resting on the floor y = -1; rays from "
        "below through the contact point hit both at the same t (the first added wins)")
def sphere_on_plane():
    objects = [plane((0.0, 1.0, 0.0), 1.0, (0.5, 0.5, 0.5)),
               sphere((0.0, 0.0, -5.0), 1.0, (1.0, 0.5, 0.0))]
    flipped = objects[::-1]
    contact = (0.0, -1.0, -5.0)
    # Rays through the contact point from below: rational directions, exact ties.
    for D in ((0.0, 1.0, 0.0), (3.0, 4.0, 0.0), (0.0, 4.0, 3.0), (1.0, 2.0, 2.0), (-2.0, 1.0, 2.0)):
        for s in (1.0, 0.5, 3.0):
            P = tuple(contact[k] - s * D[k] for k in range(3))
            for normalize in (True, False):
                yield case(f"from below through the contact point along {D}", P, D, objects,
                           LIGHTS[:1], normalize)
                yield case(f"the same, sphere added first", P, D, flipped, LIGHTS[:1], normalize)
    yield from _grid("sphere on the floor from above", (0.0, 2.0, 0.0), objects, LIGHTS[:1],
                     (0.0, -0.6, -1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.3)


def coincident_views():
    r = 2.0
    views = []
    for name, third in (("coincident spheres", f32(r * (1 + 2.0 ** -23))),
                        ("coincident spheres, the third smaller", f32(r * (1 - 2.0 ** -24)))):
        objects = [sphere((0.0, 0.0, -6.0), r, (1.0, 0.0, 0.0)),
                   sphere((0.0, 0.0, -6.0), r, (0.0, 1.0, 0.0)),
                   sphere((0.0, 0.0, -6.0), third, (0.0, 0.0, 1.0))]
        views.append((name, (0.0, 0.0, 0.0), objects, LIGHTS[:1],
                      (0.0, 0.0, -1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.45))
    return views


@family("coincident-spheres", "two identical spheres (the first added wins every "
        "tie) and a third larger, then smaller, by one binary32 ulp of its radius; with the "
        "smaller third, the identical pair is hit first, so only the tie rule decides",
        Draw(draw_view, Choice(tuple(coincident_views()))),
        fresh="the committed coincident spheres, a ray in a random direction across the grid")
def coincident_spheres(_, draw):
    yield from on_the_grid(draw)


def far_room_views():
    O = (1e4, -2e4, 3e4)

    def moved(obj):
        if "sphere" in obj:
            s = obj["sphere"]
            return sphere(v32(s["center"][k] + O[k] for k in range(3)), s["radius"], obj["color"])
        p = obj["plane"]
        N = p["normal"]
        return plane(N, f32(p["distance"] - sum(N[k] * O[k] for k in range(3))), obj["color"])

    objects = [moved(o) for o in ROOM]
    P = v32((O[0], O[1] + 1.0, O[2] + 2.0))
    return [("far room", P, objects, LIGHTS, (0.0, -0.1, -1.0), (1.0, 0.0, 0.0),
             (0.0, 1.0, 0.0), 0.6)]


@family("far-room", "the room moved 1e4 from the world origin (camera too): the same "
        "picture, with the precision of coordinates near 1e4",
        Draw(draw_view, Choice(tuple(far_room_views()))),
        fresh="the committed far room, a ray in a random direction across its grid's square")
def far_room(_, draw):
    yield from on_the_grid(draw)


def nested_views():
    objects = [sphere((0.0, 0.0, -10.0), 4.0, (0.3, 0.3, 0.3)),
               sphere((1.0, 0.0, -10.0), 1.0, (1.0, 1.0, 0.0))]
    return [("nested, from outside", (0.0, 0.0, 0.0), objects, LIGHTS[:1],
             (0.0, 0.0, -1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.45),
            ("nested, from inside the large sphere", (-2.0, 0.0, -10.0), objects,
             LIGHTS[:1], (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 1.0)]


@family("nested-spheres", "a small sphere inside a large one, seen from outside and "
        "from inside the large one",
        Draw(draw_view, Choice(tuple(nested_views()))),
        fresh="the committed nested spheres, from outside or inside, a random direction")
def nested_spheres(_, draw):
    yield from on_the_grid(draw)


@family("exact-ties", "axis rays at scenes whose every t is exact at both precisions: "
        "equal t (one plane written twice, three copies of a sphere, a sphere on a plane "
        "at the contact point) won by the object added first (decision 6); a miss (t < 0 "
        "or parallel) never taken into the minimum; the origin on an object hit at t = 0")
def exact_ties():
    red, green, blue = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    floor, floor2 = plane((0.0, 1.0, 0.0), 1.0, red), plane((0.0, 2.0, 0.0), 2.0, green)
    ball = sphere((0.0, 2.0, 0.0), 1.0, blue)                # its bottom at y = 1
    balls = [sphere((0.0, -4.0, 0.0), 2.0, c) for c in (red, green, blue)]
    resting = sphere((0.0, 0.0, 0.0), 1.0, blue)            # resting on the floor y = -1
    behind = plane((0.0, 1.0, 0.0), -8.0, green)            # y = 8, behind a downward ray
    wall = plane((1.0, 0.0, 0.0), 4.0, red)                 # x = -4, parallel to y rays
    scenes = (("one floor written twice", [floor, floor2, ball], (0.0, -8.0, 0.0), (0.0, 1.0, 0.0)),
              ("one floor written twice, the other first", [floor2, floor, ball], (0.0, -8.0, 0.0),
               (0.0, 1.0, 0.0)),
              ("the floor from above, both copies", [floor2, floor], (0.0, 4.0, 0.0),
               (0.0, -1.0, 0.0)),
              ("three copies of one sphere", balls, (0.0, 4.0, 0.0), (0.0, -1.0, 0.0)),
              ("a sphere on the floor, through the contact point", [floor, resting],
               (0.0, -5.0, 0.0), (0.0, 1.0, 0.0)),
              ("the same, sphere added first", [resting, floor], (0.0, -5.0, 0.0), (0.0, 1.0, 0.0)),
              ("a plane behind and a parallel wall before the hit", [behind, wall, ball],
               (0.0, 6.0, 0.0), (0.0, -1.0, 0.0)),
              ("every object missed", [behind, wall], (0.0, 6.0, 0.0), (0.0, -1.0, 0.0)),
              ("the origin on the floor: t = 0 first", [ball, floor], (0.0, -1.0, 0.0),
               (0.0, 1.0, 0.0)),
              ("the origin on the sphere's bottom, the floor behind", [floor, ball],
               (0.0, 1.0, 0.0), (0.0, 1.0, 0.0)))
    for comment, objects, P, D in scenes:
        for normalize, length in ((True, 1.0), (False, 1.0), (False, 4.0)):
            yield case(f"{comment}, |D| = {length:g}, normalize={normalize}", P, scale(D, length),
                       objects, LIGHTS[:1], normalize)


@family("range-binary64", "the room scaled by 2^-1000 ... 2^1000 (binary64-range): "
        "every sphere's f.f and r^2 and every plane's P.N leave binary64's range unless "
        "scaled; rays from the scaled camera on a 5 x 5 grid")
def range_binary64():
    for k in (-1000, -600, 600, 1000):
        s = 2.0 ** k

        def scaled(obj):
            if "sphere" in obj:
                o = obj["sphere"]
                return sphere(scale(o["center"], s), o["radius"] * s, obj["color"])
            return plane(obj["plane"]["normal"], obj["plane"]["distance"] * s, obj["color"])

        objects = [scaled(o) for o in ROOM]
        for i, gx in enumerate(GRID[::3] + GRID[-1:]):
            for j, gy in enumerate(GRID[::3] + GRID[-1:]):
                D = (0.6 * gx, -0.1 + 0.6 * gy, -1.0)
                yield case(f"the room scaled by 2^{k}, grid direction ({i}, {j})",
                           scale((0.0, 1.0, 2.0), s), D, objects, LIGHTS, (i + j) % 2 == 0)


# ---- the case --------------------------------------------------------------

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
    Du = direction_used(D, normalize)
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
        per_object = [sub["results"][precision.name] for _, sub in parts]
        outcomes = _outcomes(per_object, winner, repeats)
        _add_normals(outcomes, objects, P, Du, precision,
                     expected.get("normal") if winner >= 0 else None)
        # Every object's t exact: the comparisons are exact too, one right answer.
        exact = all("exact" in outs[0].get("flags", ()) for outs in per_object)
        results[precision.name] = exact_only(outcomes) if exact else outcomes
    case_flags = [family, *flags] + ([] if narrow else ["binary64-range"])
    if tied:
        case_flags.append("exact-tie")
    case_flags += sorted({f for outs in results.values() for o in outs for f in o.get("flags", ())}
                         - set(case_flags))
    return {
        "family": family, "flags": case_flags, "comment": comment,
        "input": input_tree({"P": P, "D": D, "normalize": normalize, "objects": objects,
                             "lights": lights}),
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
    """[(hit interval or None for a miss, flags, from the valid outcome)] of one object.
    `exact` is not a reason: an object's exact outcome is its one outcome, as certain as an
    unflagged one, and whether the scene is exact is decided for the scene (scene_case);
    passed on, it marked acceptable outcomes exact (spec/09 allows it on the valid one only)."""
    return [(o["t"][0] if o["count"] else None,
             tuple(f for f in o.get("flags", ()) if f != "exact"), o["result"] == "valid")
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


def _add_normals(outcomes, objects, P, Du, precision, exact):
    """Each hit outcome's "normal": per-coordinate intervals of its object's unit normal
    at a hit within its t interval (normal_at.hit_normal_intervals); the valid one is
    centered on the exact normal at the exact hit."""
    for k, outcome in enumerate(outcomes):
        if outcome["index"] >= 0:
            outcome["normal"] = hit_normal_intervals(objects[outcome["index"]], P, Du,
                                                     outcome["t"], exact if k == 0 else None,
                                                     precision)


def input_tree(inputs):
    """The case's input tree of a Spec's inputs (numbers; or arrays, a bulk draw's)."""
    return {"ray": ray_tree(inputs), "scene": {"objects": inputs["objects"],
                                               "lights": inputs["lights"]}}


def build(family, spec):
    """The case of one Spec of a scene family."""
    i = spec.inputs
    return scene_case(family, spec.comment, i["P"], i["D"], i["normalize"], i["objects"], i["lights"],
                      spec.flags)

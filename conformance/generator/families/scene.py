"""The scene families: Scene.closest_hit(Ray(P, D, normalize)) over a few objects.

Each scene is shot with rays from one origin along a grid of directions.
Colors and lights do not change which object is hit; they are carried so
that the expected color at the hit can be checked.  They are binary32
numbers like every other input.
"""
from . import Spec, f32, family, v32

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
    for i, gx in enumerate(GRID):
        for j, gy in enumerate(GRID):
            D = v32(forward[k] + spread * (gx * right[k] + gy * up[k]) for k in range(3))
            yield case(f"{name}, grid direction ({i}, {j})", P, D, objects, lights, (i + j) % 4 != 0)


ROOM = [plane((0.0, 1.0, 0.0), 1.0, (0.8, 0.8, 0.8)),           # floor y = -1
        plane((0.0, 0.0, 1.0), 20.0, (0.2, 0.3, 0.9)),          # back wall z = -20
        plane((1.0, 0.0, 0.0), 10.0, (0.9, 0.2, 0.2)),          # left wall x = -10
        sphere((0.0, 0.0, -8.0), 1.0, (1.0, 0.0, 0.0)),
        sphere((2.5, 0.5, -10.0), 1.5, (0.0, 1.0, 0.0)),
        sphere((-3.0, -0.25, -6.0), 0.75, (0.0, 0.0, 1.0))]
LIGHTS = [light((-5.0, 10.0, 5.0), (1.0, 1.0, 1.0)), light((5.0, 3.0, 0.0), (0.3, 0.3, 2.5))]


@family("scene", "room", "three spheres in front of a floor and two walls, two point lights, "
        "rays from (0, 1, 2) on a 15 x 15 grid")
def room():
    yield from _grid("room", (0.0, 1.0, 2.0), ROOM, LIGHTS, (0.0, -0.1, -1.0),
                     (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.6)


@family("scene", "sphere-on-plane", "a unit sphere resting on the floor y = -1; rays from "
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


@family("scene", "coincident-spheres", "two identical spheres (the first added wins every "
        "tie) and a third larger, then smaller, by one binary32 ulp of its radius; with the "
        "smaller third, the identical pair is hit first, so only the tie rule decides")
def coincident_spheres():
    r = 2.0
    for name, third in (("coincident spheres", f32(r * (1 + 2.0 ** -23))),
                        ("coincident spheres, the third smaller", f32(r * (1 - 2.0 ** -24)))):
        objects = [sphere((0.0, 0.0, -6.0), r, (1.0, 0.0, 0.0)),
                   sphere((0.0, 0.0, -6.0), r, (0.0, 1.0, 0.0)),
                   sphere((0.0, 0.0, -6.0), third, (0.0, 0.0, 1.0))]
        yield from _grid(name, (0.0, 0.0, 0.0), objects, LIGHTS[:1],
                         (0.0, 0.0, -1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.45)


@family("scene", "far-room", "the room moved 1e4 from the world origin (camera too): the same "
        "picture, with the precision of coordinates near 1e4")
def far_room():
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
    yield from _grid("far room", P, objects, LIGHTS, (0.0, -0.1, -1.0), (1.0, 0.0, 0.0),
                     (0.0, 1.0, 0.0), 0.6)


@family("scene", "nested-spheres", "a small sphere inside a large one, seen from outside and "
        "from inside the large one")
def nested_spheres():
    objects = [sphere((0.0, 0.0, -10.0), 4.0, (0.3, 0.3, 0.3)),
               sphere((1.0, 0.0, -10.0), 1.0, (1.0, 1.0, 0.0))]
    yield from _grid("nested, from outside", (0.0, 0.0, 0.0), objects, LIGHTS[:1],
                     (0.0, 0.0, -1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.45)
    yield from _grid("nested, from inside the large sphere", (-2.0, 0.0, -10.0), objects,
                     LIGHTS[:1], (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 1.0)

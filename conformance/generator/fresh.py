"""Fresh cases: as many new cases of the random families as asked, each regenerable from its id.

The committed suite is one fixed draw of each family.  A fresh case is
another draw of a family that has a random draw (TestFloat's model: cases
without end, at chosen families), built exactly as the committed cases are
(the family module's `build`, the same exact values, tolerances, outcomes
and flags) and written by the same writer.  Its id says how it was drawn:

    OPERATION/FAMILY/sSEED-SERIAL        e.g. sphere/far-sphere/s42-17

and case SERIAL of FAMILY at SEED is drawn from its own generator,
random.Random("scenery/fresh/OPERATION/FAMILY/SEED/SERIAL"), so the id alone
regenerates the case — on any machine, in any order, alone or among
millions (spec/09, "Fresh cases").

FRESH is the table of the families that can be drawn fresh: for each, one
function (rand) -> one case's inputs (a family.Spec, or None to draw again
from the same stream), calling the family module's own draw_* code.  The
others are fixed lists (lab examples, exact constructions) and cannot.
Standard library only.
"""
import json
import random
import re
from dataclasses import dataclass

from ..operations import OPERATIONS
from ..suite import Case
from . import catalog, normal_at, plane, point_at, scene, sphere
from .build import families as committed_families
from .family import Family
from .flat import line
from .trees import decimal_tree
from .writer import flat_text, json_text


class FreshError(ValueError):
    """A family that cannot be drawn fresh, or an id that is no fresh id."""


@dataclass(frozen=True)
class Fresh:
    operation: str
    family: str
    draw: object            # rand -> family.Spec, or None: draw again from the same stream
    description: str        # what a fresh draw is (the generated header's family description)
    wide: bool = False      # every case has binary64 inputs: none applies at binary32

    @property
    def name(self):
        return f"{self.operation}/{self.family}"


def _k(rand, lo, hi):
    """An exponent drawn uniformly in [lo, hi], to two decimals (the comment shows it)."""
    return round(rand.uniform(lo, hi), 2)


def _either(rand, a, b):
    """lo..hi ranges a or b, with equal chance: an exponent in one of them."""
    return _k(rand, *(a if rand.random() < 0.5 else b))


def _coin(rand):
    return rand.random() < 0.5


def _plane_range32(rand):
    draw, (lo, hi) = rand.choice(((plane.draw_range32_overflow, (20, 30)),
                                  (plane.draw_range32_subnormal, (20, 23)),
                                  (plane.draw_range32_far, (25, 35))))
    return draw(rand, _k(rand, lo, hi))


def _magnitude(rand):
    if _coin(rand):
        return normal_at.draw_magnitude(rand, _either(rand, (-320, -200), (200, 307)), True)
    return normal_at.draw_magnitude(rand, _either(rand, (-44, -30), (20, 37)), False)


def _non_unit_plane(rand):
    if _coin(rand):
        return normal_at.draw_non_unit_plane(rand, _k(rand, -30, 30))
    return normal_at.draw_non_unit_plane64(rand, _k(rand, -300, 300))


FRESH = {f.name: f for f in [
    # -- the sphere (conformance/generator/sphere.py) --
    Fresh("sphere", "random", lambda rand: sphere.draw_random(rand, "random case"),
          "as the committed family: P, C uniform in [-10, 10]^3, r log-uniform in [0.1, 10], "
          "D aimed within 1.5 r of C (80%) or uniform, normalize 50/50"),
    Fresh("sphere", "far-sphere", lambda rand: sphere.draw_far_sphere(rand, _k(rand, 0, 15)),
          "a unit sphere 1e0 ... 1e15 from the world origin (exponent uniform) in a random "
          "direction, a ray from the origin across it"),
    Fresh("sphere", "far-from-origin",
          lambda rand: sphere.draw_far_from_origin(rand, _k(rand, 1, 15)),
          "ray origin and sphere near each other (distance < 25), both 1e1 ... 1e15 from the "
          "world origin (exponent uniform)"),
    Fresh("sphere", "tiny-radius", lambda rand: sphere.draw_tiny_radius(rand, _k(rand, 1, 40)),
          "a random scene scaled by 1e-1 ... 1e-40 (exponent uniform; binary32 subnormals at "
          "the end)"),
    Fresh("sphere", "huge-radius", lambda rand: sphere.draw_huge_radius(rand, _k(rand, 1, 38)),
          "a random scene scaled by 1e1/8 ... 1e38/8 (exponent uniform)"),
    Fresh("sphere", "grazing",
          lambda rand: sphere.draw_impact(rand, _k(rand, 1, 15), -1, _coin(rand)),
          "a random ray at impact parameter r (1 - 1e-k), k uniform in [1, 15] (binary64 "
          "inputs past k = 7)"),
    Fresh("sphere", "just-missing",
          lambda rand: sphere.draw_impact(rand, _k(rand, 1, 15), +1, _coin(rand)),
          "a random ray at impact parameter r (1 + 1e-k), k uniform in [1, 15] (binary64 "
          "inputs past k = 7)"),
    Fresh("sphere", "origin-inside",
          lambda rand: (sphere.draw_origin_inside if rand.random() < 0.75
                        else sphere.draw_origin_at_center)(rand, _coin(rand)),
          "the ray origin strictly inside a random sphere (75%) or at its center"),
    Fresh("sphere", "sphere-behind", lambda rand: sphere.draw_sphere_behind(rand, _coin(rand)),
          "a random sphere wholly behind the ray origin"),
    Fresh("sphere", "direction-scale", sphere.draw_direction_scale,
          "as the committed family's random part: a random sphere, normalize=False, |D| "
          "1e-40 ... 1e38"),
    Fresh("sphere", "range-binary64",
          lambda rand: sphere.draw_range_binary64(
              rand, _either(rand, (160, 307), (-310, -160)), _coin(rand)),
          "a random binary64 scene scaled by 1e160 ... 1e307 or 1e-310 ... 1e-160 (exponent "
          "uniform)", wide=True),
    # -- the plane (conformance/generator/plane.py) --
    Fresh("plane", "random", lambda rand: plane.draw_random(rand, "random case"),
          "as the committed family: unit-ish N, d in [-10, 10], P in [-10, 10]^3, D uniform, "
          "normalize 50/50"),
    Fresh("plane", "far-plane",
          lambda rand: plane.draw_far_plane(rand, _k(rand, 0, 38), _coin(rand)),
          "a random plane 1e0 ... 1e38 away (exponent uniform), an oblique ray"),
    Fresh("plane", "non-unit-normal",
          lambda rand: plane.draw_non_unit_normal(rand, _k(rand, -18, 18)),
          "N of length 1e-18 ... 1e18 (exponent uniform) with d = -3 |N|"),
    Fresh("plane", "origin-on-plane", plane.draw_origin_on_plane,
          "the ray origin exactly on one of the family's planes, a random direction"),
    Fresh("plane", "range-binary32", _plane_range32,
          "binary32 planes with D.N past binary32's range (|D|, |N| 1e20 ... 1e30), D.N a "
          "binary32 subnormal (|N| 1e-20 ... 1e-23), or P.N past the range (1e50 ... 1e70)"),
    Fresh("plane", "range-binary64",
          lambda rand: plane.draw_range_binary64(
              rand, _either(rand, (160, 300), (-300, -160)), _coin(rand)),
          "binary64 planes with |P|, |N| 1e160 ... 1e300 or 1e-300 ... 1e-160 (exponent "
          "uniform)", wide=True),
    # -- point_at (conformance/generator/point_at.py) --
    Fresh("point_at", "random", lambda rand: point_at.draw_random(rand, "random case"),
          "as the committed family: P in [-10, 10]^3, D uniform times 10^[-2, 2], t "
          "log-uniform in [1e-3, 1e3], normalize 50/50"),
    Fresh("point_at", "far", lambda rand: point_at.draw_far(rand, _k(rand, 5, 30), _coin(rand)),
          "origin 1e5 ... 1e30 from the world origin (exponent uniform), t from 1e-3 to there"),
    # -- normal_at (conformance/generator/normal_at.py) --
    Fresh("normal_at", "random",
          lambda rand: (normal_at.draw_random_sphere if _coin(rand)
                        else normal_at.draw_random_plane)(rand, "random case"),
          "as the committed family: a point on a random sphere or a random plane"),
    Fresh("normal_at", "off-surface",
          lambda rand: normal_at.draw_off_surface(rand, _k(rand, -6, 6)),
          "a point 1e-6 ... 1e6 radii (exponent uniform) from a random sphere's center"),
    Fresh("normal_at", "magnitude", _magnitude,
          "|X - C| about 1e-44 ... 1e-30 or 1e20 ... 1e37 (binary32), or 1e-320 ... 1e-200 or "
          "1e200 ... 1e307 (binary64-range)"),
    Fresh("normal_at", "non-unit-plane", _non_unit_plane,
          "plane normals of length 1e-30 ... 1e30 (binary32) or 1e-300 ... 1e300 "
          "(binary64-range), exponent uniform"),
    # -- the scene (conformance/generator/scene.py): the committed grids' views, any direction --
    Fresh("scene", "room", lambda rand: scene.draw_view(rand, scene.room_views()),
          "the committed room, a ray in a random direction across its grid's square"),
    Fresh("scene", "far-room", lambda rand: scene.draw_view(rand, scene.far_room_views()),
          "the committed far room, a ray in a random direction across its grid's square"),
    Fresh("scene", "nested-spheres", lambda rand: scene.draw_view(rand, scene.nested_views()),
          "the committed nested spheres, from outside or inside, a random direction"),
    Fresh("scene", "coincident-spheres",
          lambda rand: scene.draw_view(rand, scene.coincident_views()),
          "the committed coincident spheres, a ray in a random direction across the grid"),
]}
"""Every family that can be drawn fresh, by 'operation/family', in the order a soak mixes them."""

ID = re.compile(r"(?P<operation>[a-z_]+)/(?P<family>[a-z0-9-]+)/s(?P<seed>0|[1-9][0-9]*)"
                r"-(?P<serial>[1-9][0-9]*)")
"""A fresh id: operation/family/sSEED-SERIAL, seed and serial decimal without leading zeros
(serials from 1)."""


def fresh_id(name, seed, serial):
    """The id of case `serial` (1, 2, ...) of fresh family `name` at `seed`."""
    return f"{name}/s{seed}-{serial}"


def parse_id(text):
    """(Fresh, seed, serial) of a fresh id; None if `text` does not have a fresh id's form.

    FreshError if it has the form but names a family that cannot be drawn fresh."""
    match = ID.fullmatch(text)
    if not match:
        return None
    name = f"{match['operation']}/{match['family']}"
    if name not in FRESH:
        raise FreshError(f"{text}: {_not_drawable(name)}")
    return FRESH[name], int(match["seed"]), int(match["serial"])


def stream(name, seed, serial):
    """The generator case `serial` of family `name` at `seed` is drawn from (SHA-512 of the text)."""
    return random.Random(f"scenery/fresh/{name}/{seed}/{serial}")


def spec(fresh, seed, serial):
    """The inputs (family.Spec) of one fresh case.

    A draw the family rejects (None), or one past binary32's range where the family rounds
    to binary32 (the committed draws, being few, never came there), is drawn again from
    the same stream."""
    rand = stream(fresh.name, seed, serial)
    for _ in range(1000):
        try:
            drawn = fresh.draw(rand)
        except OverflowError:
            continue
        if drawn is not None:
            return drawn
    raise RuntimeError(f"{fresh.name}: no case drawn in 1000 tries")   # a broken draw


def case(fresh, seed, serial):
    """The case dict of one fresh case, id first, as the committed build makes one."""
    drawn = spec(fresh, seed, serial)
    made = OPERATIONS[fresh.operation].generator_module().build(fresh.family, drawn)
    return {"id": fresh_id(fresh.name, seed, serial), **made}


def case_object(fresh, seed, serial):
    """The suite.Case of one fresh case, equal to the one `suite.load` reads from a written
    file, with its flat line: the trees as the writer spells them (non-finite numbers by
    name, lists), the outcomes as JSON reads them back (without the hex mirrors, which
    grading does not read)."""
    made = case(fresh, seed, serial)
    document = {**made, "input": decimal_tree(made["input"]),
                "expected": decimal_tree(made["expected"]),
                "results": json.loads(json.dumps(made["results"], allow_nan=False))}
    loaded = Case.from_document(document, fresh.operation, catalog.TOLERANCE_MODEL)
    loaded.line = line(fresh.operation, made)
    return loaded


def regenerate(case_id):
    """The suite.Case of a fresh id (FreshError if it is none)."""
    parsed = parse_id(case_id)
    if parsed is None:
        raise FreshError(f"'{case_id}' is not a fresh id (OPERATION/FAMILY/sSEED-SERIAL, "
                         f"e.g. sphere/far-sphere/s42-17)")
    return case_object(*parsed)


def drawable(precision=None):
    """The fresh families, in table order; at binary32, without those that are binary64 only."""
    return [f for f in FRESH.values() if not (precision == "binary32" and f.wide)]


def select(names, precision=None):
    """The fresh families `names` ask for ('far-sphere' or 'sphere/far-sphere'; a bare name
    every family of that name), in table order; every drawable one if `names` is empty.

    FreshError, naming the families and listing the drawable ones, for a family that
    cannot be drawn fresh, or (at binary32) that draws binary64 cases only."""
    if not names:
        return drawable(precision)
    chosen, bad = set(), []
    for name in names:
        found = {f.name for f in FRESH.values() if name in (f.name, f.family)}
        if not found:
            bad.append(_not_drawable(name))
        chosen |= found
    if bad:
        raise FreshError("; ".join(bad))
    wide = sorted(n for n in chosen if FRESH[n].wide and precision == "binary32")
    if wide:
        raise FreshError(f"{', '.join(wide)} draws binary64 inputs only: no case applies at "
                         f"binary32")
    return [f for f in FRESH.values() if f.name in chosen]


def _not_drawable(name):
    committed = {f"{op}/{fam}" for op in OPERATIONS for fam in committed_families(op)}
    bare = {n.split("/", 1)[1] for n in committed}
    what = ("is a fixed list of cases, not a random draw, and cannot be drawn fresh"
            if name in committed or name in bare else "is no family")
    return f"'{name}' {what}; the families that can: {', '.join(FRESH)}"


def suite_texts(chosen, count, seed, progress=None):
    """{file name: text}: `count` fresh cases of each family in `chosen` at `seed`, in the
    committed suite's form — one file per operation (with no case where none was drawn)
    and cases.txt."""
    files, out = [], {}
    for operation in OPERATIONS.values():
        mine = [f for f in chosen if f.operation == operation.name]
        cases = []
        for fresh in mine:
            for serial in range(1, count + 1):
                cases.append(case(fresh, seed, serial))
                if progress:
                    progress(1)
        described = {f.family: Family(f.family, f.description, None) for f in mine}
        out[operation.file] = json_text(operation.name, catalog.header(described, cases), cases)
        files.append((operation.name, cases))
    out["cases.txt"] = flat_text(files)
    return out

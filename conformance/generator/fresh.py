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

A family with a bulk draw (family.BulkDraw) has bulk cases too, drawn from a
counter-based generator that numpy runs over millions of serials at once:

    OPERATION/FAMILY/pSEED-SERIAL        e.g. sphere/random/p42-17

is built from the Philox4x32-10 words of key SEED, counter SERIAL
(counter.py) by the same exact generator, so that id too regenerates its
case alone (spec/09, "Bulk cases").  BULK is their table.

FRESH is the table of the families that can be drawn fresh: those whose
record (family.Family, in the operation's generator module) has draws; its
FreshDraw draws one case's inputs (a family.Spec, or None to draw again from
the same stream) from the very draws and parameter ranges the committed
schedule uses.  The others are fixed lists (lab examples, exact
constructions) and cannot.  Standard library only.
"""
import json
import random
import re
from dataclasses import dataclass

from ..operations import OPERATIONS
from ..suite import Case
from . import catalog, counter
from .build import families as committed_families
from .family import Family
from .flat import line
from .trees import decimal_tree
from .writer import flat_text, json_text


class FreshError(ValueError):
    """A family that cannot be drawn fresh, or an id that is no fresh id."""


@dataclass(frozen=True)
class _Drawn:
    """A family with a draw of its own kind (`drawn`: the record's fresh or bulk draw)."""
    operation: str
    record: Family

    @property
    def family(self):
        return self.record.name

    @property
    def name(self):
        return f"{self.operation}/{self.record.name}"

    @property
    def description(self):
        """What a draw of this kind is (the generated header's family description)."""
        return self.drawn.description

    @property
    def wide(self):
        """Every case has binary64 inputs: none applies at binary32."""
        return self.drawn.wide


@dataclass(frozen=True)
class Fresh(_Drawn):
    """A family that can be drawn fresh: its operation and its record (family.Family),
    whose FreshDraw draws the case."""

    @property
    def drawn(self):
        return self.record.fresh

    def draw(self, rand):
        """One case's inputs (family.Spec), or None: draw again from the same stream."""
        return self.record.fresh(rand)

    def id(self, seed, serial):
        return fresh_id(self.name, seed, serial)

    def inputs(self, seed, serial):
        """The inputs (family.Spec) of case `serial` at `seed`."""
        return spec(self, seed, serial)


@dataclass(frozen=True)
class Bulk(_Drawn):
    """A family that has a bulk draw (family.BulkDraw): its cases OPERATION/FAMILY/pSEED-SERIAL
    are built from the Philox4x32-10 words of (seed, serial) (counter.py), so that numpy draws
    a million of them at once (conformance/bulk/draws.py) as this draws one."""

    @property
    def drawn(self):
        return self.record.bulk

    def id(self, seed, serial):
        return bulk_id(self.name, seed, serial)

    def inputs(self, seed, serial):
        """The inputs (family.Spec) of bulk case `serial` at `seed`: one pass, no retry."""
        return self.record.bulk(counter.Bits(seed, serial))


ORDER = ("sphere/random", "sphere/far-sphere", "sphere/far-from-origin", "sphere/tiny-radius",
         "sphere/huge-radius", "sphere/grazing", "sphere/just-missing", "sphere/origin-inside",
         "sphere/sphere-behind", "sphere/direction-scale", "sphere/range-binary64",
         "plane/random", "plane/far-plane", "plane/non-unit-normal", "plane/origin-on-plane",
         "plane/range-binary32", "plane/range-binary64",
         "point_at/random", "point_at/far",
         "normal_at/random", "normal_at/off-surface", "normal_at/magnitude",
         "normal_at/non-unit-plane",
         "scene/room", "scene/far-room", "scene/nested-spheres", "scene/coincident-spheres")
"""The order a soak mixes the fresh families in, and a fresh file lists them (their
help's and the ids' order since fresh cases began; tests/test_fresh.py checks that it
names every family with a draw, once)."""


def _fresh(name):
    operation, family = name.split("/")
    return Fresh(operation, committed_families(operation)[family])


FRESH = {name: _fresh(name) for name in ORDER}
"""Every family that can be drawn fresh, by 'operation/family', in the order a soak mixes them."""


def _bulk_only():
    """The families with a bulk draw and no committed cases: each generator module's
    BULK_ONLY ({name: Family}), where it has one."""
    for operation in OPERATIONS:
        for name, record in getattr(OPERATIONS[operation].generator_module(), "BULK_ONLY",
                                    {}).items():
            yield f"{operation}/{name}", Bulk(operation, record)


BULK = {**{name: Bulk(f.operation, f.record) for name, f in FRESH.items() if f.record.bulk},
        **dict(_bulk_only())}
"""Every family with a bulk draw (pSEED-SERIAL ids), by 'operation/family': FRESH's, in its
order, then those with bulk cases only (plane/beam)."""


ID = re.compile(r"(?P<operation>[a-z_]+)/(?P<family>[a-z0-9-]+)/(?P<stream>[sp])"
                r"(?P<seed>0|[1-9][0-9]*)-(?P<serial>[1-9][0-9]*)")
"""A fresh id, operation/family/sSEED-SERIAL, or a bulk one, operation/family/pSEED-SERIAL:
seed and serial decimal without leading zeros (serials from 1)."""


def fresh_id(name, seed, serial):
    """The id of case `serial` (1, 2, ...) of fresh family `name` at `seed`."""
    return f"{name}/s{seed}-{serial}"


def bulk_id(name, seed, serial):
    """The id of bulk case `serial` (1 ... 2^63 - 1) of family `name` at `seed` (0 ... 2^64 - 1)."""
    return f"{name}/p{seed}-{serial}"


def parse_id(text):
    """(Fresh or Bulk, seed, serial) of a fresh or bulk id; None if `text` has neither form.

    FreshError if it has the form but names a family that cannot be drawn so, or (a bulk id)
    a seed or serial past the Philox counter's range."""
    match = ID.fullmatch(text)
    if not match:
        return None
    name, seed, serial = f"{match['operation']}/{match['family']}", int(match["seed"]), \
        int(match["serial"])
    if match["stream"] == "s":
        if name not in FRESH:
            raise FreshError(f"{text}: {_not_drawable(name)}")
        return FRESH[name], seed, serial
    if name not in BULK:
        raise FreshError(f"{text}: '{name}' has no bulk draw (pSEED-SERIAL ids); the families "
                         f"that have: {', '.join(BULK)}")
    if seed >= counter.SEEDS or serial >= counter.SERIALS:
        raise FreshError(f"{text}: a bulk id's seed is 0 ... 2^64 - 1 and its serial 1 ... "
                         f"2^63 - 1")
    return BULK[name], seed, serial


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
    """The case dict of one fresh or bulk case (`fresh` a Fresh or a Bulk), id first, as the
    committed build makes one."""
    drawn = fresh.inputs(seed, serial)
    made = OPERATIONS[fresh.operation].generator_module().build(fresh.family, drawn)
    return {"id": fresh.id(seed, serial), **made}


def case_object(fresh, seed, serial):
    """The suite.Case of one fresh or bulk case, equal to the one `suite.load` reads from a written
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
    """The suite.Case of a fresh or bulk id (FreshError if it is none)."""
    parsed = parse_id(case_id)
    if parsed is None:
        raise FreshError(f"'{case_id}' is not a fresh id (OPERATION/FAMILY/sSEED-SERIAL, "
                         f"e.g. sphere/far-sphere/s42-17) nor a bulk one "
                         f"(OPERATION/FAMILY/pSEED-SERIAL, e.g. sphere/random/p42-17)")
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
    if name in BULK:
        return (f"'{name}' has bulk cases only (pSEED-SERIAL ids), no fresh draw; the families "
                f"that can be drawn fresh: {', '.join(FRESH)}")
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

"""Named families of cases: the Family record, and the helpers their inputs are drawn with.

A family is registered, in its operation's module (sphere_families.py, plane.py, ...),
by the decorator `family(name, description, *draws, fresh=...)` on its
schedule: a generator function yielding `Spec`s (inputs plus a comment and
any extra flags), the committed cases in order.  Registration order is
generation order, so the ids stay stable.

A family with a random draw declares it once, as `Draw`s: the function that
draws one case and the range of each of its parameters.  The committed
schedule calls those very draws at its chosen points (each in the draw's
ranges, and reaching both ends of each: tests/test_fresh.py checks it), and a fresh case
(fresh.py) is the same draw at a point drawn from the ranges.  So the draw,
its parameter ranges, the committed schedule and both descriptions live in
one record, `Family`, and neither the committed loops nor the fresh draws
restate a parameter.  A family without a draw is a fixed list (lab examples,
exact constructions) and cannot be drawn fresh.

A family may also have a bulk draw (`BulkDraw`): the same shapes built from a
case's Philox4x32-10 words (counter.py) with IEEE basic operations only (no
libm, no random.gauss), so that numpy draws millions of its cases at once
bit for bit as this generator draws one (conformance/bulk/draws.py).

Every family draws its random numbers from its own seeded generator
(`rng(operation/name)`), so adding or changing one family never moves
another's cases.  Inputs are rounded to binary32 unless the family needs
binary64 range.
"""
import math
import random
from dataclasses import dataclass

from ..precision import to_binary32


@dataclass
class Spec:
    comment: str
    inputs: dict
    flags: tuple = ()


# ---- the ranges of a draw's parameters ---------------------------------------
# Each draws one value for a fresh case (`sample`, consuming the stream in a fixed
# way: the fresh ids are stable) and says whether a committed value lies in it.

@dataclass(frozen=True)
class Exponent:
    """A decimal exponent k uniform in [lo, hi], to two decimals (the comment shows it)."""
    lo: int
    hi: int

    def sample(self, rand):
        return round(rand.uniform(self.lo, self.hi), 2)

    def __contains__(self, k):
        return self.lo <= k <= self.hi


@dataclass(frozen=True)
class Exponents:
    """An exponent in one of two ranges (lo, hi), with equal chance, then uniform in it."""
    first: tuple
    second: tuple

    def sample(self, rand):
        return Exponent(*(self.first if rand.random() < 0.5 else self.second)).sample(rand)

    def __contains__(self, k):
        return k in Exponent(*self.first) or k in Exponent(*self.second)


@dataclass(frozen=True)
class Coin:
    """True or False with equal chance (normalize, mostly)."""

    def sample(self, rand):
        return rand.random() < 0.5

    def __contains__(self, x):
        return x is True or x is False


@dataclass(frozen=True)
class Fixed:
    """One value, drawing nothing."""
    value: object

    def sample(self, rand):
        return self.value

    def __contains__(self, x):
        return x == self.value


@dataclass(frozen=True)
class Comment:
    """The case's comment: `text` for a fresh case; the committed ones are numbered
    ('text 17', or 'numbered 17' where they name more than the fresh comment does)."""
    text: str
    numbered: str = None

    def sample(self, rand):
        return self.text

    def __contains__(self, x):
        prefix = f"{self.numbered or self.text} "
        return x == self.text or x.startswith(prefix) and x[len(prefix):].isdigit()


@dataclass(frozen=True)
class Choice:
    """One of `values`, uniformly (random.choice); a committed schedule may take each in turn."""
    values: tuple

    def sample(self, rand):
        return rand.choice(self.values)

    def __contains__(self, x):
        return x in self.values

    def __iter__(self):
        return iter(self.values)


# ---- draws and families --------------------------------------------------------

class Draw:
    """One way of drawing a case: function(rand, *parameters) -> Spec, or None to draw
    again, with the range of each parameter, in order (a committed call may pass more,
    which a fresh draw leaves to their defaults)."""

    def __init__(self, function, *ranges):
        self.function, self.ranges = function, ranges

    def __repr__(self):
        return f"Draw({self.function.__name__}, {', '.join(map(repr, self.ranges))})"

    def __call__(self, rand, *parameters):
        """The case at the schedule's chosen parameters (the committed cases)."""
        return self.function(rand, *parameters)

    def fresh(self, rand):
        """The case at parameters drawn from the ranges, in order, then the draw itself."""
        return self.function(rand, *[r.sample(rand) for r in self.ranges])


@dataclass(frozen=True)
class FreshDraw:
    """How a fresh case of a family is drawn: one of the family's draws — the only one,
    draws[i] with chance shares[i] (one rand.random()), or uniformly (random.choice)
    without shares — at parameters drawn from its ranges."""
    description: str        # what a fresh draw is (the generated header's family description)
    draws: tuple
    shares: tuple = None
    wide: bool = False      # every case has binary64 inputs: none applies at binary32

    def __call__(self, rand):
        if len(self.draws) == 1:
            return self.draws[0].fresh(rand)
        if self.shares is None:
            return rand.choice(self.draws).fresh(rand)
        x, below = rand.random(), 0.0
        for chosen, share in zip(self.draws, self.shares):
            below += share
            if x < below:
                break
        return chosen.fresh(rand)


@dataclass(frozen=True)
class BulkDraw:
    """How a bulk case of a family is drawn (its id OPERATION/FAMILY/pSEED-SERIAL, fresh.py):
    `function(bits)` builds one case's inputs (a Spec) from the case's Philox words
    (counter.Bits) with IEEE basic operations only, so that the same function over arrays of
    cases (bulk/philox.ArrayBits) gives the same inputs bit for bit."""
    description: str        # what a bulk draw is (the generated header's and help's text)
    function: object        # (bits) -> Spec, every value a bits primitive's result
    wide: bool = False      # every case has binary64 inputs: none applies at binary32

    def __call__(self, bits):
        return self.function(bits)


@dataclass(frozen=True)
class Family:
    name: str
    description: str        # the committed header's family description
    build: object           # () -> iterable of Spec: the committed cases, in order
    fresh: FreshDraw = None  # how a fresh case is drawn; None: a fixed list, never drawn fresh
    schedule: object = None  # (rand, *fresh.draws) -> the committed Specs, for a family with draws
    bulk: BulkDraw = None    # how a bulk case is drawn from Philox bits; None: no bulk draw


def registrar(families, operation):
    """The decorator `family(name, description, *draws, fresh=None, shares=None, wide=False,
    bulk=None)` that registers a family of `operation` in `families` ({name: Family}).

    Without draws it registers a fixed list: the decorated function takes no argument.
    With draws, the function is the committed schedule, called as schedule(rand, *draws)
    with the family's own generator; `fresh` (the fresh draw's description), `shares`
    and `wide` make the family's FreshDraw of the same draws; `bulk` is its BulkDraw, if
    it has one."""
    def family(name, description, *draws, fresh=None, shares=None, wide=False, bulk=None):
        if bool(draws) != (fresh is not None):
            raise TypeError(f"family {name}: its draws and the fresh draw's description go "
                            f"together")
        if shares is not None and (len(shares) != len(draws) or sum(shares) != 1):
            raise TypeError(f"family {name}: one share per draw, summing to 1")

        def register(schedule):
            if not draws:
                families[name] = Family(name, description, schedule)
                return schedule

            def build():
                return schedule(rng(f"{operation}/{name}"), *draws)
            families[name] = Family(name, description, build,
                                    FreshDraw(fresh, draws, shares, wide), schedule, bulk)
            return schedule
        return register
    return family


def rng(name):
    """The family's own generator; str seeds hash with SHA-512, the same everywhere."""
    return random.Random(f"scenery/{name}")


def ray_tree(inputs):
    """The ray of a Spec's inputs (P, D, normalize) as the case's input tree holds it."""
    return {"origin": [*inputs["P"]], "direction": [*inputs["D"]], "normalize": inputs["normalize"]}


def f32(x):
    return to_binary32(float(x))


def v32(v):
    return tuple(f32(x) for x in v)


def unit(rand):
    """A uniformly random unit vector (binary64)."""
    while True:
        v = [rand.gauss(0.0, 1.0) for _ in range(3)]
        n = math.hypot(*v)
        if n > 1e-3:
            return tuple(x / n for x in v)


def perpendicular(u, rand):
    """A random unit vector perpendicular to the unit vector u."""
    while True:
        w = unit(rand)
        d = sum(a * b for a, b in zip(u, w))
        p = tuple(w[i] - d * u[i] for i in range(3))
        n = math.hypot(*p)
        if n > 1e-3:
            return tuple(x / n for x in p)


def add(a, b, s=1.0):
    return tuple(a[i] + s * b[i] for i in range(3))


def scale(a, s):
    return tuple(x * s for x in a)

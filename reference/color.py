# Tangled from spec/01-conventions.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Colors: red, green and blue channels, finite and non-negative."""
from .vector import triple


class Color(tuple):
    """An RGB triple; channels are floats >= 0 (no upper bound: lights can be bright)."""
    __slots__ = ()

    def __new__(cls, r, g, b):
        return tuple.__new__(cls, (r, g, b))

    r = property(lambda self: self[0])
    g = property(lambda self: self[1])
    b = property(lambda self: self[2])

    def __repr__(self):
        return f"Color({self[0]!r}, {self[1]!r}, {self[2]!r})"


def color(value, name):
    """`value` — three finite reals >= 0 — as a Color, or an error naming `name`."""
    channels = triple(value, name, part="channel")
    for i, c in enumerate(channels):
        if c < 0:
            raise ValueError(f"{name}[{i}] must be >= 0, got {c!r}")
    return Color(*channels)


GRAY = Color(0.5, 0.5, 0.5)
"""The default surface color (the lab: "something other than black")."""

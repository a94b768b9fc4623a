# Tangled from spec/06-point-light.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Point lights: a position and a color."""
from . import color as colors
from .vector import vector


class PointLight:
    """A light at `position` emitting `color` (channels >= 0, may exceed 1)."""
    __slots__ = ("_position", "_color")

    def __init__(self, position, color):
        self._position = vector(position, "position")
        self._color = colors.color(color, "color")

    @property
    def position(self):
        return self._position

    @property
    def color(self):
        return self._color

    def __repr__(self):
        return f"PointLight({self._position!r}, {self._color!r})"


# Tangled from spec/03-scene-objects.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""The abstract interface every object in a scene provides."""
from abc import ABC, abstractmethod

from .color import GRAY, color
from .ray import Ray
from .vector import vector


class SceneObject(ABC):
    """Something a ray can hit: a surface with a color."""

    def __init__(self, color=None):
        self.color = GRAY if color is None else color

    @property
    def color(self):
        return self._color

    @color.setter
    def color(self, value):
        self._color = color(value, "color")

    @abstractmethod
    def intersection(self, ray):
        """The lowest t >= 0 where `ray` meets the surface, or NO_HIT."""

    @abstractmethod
    def normal_at(self, point):
        """The outward unit normal of the surface through `point`."""

    def color_at(self, point):
        """The surface color at `point`: uniform, for now."""
        vector(point, "point")
        return self._color


def require_ray(ray):
    """`ray` itself, or a TypeError saying what was passed instead."""
    if not isinstance(ray, Ray):
        raise TypeError(f"ray must be a Ray, not {type(ray).__name__}")
    return ray

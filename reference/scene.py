# Tangled from spec/07-scene.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""Scenes: objects and lights, and the closest hit of a ray."""
from typing import NamedTuple

from .light import PointLight
from .scene_object import SceneObject, require_ray


class Hit(NamedTuple):
    """Where a ray first meets a scene."""
    t: float
    index: int          # the object's position in insertion order
    object: SceneObject


class Scene:
    """Scene objects and point lights, in insertion order."""

    def __init__(self):
        self._objects = []
        self._lights = []

    def add_object(self, obj):
        if not isinstance(obj, SceneObject):
            raise TypeError(f"obj must be a SceneObject, not {type(obj).__name__}")
        self._objects.append(obj)

    def add_light(self, light):
        if not isinstance(light, PointLight):
            raise TypeError(f"light must be a PointLight, not {type(light).__name__}")
        self._lights.append(light)

    @property
    def objects(self):
        return tuple(self._objects)

    @property
    def lights(self):
        return tuple(self._lights)

    def closest_hit(self, ray):
        """The Hit with the smallest t >= 0, the first-added object on ties; or None."""
        require_ray(ray)
        best = None
        for index, obj in enumerate(self._objects):
            t = obj.intersection(ray)
            if t >= 0 and (best is None or t < best.t):
                best = Hit(t, index, obj)
        return best

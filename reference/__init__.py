# Tangled from spec/07-scene.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""scenery's reference implementation: plain Python, tangled from spec/."""
from .color import Color
from .constants import NO_HIT
from .light import PointLight
from .plane import Plane
from .ray import Ray
from .scene import Hit, Scene
from .scene_object import SceneObject
from .sphere import Sphere
from .vector import Vec3

__all__ = ["NO_HIT", "Color", "Hit", "Plane", "PointLight", "Ray", "Scene",
           "SceneObject", "Sphere", "Vec3"]

# Tangled from spec/07-scene.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""The lab's worked example: python -m reference."""
from . import NO_HIT, Ray, Sphere

ray = Ray((0, 0, 0), (1, 0, 0))
sphere = Sphere((2, 0, 0), 1)
count, t1, t2 = sphere.intersections(ray)
print(f"ray {tuple(ray.origin)} + t {tuple(ray.direction)}, sphere center (2, 0, 0) radius 1")
print(f"  intersection():    t = {sphere.intersection(ray)}"
      f"  point {tuple(ray.point_at(sphere.intersection(ray)))}")
print(f"  intersections():   {count} hits, t1 = {t1}, t2 = {t2}"
      f"  points {tuple(ray.point_at(t1))} and {tuple(ray.point_at(t2))}")
print(f"  the lab's formulas: {sphere.intersections_naive(ray)}; NO_HIT = {NO_HIT}")

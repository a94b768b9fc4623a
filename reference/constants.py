# Tangled from spec/01-conventions.md by tools/tangle.py. Do not edit: edit the spec and run `make tangle`.
"""The one constant every intersection routine shares."""

NO_HIT = -1.0
"""Returned in place of t when a ray meets nothing.  Valid t are >= 0."""

"""Independent witnesses for the conformance vectors: trimesh and Mitsuba 3.

Each adapter builds a case's geometry in its library, casts the case's ray
with the library's own intersector, and reports what the library saw.  The
tolerance an oracle is held to is derived from *its* precision and, for
trimesh, from the geometry of the mesh stand-in (spec/10-cross-validation.md).
No adapter calls the reference implementation.

Modules: ``cases`` (vector files → plain inputs), ``geometry`` (the exact
facts about a ray and an object that the error bounds need), ``outcomes``
(the outcomes an oracle may report under its own error, and the verdict),
``mitsuba_oracle`` and ``trimesh_oracle`` (the adapters).
"""

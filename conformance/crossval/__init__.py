"""Cross-validation of the conformance vectors against trimesh and Mitsuba 3.

``python -m conformance.crossval`` (``make crossval``) runs every vector file
through every oracle (conformance/oracles) and writes report.md and
report.json here.
"""

"""Disagreements whose cause is known, and the bugs the oracles found.

EXPLAINED maps a case id to the reason an oracle disagrees with it that is
not a fault of the vector (each entry must say what was checked).
REGRESSIONS lists cases where an oracle exposed a bug in the generator, a
vector or the reference: {"id": ..., "finding": ...}; the vectors' owner
keeps such cases in a regression family.
"""

EXPLAINED = {}

REGRESSIONS = []

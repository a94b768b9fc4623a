"""The bulk checker: fresh cases as arrays, graded against array kernels (`scenery[bulk]`).

Needs numpy (the `bulk` extra); the rest of scenery stays standard library only.
kernels/ holds the batch evaluators: the reference's equations over arrays
(lab and stable formulas) and the rounds-once formulation of chapter 15, in
numpy and compiled with Dr.Jit; the bulk checker's expected values come from
the rounds-once ones.
"""

"""The bulk checker: fresh cases as arrays, graded against array kernels (`scenery[bulk]`).

Needs numpy (the `bulk` extra); the rest of scenery stays standard library only.
kernels/ holds the batch evaluators: the reference's equations over arrays
(lab and stable formulas) and the rounds-once formulation of chapter 15, in
numpy and compiled with Dr.Jit; the bulk checker's expected values come from
the rounds-once ones.

draw (api.py) draws a family's bulk cases as columns.Columns.
"""
try:
    import numpy    # only to say, before any module here needs it, what to install
except ModuleNotFoundError as exc:
    raise ModuleNotFoundError("scenery's bulk checker needs numpy: pip install 'scenery[bulk]' "
                              "(Dr.Jit optional)", name=exc.name) from exc

ENTRY_POINTS = {"draw": "api"}
"""The package's public functions, by the module that defines each: imported when first
used, so that importing the kernels alone does not import the generator."""


def __getattr__(name):
    if name in ENTRY_POINTS:
        from importlib import import_module
        return getattr(import_module(f".{ENTRY_POINTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

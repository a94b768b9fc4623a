"""The bulk checker: fresh cases as arrays, graded against array kernels (`scenery[bulk]`).

Needs numpy (the `bulk` extra); the rest of scenery stays standard library only.
kernels/ holds the batch evaluators: the reference's equations over arrays
(lab and stable formulas) and the rounds-once formulation of chapter 15, in
numpy and compiled with Dr.Jit; the bulk checker's expected values come from
the rounds-once ones.

draw (api.py) draws a family's bulk cases as columns.Columns; grade, fold and merge
(grade.py) grade answer arrays against them into the runner's Report, or a mergeable State.  The package imports
without numpy (the runner's `bulk` command and the .npy files need none); its entry
points say what to install where numpy is missing.
"""
INSTALL = "pip install 'scenery[bulk]'"
"""What to run where numpy is missing."""

ENTRY_POINTS = {"draw": "api", "grade": "grade", "fold": "grade", "merge": "grade"}
"""The package's public functions, by the module that defines each: imported when first
used, so that importing the kernels alone does not import the generator."""


def __getattr__(name):
    if name in ENTRY_POINTS:
        from importlib import import_module
        try:
            import numpy    # noqa: F401  (only to say, before a module here needs it, what to install)
        except ModuleNotFoundError as exc:
            raise ModuleNotFoundError(f"scenery's bulk checker needs numpy: {INSTALL} "
                                      f"(Dr.Jit optional)", name=exc.name) from exc
        return getattr(import_module(f".{ENTRY_POINTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

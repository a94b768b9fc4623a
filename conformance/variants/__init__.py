"""Variants of the reference, in three tables by what the suite must say of them.

* must fail — mutants.py, MUTANTS: implementers' mistakes, each one line of
  the reference changed; every one is caught at binary32 and at binary64
  (catching.json names the cases that catch it).
* must pass — formulations.py, FORMULATIONS: correct formulations, whole
  functions of the reference replaced, or another answer function
  altogether; each passes every case of its contract at both precisions,
  but for the known failures it records as findings (passing.json records
  its worst margin to the tolerance).
* fails exactly where predicted — predicted.py: the lab's C++ build, whose
  failures must be those spec/05's error analysis allows (make check-cpp).

`python -m conformance.variants` grades the first two tables (make variants).
"""
from .compiled import Change, Replacement, VariantError, build
from .formulations import FORMULATIONS, Contract, Formulation
from .mutants import MUTANTS, Mutant

__all__ = ["MUTANTS", "Mutant", "FORMULATIONS", "Formulation", "Contract", "Change", "Replacement",
           "VariantError", "build"]

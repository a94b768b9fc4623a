"""The conformance-vector generator: exact expected values, derived tolerances,
named families of hard cases, and the writers for the JSON and flat forms.

`python -m conformance.generator --help` says how to run it.
"""

from ..suite import FORMAT_VERSION

GENERATOR_VERSION = "2.1.0"
__all__ = ["FORMAT_VERSION", "GENERATOR_VERSION"]

"""The conformance-vector generator: exact expected values, derived tolerances,
named families of hard cases, and the writers for the JSON and flat forms.

`python -m conformance.generator --help` says how to run it.
"""

GENERATOR_VERSION = "1.1.0"
FORMAT_VERSION = 1

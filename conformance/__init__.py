"""scenery's conformance suite: exact vectors, their oracles, and the runner.

Installed, this package is `scenery` (pyproject.toml); in the repository it
is `conformance`.  Every import inside it is relative, so both names work.
"""

__version__ = "2.0.0"
"""The suite's version: the vectors and the protocol, a semantic version
(CHANGELOG.md).  The distribution carries the same number, so pinning
scenery==X pins suite X; the generator's own version is separate."""

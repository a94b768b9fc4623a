"""scenery's conformance suite: exact vectors, their oracles, and the runner.

Installed, this package is `scenery` (pyproject.toml); in the repository it
is `conformance`.  Every import inside it is relative, so both names work.
"""
import sys

# Every way in (the `scenery` command, the zipapp, python -m) imports this file
# first, so the one check lives here, before any import that an older Python
# would fail on, in syntax that any Python 3 parses: the user reads one line,
# not a traceback from deep inside.
if sys.version_info < (3, 10):
    sys.stderr.write("scenery needs Python 3.10 or later; this is %d.%d.%d\n" % tuple(sys.version_info[:3]))
    sys.exit(2)

__version__ = "2.0.0"
"""The suite's version: the vectors and the protocol, a semantic version
(CHANGELOG.md).  The distribution carries the same number, so pinning
scenery==X pins suite X; the generator's own version is separate."""

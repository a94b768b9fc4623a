"""Whether the committed vector files are all here, and what a test that needs them does if not.

In the repository the vectors are committed (conformance/vectors/): a missing file is a
defect, and every test that needs the vectors FAILS on it, so that a run with nothing to check
cannot pass.  A source distribution repackaged without the vectors may set the environment
variable SCENERY_NO_VECTORS=1: then those tests are skipped instead, each saying why.
"""
import os

import pytest

from conformance import suite
from conformance.operations import OPERATIONS

ALLOW_MISSING = "SCENERY_NO_VECTORS"
"""The environment variable that turns a missing vector file from a failure into a skip."""
FILES = ("cases.txt", *sorted({operation.file for operation in OPERATIONS.values()}))
"""The vector files the generator writes: the flat form and one JSON file per operation."""


def missing(directory=suite.DEFAULT_DIR):
    """The names in FILES that `directory` lacks."""
    return [name for name in FILES if not (directory / name).is_file()]


def require():
    """Nothing if every committed vector file is here; else fail the calling test (skip it
    under SCENERY_NO_VECTORS=1), naming the files."""
    absent = missing()
    if not absent:
        return
    where = f"{suite.DEFAULT_DIR} lacks {', '.join(absent)}"
    if os.environ.get(ALLOW_MISSING) == "1":
        pytest.skip(f"{where} ({ALLOW_MISSING}=1)")
    pytest.fail(f"{where}: the committed vectors are missing (restore them with "
                f"`git checkout conformance/vectors`, or regenerate them with "
                f"`python -m conformance.generator`; set {ALLOW_MISSING}=1 to skip the tests "
                f"that need them, as in a source distribution without the vectors)", pytrace=False)

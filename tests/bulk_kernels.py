"""Array kernels for the bulk soak's tests, imported by name ("bulk_kernels:far_root_off") on
the Dask workers, which get this directory on their path from the test process."""
import os
import signal
from pathlib import Path

import numpy as np

from bench.bulk_grade import stable

MARKER = "SCENERY_TEST_KILL_MARKER"
"""The environment variable naming the file whose absence makes `dies_once` kill its worker."""


def far_root_off(inputs):
    """The stable kernel with the far root 0.1 % off: failures to report."""
    answers = stable(inputs)
    two = answers["count"] == 2
    answers["value1"] = np.where(two, answers["value1"] * 1.001, answers["value1"])
    return answers


def dies_once(inputs):
    """`far_root_off`, but the first call anywhere (the marker file absent) kills its own
    worker process, as a machine lost mid-soak."""
    marker = Path(os.environ[MARKER])
    if not marker.exists():
        marker.write_text("killed once\n")
        os.kill(os.getpid(), signal.SIGKILL)
    return far_root_off(inputs)

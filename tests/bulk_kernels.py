"""Array kernels for the bulk soak's tests, imported by name ("bulk_kernels:stable") on the
Dask workers, which get this directory on their path from the test process."""
import os
import signal
from pathlib import Path

import numpy as np

from conformance.bulk.kernels import sphere, vector

MARKER = "SCENERY_TEST_KILL_MARKER"
"""The environment variable naming the file whose absence makes `dies_once` kill its worker."""


def stable(inputs):
    """The stable formulation (spec/05) at binary64 on the sphere's input columns."""
    P = np.stack([inputs[f"origin{i}"] for i in range(3)], axis=1)
    D = np.stack([inputs[f"direction{i}"] for i in range(3)], axis=1)
    C = np.stack([inputs[f"center{i}"] for i in range(3)], axis=1)
    unit = inputs["normalize"] == 1
    if unit.any():
        D[unit] = vector.normalize(D[unit])
    count, t1, t2 = sphere.intersections_stable(P, D, C, inputs["radius"])
    n = len(count)
    return {"kind": np.zeros(n, dtype=np.int64), "count": np.asarray(count, dtype=np.int64),
            "value0": np.asarray(t1, dtype=np.float64), "value1": np.asarray(t2, dtype=np.float64)}


def far_root_off(inputs):
    """`stable` with the far root 0.1 % off: failures to report."""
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

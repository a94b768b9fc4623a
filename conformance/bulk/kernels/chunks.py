"""Evaluating a kernel over cache-sized slices of the rays, on every core.

A numpy expression over a million rays makes each of its dozens of
temporaries a megabyte-sized array that lives in main memory; over slices
of 2^14 rays the temporaries stay in the core's cache, which doubles the
speed, and numpy releases the GIL inside its loops, so a pool of threads
runs the slices on all cores.  Slicing changes no result: every operation
is per ray.
"""
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

CHUNK = 1 << 14
THREADS = os.cpu_count() or 1
_pool = None


def _executor():
    global _pool
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=THREADS, thread_name_prefix="batch")
    return _pool


def evaluate(work, n, per_ray, shared, out_dtypes):
    """Concatenated results of work(*slices, *shared, offset) over slices of the rays.

    per_ray: arrays whose first axis is the ray (length n) or of length 1
    (broadcast, passed whole); shared: passed as they are; work returns a
    tuple of arrays of the slice's length, of `out_dtypes`.
    """
    outputs = tuple(np.empty(n, dtype) for dtype in out_dtypes)

    def run(lo):
        hi = min(lo + CHUNK, n)
        parts = [a[lo:hi] if a.ndim and a.shape[0] == n and n > 1 else a for a in per_ray]
        for out, part in zip(outputs, work(*parts, *shared, lo)):
            out[lo:hi] = part

    starts = range(0, n, CHUNK)
    if THREADS > 1 and n > CHUNK:
        for future in [_executor().submit(run, lo) for lo in starts]:
            future.result()          # re-raises a slice's error, first slice first
    else:
        for lo in starts:
            run(lo)
    return outputs

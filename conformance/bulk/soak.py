"""A soak beyond one machine: fresh cases drawn, answered and graded in shards on Dask.

    scenery bulk soak --family F --count N --seed S --kernel module:function [--first SERIAL]
                      [--draw module:function] [--precision P] [--scheduler ADDRESS]
                      [--workers W] [--shards K] [--max-ulps X] [--worst N] [--json FILE]
                      [--count-failures] [--quiet]

A shard is a range of serials [lo, hi] of one family at one seed: the worker that runs it
draws those cases (`draw`: by default bulk_draw, the bulk pSEED-SERIAL cases of
bulk.api.draw, for a family with a bulk draw, and fresh_at, the exact generator's fresh
cases, for any other), calls the kernel on their input
columns, grades the answers (grade.fold) and sends back the State,
never the cases.  The states are merged (grade.merge) in the order of their serials, and
every part of a state merges by sums, maxima, unions and a worst-N chosen by a total order
(severity, then serial), so the report does not depend on how the serials were split or on
which worker ran what: 1 shard or 8, 1 worker or 20, give the same bytes.  A shard is a pure
function of (family, seed, serials, precision, kernel): a worker that dies mid-shard loses
nothing — the scheduler runs the shard again elsewhere and its State is the same.

Several kernels soaked together (soak_kernels) share the cases: each shard is drawn once and
answered and graded by each kernel in turn, one report per kernel, each the bytes its own
soak gives.  A kernel that fails often (the lab's quadratic on the random families) is
soaked with its failures counted on arrays (`counted`, `--count-failures`: grade.fold's),
only the worst graded one by one by the runner (about a millisecond each).

With no scheduler address, a LocalCluster on this machine (`workers` processes, one thread
each; 0: no cluster, every shard in this process); with one, the same code on that cluster
(its workers must import scenery and the kernel's module).  Each failure shown comes with
the command that grades its case alone again (`--first SERIAL --count 1 --workers 0`).
spec/11, "A soak on a cluster", shows a run and its cost.
"""
import argparse
import importlib
import json
import logging
import math
import os
import shlex
import sys
import time
from dataclasses import dataclass

import numpy as np

from ..runner.session import PROG
from . import grade
from .columns import from_cases

CHUNK = 1 << 16
"""Cases a worker draws, answers and grades at once: its memory is bounded by this."""
SHARDS_PER_WORKER = 4
"""The default shards per worker: a slow or lost shard costs a quarter of a worker's part."""
KEPT = 100
"""Failures kept per family, the worst (as the line-protocol soak keeps: session.KEPT)."""
WORKERS = 2
"""The LocalCluster's worker processes by default: this machine's cores."""


def named(function, what):
    """`function` itself, or the function a "module:function" name names (imported now)."""
    if callable(function):
        return function
    module, _, name = str(function).partition(":")
    if not module or not name:
        raise ValueError(f"{what}: expected 'module:function', got {function!r}")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"{what}: cannot import {function!r} ({exc})") from None


def shard_ranges(count, shards, first=1):
    """[(lo, hi)] of `shards` contiguous serial ranges covering first ... first + count - 1, as
    equal as can be."""
    if count < 1:
        raise ValueError(f"count: expected at least 1 case, got {count}")
    if shards < 1:
        raise ValueError(f"shards: expected at least 1, got {shards}")
    if first < 1:
        raise ValueError(f"first: serials start at 1, got {first}")
    edges = np.linspace(0, count, min(shards, count) + 1).round().astype(np.int64)
    return [(int(a) + first, int(b) + first - 1) for a, b in zip(edges[:-1], edges[1:])]


def again(kernel, precision, max_ulps=None, draw=None, prog=PROG):
    """reproduce(case_id) for a bulk soak's report: the command that grades that one case
    again, in one process, with `kernel` (its "module:function" name) and `draw` (its name,
    None for the default)."""
    strict = [] if max_ulps is None else ["--max-ulps", f"{max_ulps:g}"]
    drawn = [] if draw is None else ["--draw", draw]

    def command(case_id):
        from ..generator import fresh
        family, seed, serial = fresh.parse_id(case_id)
        return prog + " " + shlex.join(["bulk", "soak", "--family", family.name, "--seed", str(seed),
                                        "--first", str(serial), "--count", "1", "--kernel", kernel,
                                        *drawn, "--precision", precision, *strict, "--workers", "0"])
    return command


def fresh_cases(family, seed, serials, precision):
    """{serial: suite.Case} of the fresh cases `serials` of `family` at `seed` that apply at
    `precision` (a case with binary64 inputs has no binary32 outcomes: a soak skips it, as the
    runner's does), each built by the exact generator."""
    from ..generator import fresh
    drawn = fresh.FRESH[family]
    cases = {int(s): fresh.case_object(drawn, seed, int(s)) for s in serials}
    return {s: c for s, c in cases.items() if precision in c.results}


def fresh_at(family, seed, serials, precision):
    """The Columns of fresh_cases: as columns.fresh_columns builds them, those that do not
    apply at `precision` left out."""
    cases = fresh_cases(family, seed, serials, precision)
    return from_cases(family, seed, list(cases), list(cases.values()), precision)


def bulk_draw(family, seed, serials, precision):
    """The Columns of the bulk cases (pSEED-SERIAL ids) `serials` (consecutive) of `family` at
    `seed`: conformance.bulk.api.draw, the fast path where the family's operation has one."""
    from .api import draw
    return draw(family, len(serials), seed, precision, start=int(serials[0]))


def grade_shard(family, seed, lo, hi, precision, kernel, draw=None, max_ulps=None, keep=KEPT,
                counted=False):
    """The State of serials lo ... hi of `family` at `seed` answered by `kernel` (a callable or
    its "module:function" name, taking the input columns and returning the answer columns),
    drawn by `draw(family, seed, serials, precision)` (default: fresh_at, whose cases the
    failures are then graded on: not built twice), which leaves out the cases that do not
    apply at `precision` (the State counts them skipped); `counted`: grade.fold's (the
    failures counted on arrays, the `keep` worst graded)."""
    states, _ = grade_shard_kernels(family, seed, lo, hi, precision, [kernel], draw, max_ulps,
                                    keep, counted)
    return states[0]


def grade_shard_kernels(family, seed, lo, hi, precision, kernels, draw=None, max_ulps=None,
                        keep=KEPT, counted=False):
    """grade_shard of every one of `kernels` on the same cases, drawn once: ([State, one per
    kernel], {"draw": CPU seconds drawing, index of a kernel: CPU seconds answering and
    grading}), the process's CPU time (its threads' too: what the work costs, however loaded
    the machine)."""
    answers = [named(kernel, "kernel") for kernel in kernels]
    draw = None if draw in (None, fresh_at) else named(draw, "draw")
    states = [grade.State(precision, max_ulps, keep) for _ in answers]
    seconds = dict.fromkeys(["draw", *range(len(answers))], 0.0)
    for start in range(lo, hi + 1, CHUNK):
        began = time.process_time()
        serials = np.arange(start, min(start + CHUNK, hi + 1))
        if draw is None:
            cases = fresh_cases(family, seed, serials, precision)
            columns = from_cases(family, seed, list(cases), list(cases.values()), precision)
            case_of = cases.__getitem__
        else:
            columns, case_of = draw(family, seed, serials, precision), None
        seconds["draw"] += time.process_time() - began
        for i, (answer, state) in enumerate(zip(answers, states)):
            began = time.process_time()
            state.report.skipped += len(serials) - len(columns)
            if len(columns):
                grade.fold(columns, answer(columns.inputs), state, case_of=case_of,
                           counted=counted)
            seconds[i] += time.process_time() - began
    return states, seconds


def soak(family, count, seed, kernel, precision="binary64", shards=None, scheduler=None,
         progress=True, draw=None, max_ulps=None, workers=WORKERS, keep=KEPT, first=1,
         counted=False):
    """The Report of `count` fresh cases of `family` at `seed` (serials first ... first + count
    - 1) answered by `kernel` ("module:function": workers import it), graded in `shards` serial
    ranges on Dask: a LocalCluster of `workers` processes (0: none, in this process), or the
    cluster at `scheduler` (an address, or a distributed.Client).  `draw`: what builds a
    shard's columns ("module:function" or a module-level function; default fresh_at);
    `counted`: grade.fold's (the failures counted on arrays, the `keep` worst graded one by
    one: for a kernel that fails often).  The report is the same bytes whatever `shards`,
    `workers` and the cluster (the module's docstring)."""
    return soak_kernels(family, count, seed, [kernel], precision, shards, scheduler, progress,
                        draw, max_ulps, workers, keep, first, counted).reports[0]


@dataclass
class Soaked:
    """What soak_kernels gives: a Report per kernel (in their order), the CPU seconds the
    workers spent (summed over them) drawing the cases and, per kernel, answering and grading
    them, and per kernel its failures counted on arrays by how they fail (`counted`:
    grade.failure_kinds; empty otherwise)."""
    reports: list
    draw_seconds: float
    kernel_seconds: list
    failed_as: list


def soak_kernels(family, count, seed, kernels, precision="binary64", shards=None, scheduler=None,
                 progress=True, draw=None, max_ulps=None, workers=WORKERS, keep=KEPT, first=1,
                 counted=False):
    """soak of every one of `kernels` on the same cases: each shard's cases are drawn once
    and answered and graded by each kernel in turn (the draw, a few microseconds a case, is
    most of a fast kernel's cost).  Soaked: each kernel's Report is the one its own soak gives."""
    from ..progress import progress as progress_line
    if not kernels:
        raise ValueError("kernels: expected at least one")
    if counted and keep is None:        # said here, not on a worker
        raise ValueError("keep: counting the failures keeps the worst `keep` to grade, a "
                         "number; got None")
    for kernel in kernels:
        named(kernel, "kernel")         # a bad name is said here, not on a worker
    draw = draw or default_draw(family)
    if not callable(draw):
        named(draw, "draw")
    arguments = (precision, kernels, draw, max_ulps, keep, counted)
    if scheduler is None and workers == 0:
        ranges = shard_ranges(count, shards or 1, first)
        merged = _Merged(ranges, len(kernels))
        with progress_line(count, f"bulk soak {family}", "case", enabled=progress) as bar:
            for lo, hi in ranges:
                merged.add(lo, grade_shard_kernels(family, seed, lo, hi, *arguments))
                bar.update(hi - lo + 1)
        return merged.soaked(family, count, seed, kernels, precision, max_ulps, first, draw)
    from distributed import Client, as_completed
    cluster = local_cluster(workers) if scheduler is None else None
    given = isinstance(scheduler, Client)
    client = scheduler if given else Client(cluster or scheduler)
    try:
        if shards is None:
            shards = SHARDS_PER_WORKER * max(1, len(client.scheduler_info()["workers"]))
        ranges = shard_ranges(count, shards, first)
        futures = {client.submit(grade_shard_kernels, family, seed, lo, hi, *arguments,
                                 pure=False): (lo, hi) for lo, hi in ranges}
        merged = _Merged(ranges, len(kernels))
        with progress_line(count, f"bulk soak {family}", "case", enabled=progress) as bar:
            for future in as_completed(futures):
                lo, hi = futures.pop(future)
                merged.add(lo, future.result())
                bar.update(hi - lo + 1)
    finally:
        if not given:           # a Client given is the caller's to close
            client.close()
        if cluster is not None:
            cluster.close()
    return merged.soaked(family, count, seed, kernels, precision, max_ulps, first, draw)


def local_cluster(workers):
    """A LocalCluster of `workers` processes of one thread each, no dashboard, glibc's malloc as
    it is: Dask's nanny sets MALLOC_TRIM_THRESHOLD_ for its workers (to give memory back), in
    this process's environment, which they inherit; it also turns off glibc's adaptive mmap
    threshold, so that every array past 128 KiB is mapped and unmapped afresh — the fast
    path's draw ran five to six times slower in a worker.  The variable is left out of the
    workers' start (a worker the nanny starts again later gets this process's environment)."""
    import dask
    from distributed import LocalCluster
    trim = "MALLOC_TRIM_THRESHOLD_"
    saved = os.environ.pop(trim, None)      # a nanny started before may have put it there
    try:
        with dask.config.set({f"distributed.nanny.pre-spawn-environ.{trim}": None}):
            return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                dashboard_address=None, silence_logs=logging.ERROR)
    finally:
        if saved is not None:
            os.environ[trim] = saved


class _Merged:
    """Each kernel's shard states merged in serial order (_InOrder), and the seconds summed."""

    def __init__(self, ranges, kernels):
        self.in_order = [_InOrder([lo for lo, _ in ranges]) for _ in range(kernels)]
        self.seconds = dict.fromkeys(["draw", *range(kernels)], 0.0)

    def add(self, lo, shard):
        states, seconds = shard
        for merged, state in zip(self.in_order, states):
            merged.add(lo, state)
        for key, value in seconds.items():
            self.seconds[key] += value

    def soaked(self, family, count, seed, kernels, precision, max_ulps, first, draw):
        reports = [_report(merged.state, family, count, seed, kernel, precision, max_ulps, first,
                           draw) for merged, kernel in zip(self.in_order, kernels)]
        return Soaked(reports, self.seconds["draw"],
                      [self.seconds[i] for i in range(len(kernels))],
                      [dict(sorted(merged.state.failed_as.items(), key=lambda kv: (-kv[1], kv[0])))
                       for merged in self.in_order])


class _InOrder:
    """The shards' states merged as they arrive, in the order of their serials: a state is
    held only until the shards before it are in (the memory does not grow with the count of
    shards), and the result is grade.merge of them all (which is the same whatever the
    grouping: tests/test_bulk_grade.py)."""

    def __init__(self, starts):
        self.starts, self.next, self.waiting, self.state = list(starts), 0, {}, None

    def add(self, lo, state):
        self.waiting[lo] = state
        while self.next < len(self.starts) and self.starts[self.next] in self.waiting:
            arrived = self.waiting.pop(self.starts[self.next])
            self.state = arrived if self.state is None else grade.merge([self.state, arrived])
            self.next += 1


def _report(merged, family, count, seed, kernel, precision, max_ulps, first, draw):
    """The Report of the shards' merged state."""
    merged = grade.merge([merged])
    merged.fresh = {"cases": count, "seed": seed, "families": [family], "regenerated": 0}
    notes = []
    if merged.report.skipped:       # as the runner's soak says it, under the title
        notes.append(f"{merged.report.skipped} cases skipped (binary64 inputs)")
    if merged.counted:
        graded = min(merged.counted, merged.keep)
        notes.append(f"{merged.counted} failures counted on arrays, "
                     f"{'the worst ' + str(graded) if graded < merged.counted else 'each'} "
                     f"graded one by one")
    merged.report.notes = notes
    serials = f"serials {first} to {first + count - 1} of " if first != 1 else ""
    # the title says what was graded, not how it was split or how long it took: the same
    # bytes whatever the sharding (soak_main says the time beside the report)
    return merged.render(f"{count} fresh cases ({serials}{family}, seed {seed}), kernel {kernel}",
                         again(kernel, precision, max_ulps, _name(draw, family))
                         if isinstance(kernel, str) and _name(draw, family) is not False else None)


def default_draw(family):
    """The draw of a soak of `family` that names none: bulk_draw for a family with a bulk
    draw, fresh_at for any other."""
    from ..generator.fresh import BULK
    return bulk_draw if family in BULK else fresh_at


def _name(draw, family):
    """The name the command line gives `draw`: None for the family's default, its
    "module:function" for a name or a module-level function, False for a function with no
    such name."""
    if draw in (None, default_draw(family)):
        return None
    if isinstance(draw, str):
        return draw
    name = f"{getattr(draw, '__module__', '')}:{getattr(draw, '__qualname__', '')}"
    return name if "<" not in name and not name.startswith(":") else False


def soak_main(argv=None):
    """`scenery bulk soak ...` (the module's docstring): print the report, write its JSON if
    asked; the exit status is the runner's (session.exit_status)."""
    from ..files import write_atomically
    from ..runner.session import exit_status
    parser = argparse.ArgumentParser(prog="scenery bulk soak", description=__doc__.split("\n\n")[0])
    parser.add_argument("--family", required=True, help="a fresh family, e.g. sphere/random")
    parser.add_argument("--count", type=int, required=True, help="fresh cases: serials 1 ... N")
    parser.add_argument("--first", type=int, default=1, help="the first serial (default 1)")
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--kernel", required=True,
                        help="module:function taking the input columns, returning the answer columns")
    parser.add_argument("--draw", help="module:function drawing a shard's columns (default: "
                        "conformance.bulk.soak:bulk_draw, the bulk pSEED-SERIAL cases, for a family "
                        "with a bulk draw; conformance.bulk.soak:fresh_at, the exact generator's "
                        "fresh sSEED-SERIAL cases, for any other)")
    parser.add_argument("--precision", default="binary64", choices=["binary32", "binary64"])
    parser.add_argument("--scheduler", help="a Dask scheduler's address (default: a LocalCluster here)")
    parser.add_argument("--workers", type=int, default=WORKERS,
                        help="the LocalCluster's processes (0: no cluster, in this process)")
    parser.add_argument("--shards", type=int, help="serial ranges (default: 4 per worker)")
    parser.add_argument("--max-ulps", type=float)
    parser.add_argument("--worst", type=int, default=3, help="failures shown per family")
    parser.add_argument("--json", help="write the JSON report (report_format 1) here")
    parser.add_argument("--count-failures", action="store_true",
                        help=f"count the failures on arrays and grade only the worst {KEPT} one by "
                        "one (a kernel that fails often: each graded failure costs about a ms)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    args = parser.parse_args(argv)
    from ..generator import fresh
    if args.family not in fresh.FRESH:
        parser.error(f"--family {args.family!r} is no fresh family (one of: "
                     f"{', '.join(sorted(fresh.FRESH))})")
    started = time.monotonic()
    try:
        report = soak(args.family, args.count, args.seed, args.kernel, args.precision, args.shards,
                      args.scheduler, not args.quiet, draw=args.draw, max_ulps=args.max_ulps,
                      workers=args.workers, first=args.first, counted=args.count_failures)
    except ValueError as exc:
        parser.error(str(exc))
    seconds = time.monotonic() - started
    sys.stdout.write(report.render(worst=args.worst))
    rate = args.count / seconds if seconds else math.inf
    print(f"({seconds:.2f} s, {rate:.0f} cases/s, the cluster's start included)", file=sys.stderr)
    if args.json:
        write_atomically(args.json, json.dumps(report.as_dict(), indent=1) + "\n")
    return exit_status(report)

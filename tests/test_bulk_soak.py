"""The bulk soak on Dask (conformance/bulk/soak.py): the same report whatever the sharding and
the workers, and a worker killed mid-soak loses nothing.  Small counts: each LocalCluster
(processes, one thread each, no dashboard) starts in a few seconds."""
import json
import logging
import shlex
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from conformance.bulk import soak  # noqa: E402

import bulk_kernels  # noqa: E402

FAMILY, COUNT, SEED = "sphere/random", 96, 7
KERNEL = "bulk_kernels:far_root_off"


@pytest.fixture(scope="module")
def in_one_process():
    """The report of the whole soak graded in this process, one shard: what every split must give."""
    return soak.soak(FAMILY, COUNT, SEED, KERNEL, workers=0, progress=False)


def test_the_shards_are_contiguous_serial_ranges_covering_the_count():
    assert soak.shard_ranges(10, 3) == [(1, 3), (4, 7), (8, 10)]
    assert soak.shard_ranges(2, 8) == [(1, 1), (2, 2)]
    assert soak.shard_ranges(5, 2, first=11) == [(11, 12), (13, 15)]
    with pytest.raises(ValueError, match="shards"):
        soak.shard_ranges(10, 0)
    with pytest.raises(ValueError, match="kernel"):
        soak.soak(FAMILY, 10, SEED, "no_such_module:kernel", progress=False)


def test_one_worker_two_workers_and_eight_shards_give_the_same_report(in_one_process, tmp_path):
    want = json.dumps(in_one_process.as_dict(), sort_keys=True)
    assert in_one_process.failures > 10 and "      again:    python -m conformance bulk soak" in \
        in_one_process.render()
    one = soak.soak(FAMILY, COUNT, SEED, KERNEL, workers=1, shards=1, progress=False)
    # two workers of a cluster started apart, named by its scheduler's address
    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster:
        two = soak.soak(FAMILY, COUNT, SEED, KERNEL, shards=2, scheduler=cluster.scheduler_address,
                        progress=False)
    assert json.dumps(one.as_dict(), sort_keys=True) == want
    assert json.dumps(two.as_dict(), sort_keys=True) == want
    assert one.render() == two.render() == in_one_process.render()
    report = tmp_path / "eight.json"       # and through the command line
    status = soak.soak_main(["--family", FAMILY, "--count", str(COUNT), "--seed", str(SEED),
                             "--kernel", KERNEL, "--shards", "8", "--json", str(report), "--quiet"])
    assert status == 1
    assert json.dumps(json.loads(report.read_text()), sort_keys=True) == want


def test_a_worker_killed_mid_soak_loses_nothing(in_one_process, tmp_path, monkeypatch):
    marker = tmp_path / "killed"
    monkeypatch.setenv(bulk_kernels.MARKER, str(marker))     # the workers inherit it
    report = soak.soak(FAMILY, COUNT, SEED, "bulk_kernels:dies_once", workers=2, shards=4,
                       progress=False)
    assert marker.exists()          # a worker was killed: its shard was run again
    got = json.dumps(report.as_dict(), sort_keys=True)
    assert got.count("bulk_kernels:dies_once") > 1      # the title and the commands name it
    assert got.replace("bulk_kernels:dies_once", KERNEL) == json.dumps(in_one_process.as_dict(),
                                                                      sort_keys=True)


def test_the_spec_section_says_the_soaks_constants():
    """spec/11 "A soak on a cluster" quotes the constants of the code, not pasted numbers."""
    from conformance.runner import problems, ulps
    text = (Path(__file__).resolve().parent.parent / "spec" / "11-checking-an-implementation.md").read_text()
    section = text.split("## A soak on a cluster\n")[1].split("\n## ")[0]
    words = {2: "two", 3: "three", 4: "four"}
    assert f"Up to {ulps.EXACT_UP_TO:,} of them are kept" in section
    assert f"the worst {soak.KEPT} failures" in section and f"the worst {soak.KEPT} under" in section
    assert f"only the worst {soak.KEPT} of them\nare graded one by one" in section
    assert f"(by default {words[soak.SHARDS_PER_WORKER]} per worker)" in section
    assert f"(its first {words[problems.EXAMPLES]})" in section
    assert f"(`--workers`, {soak.WORKERS} by default" in section


def test_a_failure_is_graded_again_alone_by_its_command(in_one_process, capsys):
    """The `again:` command of a failure shown grades that one case, and says the same of it."""
    text = in_one_process.render()
    shown = next(line for line in text.splitlines() if line.startswith(f"  {FAMILY}/p{SEED}-"))
    command = next(line for line in text.splitlines() if line.startswith("      again:    "))
    words = shlex.split(command.split("again:    ", 1)[1])
    assert words[:4] == ["python", "-m", "conformance", "bulk"] and words[4] == "soak"
    capsys.readouterr()
    assert soak.soak_main(words[5:] + ["--quiet"]) == 1
    alone = capsys.readouterr().out
    assert "1 fresh cases (serials " in alone and shown in alone.splitlines()


def test_at_binary32_the_cases_with_binary64_inputs_are_skipped_and_counted():
    """As `run --soak` skips them: the report counts them under its title and in `skipped`,
    whatever the shards (a shard may hold none that apply)."""
    family, count = "sphere/grazing", 40
    reports = [soak.soak(family, count, SEED, KERNEL, precision="binary32", workers=0, shards=k,
                         progress=False, draw=soak.fresh_at) for k in (1, 40)]
    first, *_ = reports
    assert 0 < first.skipped < count and first.cases == count - first.skipped
    assert f"  {first.skipped} cases skipped (binary64 inputs)" in first.render().splitlines()
    assert len({json.dumps(r.as_dict(), sort_keys=True) for r in reports}) == 1


def test_a_soak_of_fresh_cases_draws_them_by_their_sha_ids(capsys):
    """draw=fresh_at: a bulk family's fresh sSEED-SERIAL cases of the exact generator, the same
    report on 1 and 3 shards, and a failure's command (which names the draw) grades it alone
    again."""
    draw = "conformance.bulk.soak:fresh_at"
    reports = [soak.soak(FAMILY, 60, SEED, KERNEL, workers=0, shards=k, draw=draw, progress=False)
               for k in (1, 3)]
    text = reports[0].render()
    assert len({json.dumps(r.as_dict(), sort_keys=True) for r in reports}) == 1
    shown = next(line for line in text.splitlines() if line.startswith(f"  {FAMILY}/s{SEED}-"))
    command = next(line for line in text.splitlines() if line.startswith("      again:    "))
    words = shlex.split(command.split("again:    ", 1)[1])
    assert words[words.index("--draw") + 1] == draw
    capsys.readouterr()
    assert soak.soak_main(words[5:] + ["--quiet"]) == 1
    assert shown in capsys.readouterr().out.splitlines()


def test_kernels_soaked_together_share_the_cases_and_get_their_own_reports(in_one_process):
    """soak_kernels: one draw per shard, each kernel's report the bytes its own soak gives
    (in this process: soak runs on a cluster through soak_kernels, tested above)."""
    kernels = [KERNEL, "bench.bulk_kernels:lab64"]
    both = soak.soak_kernels(FAMILY, COUNT, SEED, kernels, workers=0, shards=3, progress=False)
    lab = soak.soak(FAMILY, COUNT, SEED, kernels[1], workers=0, progress=False)
    assert lab.failures and len(both.kernel_seconds) == len(kernels)
    for report, alone in zip(both.reports, [in_one_process, lab]):
        assert json.dumps(report.as_dict(), sort_keys=True) == \
            json.dumps(alone.as_dict(), sort_keys=True)
    with pytest.raises(ValueError, match="kernels"):
        soak.soak_kernels(FAMILY, COUNT, SEED, [], workers=0, progress=False)
    with pytest.raises(ValueError, match="keep"):
        soak.soak_kernels(FAMILY, COUNT, SEED, kernels, keep=None, counted=True, progress=False)


def test_failures_counted_on_arrays_give_the_same_report_whatever_the_shards():
    """counted=True: every failure counted, the worst `keep` graded — those grading every
    failure keeps — and the same bytes on 1 and 5 shards."""
    kernel, count, keep = "bench.bulk_kernels:lab64", 400, 3
    reports = [soak.soak(FAMILY, count, SEED, kernel, workers=0, shards=k, keep=keep,
                         counted=True, progress=False) for k in (1, 5)]
    graded = soak.soak(FAMILY, count, SEED, kernel, workers=0, keep=keep, progress=False)
    got, want = reports[0].as_dict(), graded.as_dict()
    assert json.dumps(reports[1].as_dict(), sort_keys=True) == json.dumps(got, sort_keys=True)
    assert got["failed"] == want["failed"] > 3 * keep and got["failures"] == want["failures"]
    assert got["families"][FAMILY]["ulps"] == want["families"][FAMILY]["ulps"]
    lines = reports[0].render().splitlines()
    assert f"  {want['failed']} failures counted on arrays, the worst {keep} graded one by one" in lines
    assert f"{FAMILY}: {keep} failed, the worst of {want['failed']} counted" in lines


def test_the_local_cluster_leaves_mallocs_trim_threshold_alone():
    """Dask's nanny sets MALLOC_TRIM_THRESHOLD_ in its workers, which turns glibc's adaptive
    mmap threshold off: every large array is then mapped afresh (the draw ran five to six
    times slower).  soak.local_cluster's workers do not have it."""
    import os

    from distributed import Client
    with soak.local_cluster(1) as cluster, Client(cluster) as client:
        environment = client.run(lambda: dict(os.environ))
    (worker,) = environment.values()
    assert "MALLOC_TRIM_THRESHOLD_" not in worker and worker.get("OMP_NUM_THREADS") == "1"

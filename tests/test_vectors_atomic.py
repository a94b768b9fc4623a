"""Writing the vectors is all-or-nothing: an interrupted run leaves the old files."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conformance.generator import writer

ROOT = Path(__file__).resolve().parent.parent


def _old_files(directory):
    names = ("sphere.json", "plane.json", "cases.txt")
    for name in names:
        (directory / name).write_text(f"old {name}\n")
    return {name: f"old {name}\n" for name in names}


def test_failure_while_writing_keeps_every_old_file(tmp_path, monkeypatch):
    old = _old_files(tmp_path)
    calls = []

    def fsync_then_interrupt(fd):
        calls.append(fd)
        if len(calls) == 2:
            raise KeyboardInterrupt       # as if Ctrl-C arrived while the 2nd file was written

    monkeypatch.setattr(os, "fsync", fsync_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        writer.write_all({tmp_path / name: f"new {name}\n" for name in old})
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == old    # no temp files left


def test_successful_write_replaces_every_file(tmp_path):
    old = _old_files(tmp_path)
    writer.write_all({tmp_path / name: f"new {name}\n" for name in old})
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == \
        {name: f"new {name}\n" for name in old}


def test_sigint_during_generation_leaves_the_old_set(tmp_path):
    old = _old_files(tmp_path)
    proc = subprocess.Popen([sys.executable, "-m", "conformance.generator", "--quiet",
                             "--out", str(tmp_path), "--schema-out", str(tmp_path)],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(1.0)                       # well inside the generation, before any rename
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    files = {p.name: p.read_text() for p in tmp_path.iterdir()}
    if all(files.get(name) == text for name, text in old.items()):
        assert set(files) == set(old)     # untouched, and no temp files left behind
    else:                                 # the run had finished: then every file is new
        assert all(files[name] != text for name, text in old.items())

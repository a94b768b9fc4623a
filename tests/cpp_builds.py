"""The C++ client's builds for the tests, compiled once and kept in build/cpp-tests/.

The builds are the client's own Makefile's (conformance/clients/cpp), made into a folder
named by a digest of everything that decides their bytes: every file of the client, the
compiler's --version, and the CXX and CXXFLAGS the Makefile reads.  A change to any of them
names a new folder, so a build is never reused for other sources or another compiler; the
same sources reuse it, across the two pytest workers (which take turns under a file lock
while make runs) and across runs.  make itself decides what in the folder is out of date.
"""
import fcntl
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CPP = ROOT / "conformance" / "clients" / "cpp"
CACHE = ROOT / "build" / "cpp-tests"


def key():
    """The digest of the client's files, the compiler and its flags (16 hex digits)."""
    compiler = os.environ.get("CXX", "g++")
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout
    digest = hashlib.sha256()
    for part in (compiler, os.environ.get("CXXFLAGS", ""), version):
        digest.update(part.encode() + b"\0")
    for path in sorted(CPP.iterdir()):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def build(*targets):
    """The folder holding the Makefile's `targets` (make's names: 'all', 'batch', a path
    relative to the folder such as 'stable/driver'), built where missing; skips the test,
    saying why, where g++ or make is missing."""
    if shutil.which(os.environ.get("CXX", "g++")) is None or shutil.which("make") is None:
        pytest.skip("g++ and make are needed to build the C++ client")
    folder = CACHE / key()
    folder.mkdir(parents=True, exist_ok=True)
    goals = [t if t in ("all", "batch") else str(folder / t) for t in targets]
    with open(CACHE / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)      # the other worker waits, then finds it built
        done = subprocess.run(["make", "-s", "-j2", "-C", str(CPP), f"BUILD={folder}", *goals],
                              capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    return folder

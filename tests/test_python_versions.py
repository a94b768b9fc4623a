"""Every Python a user has: the release's wheel and zipapp run on Python 3.10 (Ubuntu 22.04's
python3), and anything older refuses on its first line, exit 2, before a traceback can start.

Each interpreter is looked for on PATH and among pyenv's versions; a test whose interpreter
this machine lacks is skipped, saying which one it looked for.  The drivers graded here run
on the suite's own Python (sys.executable): what is under test is the checker.
"""
import os
import shutil
import subprocess
import sys
import tomllib
import venv
from pathlib import Path

import pytest

from conformance import __version__

ROOT = Path(__file__).resolve().parent.parent
CLEAN_ENV = {"PATH": "/usr/bin:/bin"}    # no PYTHONPATH, no venv of the clone's
REFUSAL = "scenery needs Python 3.10 or later; this is {}"


def interpreter(minor):
    """(path, "3.M.P") of a working python3.<minor> on this machine, or None."""
    pyenv = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv"))
    candidates = [shutil.which(f"python3.{minor}"),
                  *sorted(map(str, pyenv.glob(f"versions/3.{minor}.*/bin/python3.{minor}")))]
    for candidate in filter(None, candidates):
        done = subprocess.run([candidate, "-c", "import sys; print('%d.%d.%d' % sys.version_info[:3])"],
                              capture_output=True, text=True)
        if done.returncode == 0 and done.stdout.startswith(f"3.{minor}."):
            return candidate, done.stdout.strip()
    return None


def require(minor):
    found = interpreter(minor)
    if found is None:
        pytest.skip(f"no python3.{minor} on this machine (looked on PATH and in pyenv's versions)")
    return found


@pytest.fixture(scope="module")
def built(release_files):
    """{'wheel', 'zipapp', ...: paths}, built by tools.dist's own functions (conftest.py's
    release_files, shared with test_dist.py)."""
    return release_files


def install(wheel, python, where, *pip_options):
    """A fresh venv of `python` at `where` with the wheel alone (pip from outside it); its bin/."""
    subprocess.run([python, "-m", "venv", "--without-pip", str(where)], check=True)
    done = subprocess.run([sys.executable, "-m", "pip", "--python", str(where / "bin" / "python"), "install",
                           "--no-index", "--no-deps", "--disable-pip-version-check", "-q", *pip_options,
                           str(wheel)], capture_output=True, text=True)
    return where / "bin", done


@pytest.fixture(scope="module")
def on_310(built, tmp_path_factory):
    """{'wheel': the command, 'zipapp': the command}, both on Python 3.10."""
    python, _ = require(10)
    bin_dir, done = install(built["wheel"], python, tmp_path_factory.mktemp("venv310") / "env")
    assert done.returncode == 0, done.stderr
    return {"wheel": [str(bin_dir / "scenery")], "zipapp": [python, str(built["zipapp"])]}


def run(argv, **kwargs):
    return subprocess.run(argv, env=CLEAN_ENV, capture_output=True, text=True, timeout=300, **kwargs)


@pytest.mark.parametrize("how", ["wheel", "zipapp"])
def test_version_list_and_cases_on_310(on_310, how, tmp_path, committed_suite):
    command = on_310[how]
    done = run(command + ["--version"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert f"suite {__version__} ({len(committed_suite.cases)} cases" in done.stdout
    done = run(command + ["list"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "lab-examples" in done.stdout
    # cases | head: the pipe closes early, and that is no error
    done = run(["bash", "-o", "pipefail", "-c", '"$@" cases | head -3', "cases", *command], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == "# scenery-cases 2" and len(done.stdout.splitlines()) == 3


@pytest.mark.parametrize("how", ["wheel", "zipapp"])
def test_a_run_on_310_grades_the_python_client(on_310, how):
    done = run(on_310[how] + ["run", "--precision", "binary64", "--family", "sphere/lab-examples", "--",
                              sys.executable, "-m", "conformance.clients.python"], cwd=ROOT)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr
    assert "PASS on the selected cases: " in done.stdout and " 0 failed; " in done.stdout


@pytest.mark.parametrize("minor", [9, pytest.param(8, marks=pytest.mark.slow)])   # 3.8: make's check-slow
def test_an_older_python_is_refused_on_the_first_line(built, minor, tmp_path):
    python, version = require(minor)
    refusal = REFUSAL.format(version)
    bin_dir, done = install(built["wheel"], python, tmp_path / "env")
    assert done.returncode != 0 and "3.10" in done.stderr   # pip reads Requires-Python: >=3.10
    # installed anyway, the command itself refuses
    bin_dir, done = install(built["wheel"], python, tmp_path / "forced", "--ignore-requires-python")
    assert done.returncode == 0, done.stderr
    ways = {"zipapp": ([python, str(built["zipapp"]), "--version"], tmp_path),
            "scenery command": ([str(bin_dir / "scenery"), "--version"], tmp_path),
            "python -m scenery": ([str(bin_dir / "python"), "-m", "scenery", "list"], tmp_path),
            "python -m conformance": ([python, "-m", "conformance", "list"], ROOT)}
    for way, (argv, cwd) in ways.items():
        done = run(argv, cwd=cwd)
        assert (done.returncode, done.stdout, done.stderr) == (2, "", refusal + "\n"), way


def test_the_docs_pyproject_and_the_check_name_one_minimum():
    """pyproject's requires-python, the package's own check and the README and spec/11's
    words for a user agree on the oldest Python."""
    assert tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"] == ">=3.10"
    init = (ROOT / "conformance" / "__init__.py").read_text()
    assert "if sys.version_info < (3, 10):" in init and REFUSAL.split(";")[0] in init
    assert "plain python3 (3.10+)" in (ROOT / "README.md").read_text()
    assert "Python 3.10 or later" in (ROOT / "spec" / "11-checking-an-implementation.md").read_text()

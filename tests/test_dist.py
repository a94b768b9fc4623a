"""The checker as its users meet it: the wheel and the zipapp built as `make dist` builds
them (offline), the wheel installed into a fresh virtual environment with no index,
and both the installed `scenery` command and the zipapp run from an empty directory
outside the clone, against the C++ client's builds.  Also: CHANGELOG.md's newest
entry records the committed vectors.  (That two builds are byte-identical is
`make dist`'s own check: building everything twice costs more than make test can
spend.)
"""
import re
import shlex
import subprocess
import sys
import tarfile
import tomllib
import venv
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conformance import __version__

ROOT = Path(__file__).resolve().parent.parent

CHATTY_DRIVER = '''\
"""A correct driver that talks: 800 bytes of debugging on stderr per case, then the answers."""
import subprocess
import sys

cases = sys.stdin.buffer.read()
for line in cases.splitlines():
    sys.stderr.write(("debug: read " + line[:40].decode() + " " + "." * 150 + "\\n") * 4)
sys.stderr.flush()
sys.stdout.buffer.write(subprocess.run(sys.argv[1:], input=cases, capture_output=True).stdout)
'''


@pytest.fixture(scope="module")
def built(release_files):
    """{'wheel', 'sdist', 'zipapp', 'vectors': paths}, built by tools.dist's own functions
    (conftest.py's release_files, shared with test_python_versions.py)."""
    return release_files


@pytest.fixture(scope="module")
def installed(built, tmp_path_factory):
    """(the venv's site-packages names before, after) and the path of its `scenery`."""
    env = tmp_path_factory.mktemp("venv")
    venv.create(env, with_pip=False)   # pip runs from outside it: nothing but the wheel gets in
    python = env / "bin" / "python"
    site = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    before = {p.name for p in site.iterdir()}
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-index",
                    "--no-deps", "--disable-pip-version-check", "-q", str(built["wheel"])], check=True)
    return before, {p.name for p in site.iterdir()}, env / "bin" / "scenery"


@pytest.fixture(scope="module")
def runs(built, installed, cpp_drivers, tmp_path_factory):
    """{(how, scenario): CompletedProcess}, every scenario run by both the installed command and
    the zipapp, from an empty directory, two at a time (the machine has two cores)."""
    empty = tmp_path_factory.mktemp("empty")
    chatty = tmp_path_factory.mktemp("chatty") / "chatty.py"
    chatty.write_text(CHATTY_DRIVER)
    commands = {"wheel": [str(installed[2])], "zipapp": [sys.executable, str(built["zipapp"])]}
    # every random family, each named with its operation (a bare 'random' names four)
    random = [arg for family in ("normal_at/random", "plane/random", "point_at/random", "sphere/random")
              for arg in ("--family", family)]
    scenarios = {
        "version": ["--version"],
        # subsets keep it quick: test_runner_cpp.py grades the builds on every case
        "stable": ["run", "--precision", "binary32", *random, "--", *cpp_drivers["stable"]],
        "lab": ["run", "--precision", "binary32", "--family", "far-sphere", "--", *cpp_drivers["lab"]],
        "chatty": ["run", "--precision", "binary32", *random, "--",
                   sys.executable, str(chatty), *cpp_drivers["stable"]],
        "missing": ["run", "--precision", "binary32", "--family", "sphere/lab-examples", "--",
                    str(empty / "no-such-driver")],
        "soak": ["run", "--soak", "300", "--seed", "1", "--precision", "binary32", "--",
                 *cpp_drivers["lab"]],
    }
    jobs = {(how, name): command + args for how, command in commands.items() for name, args in scenarios.items()}
    for how, command in commands.items():
        jobs[how, "generate"] = command + ["generate", "--family", "far-sphere", "--count", "20", "--seed", "3",
                                           "--out", str(empty / f"fresh-{how}")]
    clean_env = {"PATH": "/usr/bin:/bin"}    # no PYTHONPATH, no venv of the clone's

    def run(argv):
        return subprocess.run(argv, cwd=empty, env=clean_env, capture_output=True, text=True, timeout=300)

    with ThreadPoolExecutor(2) as pool:
        done = dict(zip(jobs, pool.map(run, jobs.values())))
    # then the fresh suites, graded by the command that wrote them
    for how, command in commands.items():
        done[how, "fresh"] = run(command + ["run", "--precision", "binary32", "--vectors", str(empty / f"fresh-{how}"),
                                            "--", *cpp_drivers["stable"]])
    return done


def test_site_packages_gains_one_import_name(installed):
    before, after, _ = installed
    assert sorted(after - before) == ["scenery", f"scenery-{__version__}.dist-info"]


HOWS = ["wheel", "zipapp"]


@pytest.mark.parametrize("how", HOWS)
def test_version_names_the_suite_and_its_digest(runs, how, committed_suite):
    done = runs[how, "version"]
    assert done.returncode == 0, done.stderr
    assert f"suite {__version__} ({len(committed_suite.cases)} cases, vectors sha256 {committed_suite.digest})" \
        in done.stdout


@pytest.mark.parametrize("how", HOWS)
def test_stable_driver_passes_and_the_report_records_the_suite(runs, how, committed_suite):
    done = runs[how, "stable"]
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr
    assert f"suite {__version__}, vectors sha256 {committed_suite.digest[:16]}" in done.stdout.splitlines()[0]


@pytest.mark.parametrize("how", HOWS)
def test_lab_build_fails(runs, how):
    done = runs[how, "lab"]
    assert done.returncode == 1, done.stdout[-2000:] + done.stderr
    assert "far-sphere" in done.stdout


@pytest.mark.parametrize("how", HOWS)
def test_the_section_the_lab_report_cites_prints_where_the_repository_is_not(runs, how, built,
                                                                              installed, tmp_path):
    """The report ends with the command that prints a section it cites; run as printed, from
    an empty directory, it prints that section from the chapters the package carries."""
    line = next(l for l in runs[how, "lab"].stdout.splitlines() if l.startswith("The spec travels"))
    command = [str(installed[2])] if how == "wheel" else [sys.executable, str(built["zipapp"])]
    args = shlex.split(line.split(": ", 1)[1].split(" spec ", 1)[1].split(" prints ", 1)[0])
    done = subprocess.run(command + ["spec", *args], cwd=tmp_path, env={"PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("#") and args[1] in done.stdout.splitlines()[0]


@pytest.mark.parametrize("how", HOWS)
def test_a_correct_driver_that_writes_megabytes_to_stderr_passes(runs, how):
    done = runs[how, "chatty"]
    assert done.returncode == 0, done.stdout[:3000]
    assert len(done.stdout) < 100_000   # the report shows a tail of that stderr, not all of it


@pytest.mark.parametrize("how", HOWS)
def test_a_missing_program_exits_2_with_the_cause_first(runs, how):
    done = runs[how, "missing"]
    assert done.returncode == 2
    assert "no-such-driver" in "\n".join((done.stdout + done.stderr).splitlines()[:4])


@pytest.mark.parametrize("how", HOWS)
def test_a_soak_draws_fresh_cases_and_names_each_failure_s_command_as_run(runs, how, built):
    done = runs[how, "soak"]
    assert done.returncode == 1, done.stdout[-2000:] + done.stderr
    prog = "scenery" if how == "wheel" else f"python3 {built['zipapp']}"   # as typed
    assert f"\n      again:    {prog} run --case sphere/" in done.stdout


@pytest.mark.parametrize("how", HOWS)
def test_generate_writes_a_fresh_suite_the_same_command_grades(runs, how):
    assert runs[how, "generate"].returncode == 0, runs[how, "generate"].stderr
    done = runs[how, "fresh"]
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr
    assert "20 cases" in done.stdout.splitlines()[0] and "PASS: " in done.stdout and " 0 failed." in done.stdout
    # the same family, count and seed give the same suite, whichever way the checker was run
    digests = {re.search(r"vectors sha256 (\w+)", runs[h, "fresh"].stdout).group(1) for h in HOWS}
    assert len(digests) == 1


def test_the_license_is_the_mit_license_pyproject_declares():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT" and project["license-files"] == ["LICENSE"]
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License\n") and "Copyright (c) 2026 the scenery authors" in text
    assert "Permission is hereby granted, free of charge" in text


def members(path):
    """{name: bytes} of a zip (wheel, zipapp) or a tar.gz (sdist, vectors archive)."""
    if path.name.endswith(".tar.gz"):
        with tarfile.open(path) as tar:
            return {m.name: tar.extractfile(m).read() for m in tar.getmembers() if m.isfile()}
    with zipfile.ZipFile(path) as archive:
        return {name: archive.read(name) for name in archive.namelist()}


@pytest.mark.parametrize("kind, where", [
    ("wheel", f"scenery-{__version__}.dist-info/licenses/LICENSE"),
    ("sdist", f"scenery-{__version__}/LICENSE"),
    ("zipapp", "LICENSE"),
    ("vectors", f"scenery-vectors-{__version__}/LICENSE"),
])
def test_every_release_file_carries_the_license(built, kind, where):
    carried = members(built[kind])
    assert where in carried, f"{built[kind].name} has no {where}: {sorted(carried)[:8]} ..."
    assert carried[where] == (ROOT / "LICENSE").read_bytes()


def test_make_dist_builds_no_big_environment():
    """make dist's commands (make -n: printed, not run) touch neither .venv nor the
    packages of requirements.txt beyond hatchling's."""
    done = subprocess.run(["make", "-n", "-B", "dist"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert ".venv" not in done.stdout and "-r requirements.txt" not in done.stdout, done.stdout
    assert "-m tools.dist --check" in done.stdout


def test_changelog_newest_entry_records_the_committed_vectors(committed_suite):
    """A change to the vectors without a new CHANGELOG entry (and version) fails here."""
    text = (ROOT / "CHANGELOG.md").read_text()
    newest = re.search(r"^## (\d+\.\d+\.\d+) .*\n\nvectors sha256 `([0-9a-f]{64})`, ([\d,]+) cases", text, re.M)
    assert newest, "CHANGELOG.md has no entry in the form `## X.Y.Z — date` / vectors sha256 `...`"
    suite = committed_suite
    assert newest.group(1) == __version__ == suite.suite_version
    assert newest.group(2) == suite.digest
    assert int(newest.group(3).replace(",", "")) == len(suite.cases)


def test_the_file_names_the_docs_quote_carry_the_current_version():
    """README and spec/11 name the release files; a version bump must reach them."""
    for doc in ["README.md", "spec/11-checking-an-implementation.md"]:
        quoted = set(re.findall(r"scenery(?:-vectors)?-(\d+\.\d+\.\d+)", (ROOT / doc).read_text()))
        assert quoted == {__version__}, doc


def test_every_installed_module_imports_with_the_standard_library_alone(installed):
    """The venv has nothing but the wheel: a module that needs numpy, tqdm or the
    repository's reference fails to import here.  The bulk checker (scenery.bulk, the
    `bulk` extra) is the one part that needs numpy: without it, it says what to install."""
    python = installed[2].parent / "python"
    script = ("import importlib, pkgutil, scenery\n"
              "for m in pkgutil.walk_packages(scenery.__path__, 'scenery.'):\n"
              "    if not m.name.endswith('__main__') and not m.name.startswith('scenery.bulk'):\n"
              "        importlib.import_module(m.name)   # __main__ runs: --help below\n")
    done = subprocess.run([python, "-c", script], capture_output=True, text=True, cwd=installed[2].parent)
    assert done.returncode == 0, done.stderr[-2000:]
    done = subprocess.run([python, "-c", "import scenery.bulk; scenery.bulk.draw"], capture_output=True, text=True,
                          cwd=installed[2].parent)
    assert done.returncode == 1 and "pip install 'scenery[bulk]'" in done.stderr, done.stderr[-2000:]
    for main in ("scenery", "scenery.generator"):
        done = subprocess.run([python, "-m", main, "--help"], capture_output=True, text=True,
                              cwd=installed[2].parent)
        assert done.returncode == 0, done.stderr[-2000:]


# -- the bulk extra, as its users meet it ----------------------------------------------

def readme_bulk_example():
    """The README's bulk example, as a reader copies it."""
    text = (ROOT / "README.md").read_text()
    return text.split("<!-- bulk example: tests/test_dist.py runs this block from outside the "
                      "clone -->\n```python\n", 1)[1].split("```", 1)[0]


def _pinned(name):
    return re.search(rf"^{name}==(\S+)$", (ROOT / "requirements.txt").read_text(), re.M)[0]


@pytest.fixture(scope="module")
def installed_bulk(built, tmp_path_factory):
    """The python of a fresh venv holding the wheel with its bulk extra and Dr.Jit, installed
    with no index from wheels pip downloaded (build/wheels/: the pinned numpy, drjit), the
    download only where an earlier run's wheels do not install (pip asks the index otherwise)."""
    wheels = ROOT / "build" / "wheels"
    env = tmp_path_factory.mktemp("bulk-venv")
    venv.create(env, with_pip=False)
    python = env / "bin" / "python"
    install = [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-index",
               "--find-links", str(wheels), "--disable-pip-version-check", "-q",
               f"{built['wheel']}[bulk]", _pinned("drjit")]
    if subprocess.run(install, capture_output=True).returncode:
        subprocess.run([sys.executable, "-m", "pip", "download", "--disable-pip-version-check", "-q",
                        "--only-binary", ":all:", "--dest", str(wheels), _pinned("numpy"),
                        _pinned("drjit")], check=True)
        subprocess.run(install, check=True)
    return python


@pytest.mark.parametrize("cases", [pytest.param(200_000, id="2e5"),
                                   pytest.param(10 ** 7, id="1e7", marks=pytest.mark.slow)])
def test_the_readme_bulk_example_grades_numpy_and_drjit_kernels_outside_the_clone(
        installed_bulk, tmp_path, cases):
    """The README's lines, run by the wheel installed with its bulk extra, from an empty
    directory: both kernels pass every case (make test: 2e5 cases; make check-slow: the
    README's own 10^7)."""
    code = readme_bulk_example()
    assert "N = 10**7" in code
    done = subprocess.run([installed_bulk, "-c", code.replace("N = 10**7", f"N = {cases}")],
                          cwd=tmp_path, capture_output=True, text=True, timeout=3600)
    assert done.returncode == 0, done.stderr[-3000:]
    verdicts = [line for line in done.stdout.splitlines() if line.startswith(("PASS", "FAIL"))]
    assert verdicts == [f"PASS: {cases} passed, 0 acceptable, 0 failed."] * 2, done.stdout[-3000:]

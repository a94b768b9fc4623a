"""Fixtures shared by the test files: the committed vectors, the reference graded on them once,
the calibration of K (bench/calibrate.py) run once, and the C++ client built and graded once.

Loading the suite and grading the reference against every binary64 case
takes seconds; test_vectors_reference.py, test_variants.py and
test_runner_rust.py all need it, so it is done once per session.

A missing committed vector file fails every test that needs the vectors; a source
distribution without them sets SCENERY_NO_VECTORS=1 to skip those tests instead
(committed_vectors.py).

make test hands the two workers whole files (pytest-xdist's --dist loadgroup, a group per
file), but the files that share a session fixture costing seconds form one group (SHARED),
so that the fixture is built on one worker only.
"""
import pytest

import committed_vectors
import cpp_builds
from conformance import suite as vectors
from conformance.clients.python.adapter import answer
from conformance.variants.check import answer_lines, report_for
from conformance.runner import session


# The files that share one of the costly session fixtures below (rounded_spheres,
# rounded_answers, cpp_reports, calibration_report, reference_report; release_files): an
# xdist group each.
SHARED = {"session-fixtures": {"test_rounded.py", "test_rounded_operations.py", "test_runner_cpp.py",
                               "test_spec_numbers.py", "test_vectors_calibration.py",
                               "test_vectors_reference.py"},
          "release": {"test_dist.py", "test_python_versions.py"}}


def pytest_collection_modifyitems(items):
    """Each test in its file's xdist group, or in SHARED's group for its file."""
    for item in items:
        name = item.path.name
        group = next((group for group, files in SHARED.items() if name in files), name)
        item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture(scope="session")
def committed_suite():
    committed_vectors.require()
    return vectors.load()


@pytest.fixture(scope="session")
def reference_answers(committed_suite):
    """{case id: the reference's answer line} for every binary64 case."""
    return answer_lines(answer, committed_suite.select("binary64"))


@pytest.fixture(scope="session")
def reference_report(committed_suite, reference_answers):
    """The runner's Report on the reference's answers to every binary64 case."""
    return report_for(answer, committed_suite, committed_suite.select("binary64"), "binary64",
                      "the reference", reference_answers)


@pytest.fixture(scope="session")
def calibration_report(committed_suite):
    """bench.calibrate's table: the stable and lab formulas graded against the vectors."""
    from bench import calibrate
    return calibrate.calibrate()


@pytest.fixture(scope="session")
def release_files(tmp_path_factory):
    """{'wheel', 'sdist', 'zipapp', 'vectors': paths}, built by tools.dist's own functions, as
    make dist builds them (test_dist.py and test_python_versions.py)."""
    from conformance import __version__
    from tools import dist as release
    out = tmp_path_factory.mktemp("dist")
    release.hatchling_build(out, "wheel", "sdist")
    release.write_zipapp(release.wheel_path(out), release.zipapp_path(out))
    vectors = out / f"scenery-vectors-{__version__}.tar.gz"
    release.write_vectors_archive(vectors)
    return {"wheel": release.wheel_path(out), "sdist": out / f"scenery-{__version__}.tar.gz",
            "zipapp": release.zipapp_path(out), "vectors": vectors}


@pytest.fixture(scope="session")
def cpp_drivers():
    """{build: command} for the C++ client's three builds (lab, stable, rounded), compiled once
    into build/cpp-tests/ (cpp_builds.py)."""
    build = cpp_builds.build("all")
    return {name: [str(build / name / "driver")] for name in ("lab", "stable", "rounded")}


@pytest.fixture(scope="session")
def cpp_reports(cpp_drivers, committed_suite):
    """{build: the runner's Report on every committed binary32 case}, as `make check-cpp` grades them
    (the rounded build with the strict grade, --max-ulps 0.5)."""
    cases = committed_suite.select("binary32")
    return {name: session.grade_command(committed_suite, cases, "binary32", command, timeout=300,
                                    max_ulps=0.5 if name == "rounded" else None)
            for name, command in cpp_drivers.items()}


@pytest.fixture(scope="session")
def rounded_spheres(committed_suite):
    """Per precision: (the sphere cases, the rounds-once reference's ((count, t1, t2), rung) for
    each), reference/rounded.py's solve (spec/15)."""
    from reference import rounded
    out = {}
    for precision in ("binary32", "binary64"):
        cases = [c for c in committed_suite.cases.values() if c.file == "sphere" and precision in c.results]
        out[precision] = cases, [rounded.solve(c.input["ray"]["origin"], c.input["ray"]["direction"],
                                               c.input["sphere"]["center"], c.input["sphere"]["radius"],
                                               c.input["ray"]["normalize"], precision) for c in cases]
    return out


@pytest.fixture(scope="session")
def rounded_answers(committed_suite):
    """{case id: answer line} of the rounds-once reference (reference/rounded.py, through
    conformance/clients/python/rounds_once.py) for every binary32 case but the spheres'
    (rounded_spheres has those)."""
    from conformance.clients.python import rounds_once
    return {c.id: rounds_once.answer(c.line, "binary32") for c in committed_suite.select("binary32")
            if c.file != "sphere"}


@pytest.fixture
def ieee_threads():
    """Dr.Jit kernels on the calling thread only, no worker pool, for the test's length: that
    thread keeps IEEE subnormals, which Dr.Jit's worker threads flush to zero."""
    import drjit as dr        # here, not at the top: most test files never need Dr.Jit
    count = dr.thread_count()
    dr.set_thread_count(0)
    yield
    dr.set_thread_count(count)

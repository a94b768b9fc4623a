""".ci/long-path, the CI step that runs the path-sensitive tests from a fresh clone at a path
of 200 characters, works: here on one quick file of them, in one process."""
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_long_path_step_clones_at_200_characters_and_runs_the_tests_there():
    done = subprocess.run([str(ROOT / ".ci" / "long-path"), "tests/test_progress.py", "-n", "0"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    clone = re.search(r"^== a fresh clone at a path of (\d+) characters: (\S+) ==$", done.stdout, re.M)
    assert clone and int(clone.group(1)) == len(clone.group(2)) == 200, done.stdout[:500]
    assert re.search(r"^\d+ passed", done.stdout, re.M), done.stdout[-1000:]
    assert not Path(clone.group(2)).exists()   # the clone is removed afterwards

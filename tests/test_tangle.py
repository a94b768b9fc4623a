"""The spec and the reference cannot drift apart."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tools import tangle

ROOT = Path(__file__).resolve().parent.parent


def test_committed_reference_is_what_the_spec_says():
    assert tangle.drift(ROOT / "spec", ROOT) == []


def test_editing_a_spec_block_without_retangling_is_caught(tmp_path):
    spec = tmp_path / "spec"
    shutil.copytree(ROOT / "spec", spec)
    chapter = spec / "05-sphere.md"
    text = chapter.read_text()
    assert "discrim = 4 * a * (r + l_len) * (r - l_len)" in text
    chapter.write_text(text.replace("discrim = 4 * a * (r + l_len) * (r - l_len)",
                                    "discrim = 4 * a * (r * r - l_len * l_len)"))
    # chapter 15's rounded.py splices the same fragment, so it is stale too
    assert tangle.drift(spec, ROOT) == ["reference/rounded.py", "reference/sphere.py"]
    # And the command-line check fails, as `make test` relies on.
    result = subprocess.run([sys.executable, "-m", "tools.tangle", "--check",
                             "--spec", str(spec), "--root", str(ROOT)],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 1 and "reference/sphere.py" in result.stderr


def test_every_reference_file_comes_from_the_spec():
    tangled = set(tangle.tangle(ROOT / "spec"))
    on_disk = {str(p.relative_to(ROOT)) for p in (ROOT / "reference").glob("*.py")}
    assert on_disk == tangled


def test_reference_imports_nothing_but_the_standard_library():
    code = ("import sys, reference;"
            "print('\\n'.join(sorted(m for m in sys.modules)))")
    # -S: no site-packages at all, so a third-party import would fail outright.
    out = subprocess.run([sys.executable, "-S", "-E", "-c", code], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout.split()
    foreign = [m for m in out if m.split(".")[0] not in sys.stdlib_module_names
               and m.split(".")[0] not in ("reference", "__main__")]
    assert foreign == []


def write_spec(tmp_path, text):
    spec = tmp_path / "spec"
    spec.mkdir()
    (spec / "01.md").write_text(text)
    return spec


def test_fragments_are_spliced_with_their_indentation(tmp_path):
    spec = write_spec(tmp_path, (
        "```python file=out.py\ndef f():\n    # <<Body>>\n```\n"
        "```python fragment=\"Body\"\nx = 1\nreturn x\n```\n"))
    assert tangle.tangle(spec)["out.py"].splitlines()[1:] == [
        "def f():", "    # <<Body>>", "    x = 1", "    return x"]


def test_a_fragment_is_reused_by_a_later_chapter_in_another_file(tmp_path):
    """A fragment is the spec's, not its chapter's: chapter 15's rounded.py reuses chapter 5's
    stable steps by name rather than retyping them, each use spliced at its own indentation."""
    spec = write_spec(tmp_path, (
        "```python file=a.py\ndef f(x):\n    # <<Step>>\n    return y\n```\n"
        "```python fragment=\"Step\"\ny = 2 * x\n```\n"))
    (spec / "02.md").write_text("```python file=b.py\nclass B:\n    def g(self, x):\n"
                                "        # <<Step>>\n        return -y\n```\n")
    out = tangle.tangle(spec)
    assert out["a.py"].splitlines()[1:] == ["def f(x):", "    # <<Step>>", "    y = 2 * x",
                                            "    return y"]
    assert out["b.py"].splitlines()[1:] == ["class B:", "    def g(self, x):", "        # <<Step>>",
                                            "        y = 2 * x", "        return -y"]
    assert out["b.py"].startswith("# Tangled from spec/02.md by")


def test_blank_lines_where_blocks_meet_are_pep8s(tmp_path):
    # Blocks end and begin with blank lines of their own; joined, they must
    # come out as one blank line inside a class and two before a top-level def.
    spec = write_spec(tmp_path, (
        "```python file=out.py\nclass A:\n    x = 1\n\n\n```\n"
        "```python file=out.py\n\n    def f(self):\n        pass\n\n\n```\n"
        "```python file=out.py\n\n\ndef g():\n    pass\n```\n"))
    assert tangle.tangle(spec)["out.py"].splitlines()[1:] == [
        "class A:", "    x = 1", "", "    def f(self):", "        pass", "", "", "def g():",
        "    pass"]


@pytest.mark.parametrize("text, message", [
    ("```python file=a.py\n# <<Missing>>\n```\n", "never defined"),
    ("```python file=a.py\nx = 1\n```\n```python fragment=\"Spare\"\ny = 2\n```\n", "never used"),
    ("```python file=a.py\n# <<Loop>>\n```\n```python fragment=\"Loop\"\n# <<Loop>>\n```\n",
     "refers to itself"),
])
def test_inconsistent_specs_are_refused(tmp_path, text, message):
    with pytest.raises(tangle.TangleError, match=message):
        tangle.tangle(write_spec(tmp_path, text))

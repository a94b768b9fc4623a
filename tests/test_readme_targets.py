"""The README lists every make target, once, and no target the Makefile lacks.

The Makefile's `## ` comments are what `make help` prints; the README's
"Every target" table is the one place the spec and the README list them.
"""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def makefile_targets():
    return re.findall(r"^([a-z][a-z-]*):.*## ", (ROOT / "Makefile").read_text(), re.M)


def readme_targets(text):
    section = text.split("\n## Every target\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^\| `([a-z][a-z-]*)` \|", section, re.M)


def test_the_readme_lists_every_target_once():
    listed = readme_targets((ROOT / "README.md").read_text())
    assert len(listed) == len(set(listed)), f"listed twice: {sorted({t for t in listed if listed.count(t) > 1})}"
    assert sorted(listed) == sorted(makefile_targets())


def test_the_check_sees_a_missing_and_a_repeated_target():
    text = "\n## Every target\n\n| target | what |\n|---|---|\n| `test` | x |\n| `test` | y |\n"
    listed = readme_targets(text)
    assert listed == ["test", "test"] and sorted(listed) != sorted(makefile_targets())

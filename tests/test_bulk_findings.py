"""spec/14's bulk findings table is bench/bulk_findings.py's rendering of its JSON (the
numbers are generated, never pasted), and the JSON is of the runs the script makes."""
import json
from pathlib import Path

from bench import bulk_findings

ROOT = Path(__file__).resolve().parent.parent
START = "<!-- bulk findings table: python -m bench.bulk_findings --markdown -->\n"
END = "\n<!-- end of the bulk findings table -->"


def test_the_spec_table_is_the_json_rendered():
    data = json.loads(bulk_findings.JSON.read_text())
    text = (ROOT / "spec" / "14-findings.md").read_text()
    table = text.split(START, 1)[1].split(END, 1)[0]
    assert table == bulk_findings.markdown(data)


def test_the_json_holds_every_run_of_the_script():
    data = json.loads(bulk_findings.JSON.read_text())
    runs = [(r["family"], r["precision"], r["kernel"]) for r in data["runs"]]
    assert runs == list(bulk_findings.RUNS)
    for r in data["runs"]:
        share = bulk_findings.LAB_SHARE if r["kernel"].startswith("lab") else 1
        assert r["cases"] == data["count"] // share
        assert r["failures_per_million"] == 1e6 * r["failed"] / r["cases"]

"""Every interval is its formula: the committed intervals against spec/13's bounds recomputed
from exact values (tests/interval_audit.py, none of the generator's code on its path).

make test audits a fixed sample of each operation's cases (one id in SAMPLE); the `slow`
mark (make check-vectors, through make check-schema) audits every case.  The factor an
interval may exceed its bound by, and why, is in interval_audit's docstring.
"""
import copy
import functools
import json
import zlib

import pytest

import interval_audit
from interval_audit import VECTORS, Audit, audit

SAMPLE = 12        # one case in SAMPLE, chosen by a hash of its id (the same every run)

# Failures the audit finds and the generator does not yet fix, each with its reason (none
# today).  The full audit must find exactly these: one fixed, or one more, and this is wrong.
KNOWN = set()


def sampled(case_id):
    return zlib.crc32(case_id.encode()) % SAMPLE == 0


def failing_ids(result):
    return {line.split()[0] for line in result.failures}


@pytest.mark.parametrize("operation", sorted(interval_audit.OPERATIONS))
def test_a_sample_of_the_intervals_holds_the_formula(operation):
    result = audit(operations={operation: interval_audit.OPERATIONS[operation]}, select=sampled)
    assert result.checked > 100
    assert failing_ids(result) <= KNOWN, "\n".join(result.failures[:20])


@pytest.mark.slow
def test_every_interval_holds_the_formula():
    result = audit()
    assert failing_ids(result) == KNOWN, "\n".join(result.failures[:40])


@functools.lru_cache(maxsize=None)
def _document(operation):
    return json.loads((VECTORS / f"{operation}.json").read_text())


def _case(case_id):
    operation = case_id.split("/")[0]
    doc = _document(operation)
    model = doc["tolerance_model"]
    K = interval_audit.F(model["K"])
    us = {p: interval_audit.F(u) for p, u in model["u"].items()}
    case = copy.deepcopy(next(c for c in doc["cases"] if c["id"] == case_id))
    return interval_audit.OPERATIONS[operation], case, K, us


def _failures(check, case, K, us):
    result = Audit()
    check(result, case, K, us)
    return result.failures


def test_the_audit_fails_the_defects_issue_18_found():
    """Each kind of defect the committed files had, put back into a committed case, fails."""
    # swapped: a count-2 outcome's intervals in the wrong order (merged-roots/0001, binary32)
    check, case, K, us = _case("sphere/merged-roots/0001")
    assert not _failures(check, case, K, us)
    bad = copy.deepcopy(case)
    two = next(o for o in bad["results"]["binary32"] if o["count"] == 2)
    two["t"].reverse()
    assert _failures(check, bad, K, us)
    # narrow: the near-tangent interval 0.1 % short (grazing/0095, binary64)
    check, case, K, us = _case("sphere/grazing/0095")
    assert not _failures(check, case, K, us)
    bad = copy.deepcopy(case)
    for o in bad["results"]["binary64"]:
        for iv in o["t"]:
            lo, hi = iv
            iv[:] = [lo + (hi - lo) * 0.0005, hi - (hi - lo) * 0.0005]
    assert _failures(check, bad, K, us)
    # overflowed: [0, largest finite] for a root at 1e308 (range-binary64/0100)
    check, case, K, us = _case("sphere/range-binary64/0100")
    assert not _failures(check, case, K, us)
    bad = copy.deepcopy(case)
    bad["results"]["binary64"][0]["t"] = [[0.0, 1.7976931348623157e308]]
    assert _failures(check, bad, K, us)
    # too wide: n_0 = 0.6 accepted in [0.28, 0.92] (normal_at/pythagorean/0002, binary32)
    check, case, K, us = _case("normal_at/pythagorean/0002")
    assert not _failures(check, case, K, us)
    bad = copy.deepcopy(case)
    bad["results"]["binary32"][0]["normal"][0] = [0.28, 0.92]
    assert _failures(check, bad, K, us)

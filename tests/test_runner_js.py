"""The lab's classes in JavaScript (conformance/clients/js) through the runner.

Skipped, with the reason, where `node` is missing.  The client's own tests
(node --test) run from here; its hex-float parser is checked against
CPython's float.fromhex, an independent parser that rounds correctly; the
driver must pass every binary64 case as the command a user types grades it,
and answer exactly what the reference answers (the two share no code).
"""
import math
import random
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import pytest

import runner_vectors
from conformance import suite as vectors
from conformance.runner import session

ROOT = Path(__file__).resolve().parent.parent
CLIENT = ROOT / "conformance" / "clients" / "js"
DRIVER = CLIENT / "driver.js"


@pytest.fixture(scope="module")
def node():
    found = shutil.which("node")
    if found is None:
        pytest.skip("node is not installed: the JavaScript client cannot run (https://nodejs.org)")
    return found


def test_the_clients_own_tests_pass(node):
    """frexp/ldexp, copysign, the product's error, the hex-float parser's ties, the length, the errors."""
    done = subprocess.run([node, "--test", str(CLIENT / "test.js")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr
    passed = re.search(r"^# pass (\d+)$", done.stdout, re.M)
    assert passed and int(passed.group(1)) >= 8, done.stdout[-2000:]   # they ran, not zero of them
    assert "ok 5 - the hex-float parser rounds once, to nearest-even, subnormals included" in done.stdout


def _parsed_by_node(node, words):
    """What numbers.parseNumber reads each word as, written back with the driver's own show()."""
    script = ("const {parseNumber} = require(process.argv[1] + '/numbers.js');\n"
              "const {show} = require(process.argv[1] + '/driver.js');\n"
              "const words = require('node:fs').readFileSync(0, 'utf8').split('\\n').filter(w => w);\n"
              "process.stdout.write(words.map(w => show(parseNumber(w))).join('\\n') + '\\n');\n")
    done = subprocess.run([node, "-e", script, str(CLIENT)], input="\n".join(words) + "\n",
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return [float(w).hex() for w in done.stdout.split()]   # float() reads the shortest form (and Infinity) exactly


def _fromhex(word):
    """float.fromhex(word).hex(), with strtod's infinity where fromhex refuses an overflow."""
    try:
        return float.fromhex(word).hex()
    except OverflowError:
        return "-inf" if word.startswith("-") else "inf"


def test_the_hex_float_parser_agrees_with_float_fromhex(node):
    rng = random.Random(19)
    patterns = [struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0] for _ in range(20000)]
    words = [x.hex() for x in patterns if math.isfinite(x)]
    words += [f"0x{0 if i % 3 else 1}.{rng.getrandbits(4 * 20):020x}p{rng.randint(-1100, 1030):+d}"
              for i in range(20000)]   # 80 bits of digits: every one rounds, ties and sticky bits included
    words += [f"0x{rng.getrandbits(60):x}p{rng.randint(-1200, -1000):+d}" for _ in range(5000)]   # subnormals
    expected = [_fromhex(w) for w in words]
    got = _parsed_by_node(node, words)
    differ = [(w, g, e) for w, g, e in zip(words, got, expected) if g != e]
    assert len(got) == len(words) and not differ, differ[:10]


def test_the_driver_answers_bad_inputs_with_error_and_reports_unreadable_lines(node):
    lines = (vectors.FLAT_HEADER + "\n"
             "sphere a 1 0 0 0 1 0 0 2 0 0 -1\n"          # radius < 0: the Sphere refuses it
             "plane b 1 0 0 0 1 0 0 0 0 0 1\n"            # zero normal
             "point_at c 1 0 0 0 1 0 0 -0x1p+0\n"         # t < 0
             "sphere d 1 0 0 0 0 0 0 2 0 0 1\n"           # zero direction
             "sphere e 1 0 0 0 1 0 0 2 0 0 zero\n"        # not a number: no answer
             "sphere f 1 0 0 0 1 0 0 2 0 0 inf\n"         # infinite radius
             "scene g 1 0 0 0 0 0 1 2 sphere 0 5 0 1 sphere 0 0 5 1\n"
             "scene h 1 0 0 0 1 0 0 1 cone 0 0 0 1\n"     # unknown object: no answer
             "point_at i 0 -0x0p+0 0 0 -0x1p+0 0 0 0x0p+0\n")   # -0 + -1 * 0 is -0, written as -0
    done = subprocess.run([node, str(DRIVER)], input=lines, capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["a error", "b error", "c error", "d error", "f error",
                                        "g 1 4 0 0 -1", "i -0 0 0"]
    assert "'zero' is not a number" in done.stderr and "unknown object 'cone'" in done.stderr


def test_the_driver_passes_every_binary64_case(node):
    """As a user runs it: the runner's command line, the committed vectors."""
    done = subprocess.run([sys.executable, "-m", "conformance", "run", "--precision", "binary64", "--",
                           node, str(DRIVER)], cwd=ROOT, capture_output=True, text=True, timeout=600)
    # A failure here is a finding about the formulas, the parser or the tolerances: never loosen to pass.
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert re.search(r"^PASS: \d+ passed, \d+ acceptable, 0 failed\.$", done.stdout, re.M), done.stdout[-2000:]


def test_the_answers_are_the_references_bit_for_bit(node, committed_suite, reference_answers):
    cases = committed_suite.select("binary64")
    done = subprocess.run([node, str(DRIVER)], input=session.feed_text(cases), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    answered, differ = runner_vectors.bit_differences(done.stdout, cases, reference_answers, "js")
    assert answered == len(cases) and not differ, (len(differ), differ[:10])

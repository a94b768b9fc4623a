"""The bulk checker's lines (conformance/bulk/lines.py) are the exact generator's own."""
import pytest

pytest.importorskip("numpy")

from conformance.bulk import columns, lines          # noqa: E402
from conformance.generator import fresh             # noqa: E402


@pytest.mark.parametrize("family", ["sphere/random", "sphere/range-binary64", "plane/random",
                                    "plane/range-binary64", "scene/room", "scene/nested-spheres"])
def test_each_line_is_the_generators_flat_line(family):
    precision = "binary64"
    serials = range(1, 201)
    cols = columns.fresh_columns(family, 5, serials, precision)
    want = [fresh.case_object(fresh.FRESH[family], 5, s).line for s in serials]
    assert lines.case_lines(cols) == want

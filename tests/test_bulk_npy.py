"""conformance/bulk/npy.py: numpy's .npy format written and read with the standard library,
checked against numpy itself (numpy.save and numpy.load), and its errors."""
import math
import struct
from array import array

import numpy as np
import pytest

from conformance.bulk import npy

NUMBERS = [1.5, -0.0, 0.0, math.inf, -math.inf, 2.0 ** -1074, 1.7976931348623157e308, 0.1]
INTEGERS = [0, -1, 2 ** 63 - 1, -2 ** 63, 42]


@pytest.mark.parametrize("length", [0, 1, 7, 1000])
def test_numpy_loads_what_it_writes_and_the_bytes_are_numpys(tmp_path, length):
    numbers = array("d", (NUMBERS * 200)[:length])
    integers = array("q", (INTEGERS * 300)[:length])
    for values, dtype in ((numbers, np.float64), (integers, np.int64)):
        ours, theirs = tmp_path / "ours.npy", tmp_path / "theirs.npy"
        npy.write(ours, values)
        loaded = np.load(ours)
        assert loaded.dtype == dtype and loaded.shape == (length,)
        assert loaded.tobytes() == values.tobytes()
        np.save(theirs, np.array(values, dtype=dtype))
        assert ours.read_bytes() == theirs.read_bytes()      # numpy's own header, padding and all


def test_the_header_is_padded_to_64_bytes_and_ends_in_a_newline():
    for length in (0, 9, 10 ** 12):
        head = npy.header("<f8", length)
        assert len(head) % 64 == 0 and head.endswith(b"\n")
        assert head[:8] == b"\x93NUMPY\x01\x00"
        assert struct.unpack("<H", head[8:10])[0] == len(head) - 10


def test_it_reads_what_numpy_saves(tmp_path):
    path = tmp_path / "a.npy"
    np.save(path, np.array(NUMBERS + [math.nan]))
    values = npy.read(path, descr="<f8", length=len(NUMBERS) + 1)
    assert values.typecode == "d" and list(values[:-1]) == NUMBERS and math.isnan(values[-1])
    assert [math.copysign(1, v) for v in values[1:3]] == [-1, 1]
    np.save(path, np.array(INTEGERS, dtype=np.int64))
    assert list(npy.read(path)) == INTEGERS
    loaded = npy.read_numpy(path, descr="<i8")
    assert loaded.dtype == np.int64 and loaded.tolist() == INTEGERS and loaded.flags.writeable


def test_numpy_arrays_in_and_out(tmp_path):
    path = tmp_path / "a.npy"
    strided = np.arange(20, dtype=np.float64)[::2]            # not contiguous: written as values
    npy.write(path, strided)
    assert npy.read_numpy(path).tolist() == strided.tolist()
    npy.write(path, np.array([3, 4], dtype=np.int32))          # any integer type, stored as int64
    assert np.load(path).dtype == np.int64 and npy.read(path).tolist() == [3, 4]
    npy.write(path, np.array([1, 2], dtype=np.float32))        # stored as binary64, exactly
    assert np.load(path).dtype == np.float64
    npy.write(path, bytes(array("d", [2.5])), descr="<f8")
    assert np.load(path).tolist() == [2.5]


def test_the_reader_takes_numpys_version_2_headers(tmp_path):
    path = tmp_path / "v2.npy"
    with open(path, "wb") as f:
        np.lib.format.write_array(f, np.array([1.0, 2.0]), version=(2, 0))
    assert list(npy.read(path)) == [1.0, 2.0]


@pytest.mark.parametrize("content, message", [
    (b"hello, world", "is not a .npy file"),
    (b"", "is not a .npy file"),
    (b"\x93NUMPY\x04\x00\x10\x00", "version 4.0"),
    (b"\x93NUMPY\x01\x00\x40\x00{'descr'", "header is cut short"),
    (b"\x93NUMPY\x01\x00\x06\x00[1, 2]", "exactly the keys"),
    (b"\x93NUMPY\x01\x00\x06\x00{{{{{{", "not a Python dict literal"),
])
def test_a_file_that_is_not_npy_is_named_and_said(tmp_path, content, message):
    path = tmp_path / "bad.npy"
    path.write_bytes(content)
    with pytest.raises(npy.NpyError, match=message) as caught:
        npy.read(path)
    assert str(path) in str(caught.value)


def test_the_wrong_dtype_shape_or_length_is_said(tmp_path):
    path = tmp_path / "a.npy"
    np.save(path, np.zeros(3, dtype=np.float32))
    with pytest.raises(npy.NpyError, match="'<f4' values"):
        npy.read(path)
    np.save(path, np.zeros(3, dtype=">f8"))
    with pytest.raises(npy.NpyError, match="'>f8' values"):
        npy.read_numpy(path)
    np.save(path, np.zeros((2, 3)))
    with pytest.raises(npy.NpyError, match=r"shape \(2, 3\); a bulk column is 1-D"):
        npy.read(path)
    np.save(path, np.zeros(3))
    with pytest.raises(npy.NpyError, match="holds '<f8' values, not '<i8'"):
        npy.read(path, descr="<i8")
    with pytest.raises(npy.NpyError, match="holds 3 values, not 4"):
        npy.read_numpy(path, length=4)
    path.write_bytes(path.read_bytes()[:-1])
    with pytest.raises(npy.NpyError, match="says 3 values, the file holds only 23 bytes"):
        npy.read(path)
    path.write_bytes(npy.header("<f8", 1) + bytes(9))
    with pytest.raises(npy.NpyError, match="holds more than 8 bytes"):
        npy.read(path)


def test_the_writer_refuses_what_a_bulk_column_cannot_be(tmp_path):
    path = tmp_path / "a.npy"
    for values, message in ((array("f", [1.0]), "typecode 'f'"),
                            (np.zeros((2, 2)), "1-D"),
                            (np.array(["a"]), "dtype <U1"),
                            (np.array([2 ** 64 - 1], dtype=np.uint64), "int64 cannot hold"),
                            (b"1234567", None)):
        with pytest.raises(ValueError, match=message):
            npy.write(path, values)
    with pytest.raises(ValueError, match="not a whole number"):
        npy.write(path, b"1234567", descr="<f8")
    with pytest.raises(ValueError, match="'<f4'"):
        npy.header("<f4", 1)


def test_writing_and_reading_needs_no_numpy(tmp_path):
    """The module is standard library only: with numpy unimportable it writes and reads a
    column, which numpy (here) loads as written."""
    import subprocess
    import sys
    from pathlib import Path
    path = tmp_path / "a.npy"
    code = ("import sys; sys.modules['numpy'] = None\n"
            "from array import array\n"
            "from conformance.bulk import npy\n"
            f"npy.write({str(path)!r}, array('q', [5, -6, 7]))\n"
            f"assert list(npy.read({str(path)!r}, descr='<i8', length=3)) == [5, -6, 7]\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parent.parent)
    assert done.returncode == 0, done.stderr
    assert np.load(path).tolist() == [5, -6, 7]

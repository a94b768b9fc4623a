"""numpy's .npy file format, version 1.0, for the bulk files' columns (spec/09, "Bulk files").

The format is numpy's documented one (numpy.lib.format, "NEP 1"): the magic
string b"\\x93NUMPY", the version (1, 0), a little-endian uint16 header length,
then an ASCII header -- a Python dict literal with 'descr', 'fortran_order' and
'shape' -- padded with spaces and ended with a newline so that the data starts
at a multiple of 64 bytes, then the values.  The bulk files hold 1-D arrays of
two types only: '<f8' (little-endian binary64) and '<i8' (little-endian int64),
which C++, Rust, Julia and Go readers all take.

Standard library only: `write` takes an array.array ('d' or 'q'), a bytes-like
object with its `descr`, or a numpy array; `read` gives an array.array, and
`read_numpy` a numpy array when numpy is present.  The reader also takes the
versions 2.0 and 3.0 numpy writes for headers past 64 KiB, and checks what the
bulk files need: the type, one dimension, the length, the file's size.
"""
import ast
import struct
import sys
from array import array

MAGIC = b"\x93NUMPY"
ALIGNMENT = 64          # numpy pads the header so the data starts at a multiple of this
DESCRS = {"<f8": "d", "<i8": "q"}
"""The two types the bulk files hold: numpy's descr -> array.array's typecode."""
TYPECODES = {code: descr for descr, code in DESCRS.items()}
ITEMSIZE = 8


class NpyError(ValueError):
    """A file that is not a .npy file the bulk files can hold, or not the one expected; the
    message names the file."""


def header(descr, length):
    """The version 1.0 header of a 1-D array of `length` values of `descr` ('<f8' or '<i8'),
    padded so that the data starts at a multiple of 64 bytes."""
    if descr not in DESCRS:
        raise ValueError(f"descr {descr!r}: the bulk files hold '<f8' or '<i8' arrays")
    text = f"{{'descr': '{descr}', 'fortran_order': False, 'shape': ({int(length)},), }}"
    start = len(MAGIC) + 2 + 2
    padding = -(start + len(text) + 1) % ALIGNMENT
    text = text + " " * padding + "\n"
    return MAGIC + bytes((1, 0)) + struct.pack("<H", len(text)) + text.encode("latin-1")


def _bytes_of(values, descr):
    """(descr, length, little-endian bytes-like) of `values`."""
    if isinstance(values, array):
        if values.typecode not in TYPECODES or values.itemsize != ITEMSIZE:
            raise ValueError(f"an array.array of typecode {values.typecode!r}: the bulk files "
                             f"hold 'd' (binary64) or 'q' (int64) arrays")
        if descr is not None and descr != TYPECODES[values.typecode]:
            raise ValueError(f"an array.array {values.typecode!r} written as {descr!r}")
        if sys.byteorder == "big":
            values = array(values.typecode, values)
            values.byteswap()
        return TYPECODES[values.typecode], len(values), memoryview(values).cast("B")
    if hasattr(values, "dtype") and hasattr(values, "ndim"):      # a numpy array
        import numpy as np
        if values.ndim != 1:
            raise ValueError(f"an array of shape {values.shape}: the bulk files hold 1-D arrays")
        kind = {"f": "<f8", "i": "<i8", "u": "<i8", "b": "<i8"}.get(values.dtype.kind)
        if kind is None or (descr is not None and descr != kind):
            raise ValueError(f"an array of dtype {values.dtype} written as {descr or 'a .npy column'}: "
                             f"the bulk files hold float64 ('<f8') or int64 ('<i8') arrays")
        converted = np.ascontiguousarray(values, dtype=kind)
        if values.dtype.kind != "f" and not np.array_equal(converted, values):
            raise ValueError(f"an array of dtype {values.dtype} whose values int64 cannot hold")
        return kind, len(converted), memoryview(converted).cast("B")
    if descr is None:
        raise ValueError("bytes need their descr ('<f8' or '<i8') to be written as a .npy file")
    data = memoryview(values).cast("B")
    if len(data) % ITEMSIZE:
        raise ValueError(f"{len(data)} bytes are not a whole number of {ITEMSIZE}-byte values")
    return descr, len(data) // ITEMSIZE, data


def write(path, values, descr=None):
    """Write `values` as a 1-D .npy file at `path` (a new file: the bulk files' directories are
    written whole into a temporary directory, then renamed): an array.array 'd' or 'q', a numpy
    array (stored as float64 or int64), or little-endian bytes of `descr`."""
    descr, length, data = _bytes_of(values, descr)
    with open(path, "wb") as f:
        f.write(header(descr, length))
        f.write(data)


def read_header(f, name, want_descr=None):
    """(descr, length) of the open .npy file `f` (named `name` in errors), left at its data;
    `want_descr`, if given, is the descr it must have."""
    start = f.read(len(MAGIC) + 2)
    if len(start) < len(MAGIC) + 2 or start[:len(MAGIC)] != MAGIC:
        raise NpyError(f"{name} is not a .npy file (it does not start with numpy's magic "
                       f"string \\x93NUMPY)")
    version = tuple(start[len(MAGIC):])
    if version not in ((1, 0), (2, 0), (3, 0)):
        raise NpyError(f"{name}: .npy version {version[0]}.{version[1]}, not 1.0, 2.0 or 3.0")
    size_format = "<H" if version == (1, 0) else "<I"
    raw = f.read(struct.calcsize(size_format))
    if len(raw) != struct.calcsize(size_format):
        raise NpyError(f"{name}: the .npy header is cut short")
    size = struct.unpack(size_format, raw)[0]
    text = f.read(size)
    if len(text) != size:
        raise NpyError(f"{name}: the .npy header is cut short ({len(text)} of {size} bytes)")
    try:
        fields = ast.literal_eval(text.decode("utf-8" if version == (3, 0) else "latin-1"))
    except (ValueError, SyntaxError, UnicodeDecodeError):
        raise NpyError(f"{name}: the .npy header is not a Python dict literal") from None
    if not isinstance(fields, dict) or set(fields) != {"descr", "fortran_order", "shape"}:
        raise NpyError(f"{name}: the .npy header does not have exactly the keys 'descr', "
                       f"'fortran_order' and 'shape'")
    descr, shape = fields["descr"], fields["shape"]
    if want_descr is not None and descr != want_descr:
        raise NpyError(f"{name} holds {descr!r} values, not {want_descr!r} "
                       f"({'int64' if want_descr == '<i8' else 'float64'})")
    if descr not in DESCRS:
        raise NpyError(f"{name} holds {descr!r} values; a bulk column is little-endian float64 "
                       f"('<f8') or int64 ('<i8')")
    if (not isinstance(shape, tuple) or len(shape) != 1 or not isinstance(shape[0], int)
            or shape[0] < 0):
        raise NpyError(f"{name} holds an array of shape {shape}; a bulk column is 1-D, shape (N,)")
    return descr, shape[0]


def _checked(name, length, want_length):
    if want_length is not None and length != want_length:
        raise NpyError(f"{name} holds {length} values, not {want_length}")


def _data(f, name, length):
    """The `length` values' bytes (a bytearray: numpy arrays over it are writable)."""
    data = bytearray(length * ITEMSIZE)
    got = f.readinto(data)
    if got != len(data) or f.read(1):
        what = f"only {got} bytes of" if got != len(data) else "more than"
        raise NpyError(f"{name}: the header says {length} values, the file holds {what} "
                       f"{len(data)} bytes of data")
    return data


def read(path, descr=None, length=None):
    """The 1-D array in the .npy file `path` as an array.array ('d' for '<f8', 'q' for '<i8');
    `descr` and `length`, if given, are what it must hold (else NpyError, naming the file)."""
    with open(path, "rb") as f:
        found, n = read_header(f, path, descr)
        _checked(path, n, length)
        values = array(DESCRS[found])
        values.frombytes(_data(f, path, n))
    if sys.byteorder == "big":
        values.byteswap()
    return values


def read_numpy(path, descr=None, length=None):
    """The 1-D array in the .npy file `path` as a numpy array (float64 or int64), checked as
    `read` checks it."""
    import numpy as np
    with open(path, "rb") as f:
        found, n = read_header(f, path, descr)
        _checked(path, n, length)
        return np.frombuffer(_data(f, path, n), dtype=found).astype(found[1:], copy=False)

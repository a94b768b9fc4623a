"""Writing a file so that an interrupted run leaves the old one intact."""
import os
import tempfile
from pathlib import Path


def write_atomically(path, text):
    """Write `text` to `path` through a temporary file beside it and one rename.

    The rename is atomic on POSIX, so a reader (or a run killed half-way)
    sees the old file or the new one, never a part of either.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise

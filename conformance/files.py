"""Writing a file so that an interrupted run leaves the old one intact."""
import os
import tempfile
from pathlib import Path


def write_atomically(path, text, make_parents=True):
    """Write `text` to `path` through a temporary file beside it and one rename.

    The rename is atomic on POSIX, so a reader (or a run killed half-way)
    sees the old file or the new one, never a part of either.  The file is
    readable by all (0644), as a file written directly would be; an OSError
    names `path`, not the temporary file.  `make_parents=False`: a missing
    directory is an error (a user's typo), not a new tree.
    """
    path = Path(path)
    if make_parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        os.unlink(tmp)
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    except BaseException:
        os.unlink(tmp)
        raise

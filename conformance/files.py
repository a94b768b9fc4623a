"""Writing a file so that an interrupted run leaves the old one intact."""
import os
import shutil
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


def write_directory_atomically(path, fill, replaceable):
    """Write the directory `path` whole: `fill(tmp)` writes its files into a temporary
    directory beside it, which is then renamed to `path`.

    A reader sees the old directory, the new one or (for a moment, while an old one is
    swapped out) none, never a mixture; a run killed half-way leaves the old one and a
    hidden temporary directory.  An existing `path` is replaced only if `replaceable(path)`
    says it is one this writer wrote (never a user's other files); else FileExistsError.
    """
    path = Path(path)
    if path.exists() and not (path.is_dir() and replaceable(path)):
        raise FileExistsError(f"{path} exists and is not a directory this command wrote; "
                              f"give a new directory")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        fill(tmp)
        for p in (tmp, *tmp.rglob("*")):        # readable by all, as files written directly are
            os.chmod(p, 0o755 if p.is_dir() else 0o644)
        if path.exists():
            old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.old."))
            os.replace(path, old / path.name)
            os.replace(tmp, path)
            shutil.rmtree(old)
        else:
            os.replace(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise

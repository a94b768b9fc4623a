"""make dist: the release files, byte for byte the same on every run.

    python -m tools.dist [--out dist]

writes, for the version in conformance/__init__.py:

* scenery-V-py3-none-any.whl and scenery-V.tar.gz — the wheel and the sdist,
  built by hatchling (pyproject.toml), offline, from this checkout;
* scenery-V.pyz — one file for a student: the wheel's `scenery` package and
  a `__main__.py`, runnable with a plain `python3 scenery-V.pyz run ...`;
* scenery-vectors-V.tar.gz — the vectors, the schema and the CHANGELOG, for an
  implementation in another language;
* SHA256SUMS — `sha256sum -c SHA256SUMS` checks the four.

Each of the four carries LICENSE (the wheel in its dist-info/licenses/).

Every timestamp is SOURCE_DATE_EPOCH (fixed below), every archive member is
written in name order with fixed modes and owners, so two runs, on any
machine, give the same bytes: with --check it builds everything a second
time in a scratch directory and fails unless the SHA256SUMS agree.

It needs the standard library and hatchling, nothing else: `make dist` runs it
in a small environment of its own (README.md, "Dependencies").
"""
import argparse
import gzip
import hashlib
import io
import os
import subprocess
import sys
import tarfile
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCE_DATE_EPOCH = 1580601600   # hatchling's own default (2020-02-02), set explicitly
ZIPAPP_MAIN = '''\
"""scenery's checker as one file: python3 scenery-{version}.pyz --help"""
import sys

from scenery.runner.cli import console

console(prog="python3 " + sys.argv[0])    # as typed: the commands it prints then work as they are
'''


def version():
    """The distribution's version (the suite's), read the way hatchling reads it."""
    namespace = {}
    exec((ROOT / "conformance" / "__init__.py").read_text(), namespace)
    return namespace["__version__"]


def hatchling_build(out, *targets):
    """hatchling's builds of this checkout (`targets`: 'wheel', 'sdist') into `out`, offline."""
    env = {**os.environ, "SOURCE_DATE_EPOCH": str(SOURCE_DATE_EPOCH)}
    chosen = [arg for target in targets for arg in ("-t", target)]
    done = subprocess.run([sys.executable, "-m", "hatchling", "build", *chosen, "-d", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"hatchling build failed:\n{done.stdout}{done.stderr}")


def wheel_path(out):
    return out / f"scenery-{version()}-py3-none-any.whl"


def zipapp_path(out):
    return out / f"scenery-{version()}.pyz"


def zip_member(name):
    """A ZipInfo at the fixed time, an ordinary readable file."""
    info = zipfile.ZipInfo(name, date_time=time.gmtime(SOURCE_DATE_EPOCH)[:6])
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    return info


def write_zipapp(wheel, path):
    """The zipapp: the wheel's scenery/ tree (not its dist-info), LICENSE and a __main__.py."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(wheel) as source, zipfile.ZipFile(buffer, "w") as target:
        members = {"__main__.py": ZIPAPP_MAIN.format(version=version()).encode(),
                   "LICENSE": (ROOT / "LICENSE").read_bytes()}
        for name in source.namelist():
            if name.startswith("scenery/"):
                members[name] = source.read(name)
        for name in sorted(members):
            target.writestr(zip_member(name), members[name])
    path.write_bytes(b"#!/usr/bin/env python3\n" + buffer.getvalue())
    path.chmod(0o755)


def write_vectors_archive(path):
    """scenery-vectors-V.tar.gz: vectors/, schema/, CHANGELOG.md and LICENSE under one folder."""
    top = path.name.removesuffix(".tar.gz")
    files = {f"vectors/{p.name}": p for p in (ROOT / "conformance" / "vectors").iterdir()}
    files |= {f"schema/{p.name}": p for p in (ROOT / "conformance" / "schema").iterdir()}
    files["CHANGELOG.md"] = ROOT / "CHANGELOG.md"
    files["LICENSE"] = ROOT / "LICENSE"
    buffer = io.BytesIO()
    # gzip's own header carries a time and a file name: zero and empty.
    with gzip.GzipFile(fileobj=buffer, mode="wb", mtime=0, filename="") as packed, \
            tarfile.open(fileobj=packed, mode="w", format=tarfile.PAX_FORMAT) as tar:
        for name in sorted(files):
            data = files[name].read_bytes()
            info = tarfile.TarInfo(f"{top}/{name}")
            info.size, info.mtime, info.mode = len(data), SOURCE_DATE_EPOCH, 0o644
            info.uid = info.gid = 0
            info.uname = info.gname = ""
            tar.addfile(info, io.BytesIO(data))
    path.write_bytes(buffer.getvalue())


def sums(paths):
    """SHA256SUMS's text for `paths`."""
    return "".join(f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.name}\n" for p in sorted(paths))


def build(out):
    """Every release file into `out`, SHA256SUMS last: the paths written."""
    out.mkdir(parents=True, exist_ok=True)
    hatchling_build(out, "wheel", "sdist")
    write_zipapp(wheel_path(out), zipapp_path(out))
    vectors = out / f"scenery-vectors-{version()}.tar.gz"
    write_vectors_archive(vectors)
    made = [wheel_path(out), out / f"scenery-{version()}.tar.gz", zipapp_path(out), vectors]
    (out / "SHA256SUMS").write_text(sums(made))
    return made + [out / "SHA256SUMS"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "dist", help="where to write (default: dist/)")
    parser.add_argument("--check", action="store_true",
                        help="build it all again in a scratch directory and fail unless the bytes agree")
    args = parser.parse_args(argv)
    out = args.out.resolve()
    for p in build(out):
        print(f"wrote {p} ({p.stat().st_size:,} bytes)")
    if args.check:
        with tempfile.TemporaryDirectory() as scratch:
            build(Path(scratch))
            again = (Path(scratch) / "SHA256SUMS").read_text()
        if again != (out / "SHA256SUMS").read_text():
            print("error: a second build differs from the first:\n" + again, file=sys.stderr)
            return 1
        print("a second build is byte-identical (SHA256SUMS agree)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

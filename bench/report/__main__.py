"""python -m bench.report [--publish]: figures and tables from build/bench/."""
import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from conformance.files import write_atomically
from . import figures, tables

BENCH = Path("build/bench")
OUT = Path("build/report")
PUBLISHED = Path("spec/figures/numerics")
FILES = ["speed_error.svg", "distance.svg", "picture.svg", "growth.svg", "tables.md"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m bench.report", description=(
        "Write the speed-against-error figures and tables to build/report/ from "
        "build/bench/ (run `python -m bench.run` and `python -m bench.sweeps` first, or "
        "`make report`, which does all three)."))
    parser.add_argument("--bench", type=Path, default=BENCH, help=f"input (default {BENCH})")
    parser.add_argument("--out", type=Path, default=OUT, help=f"output (default {OUT})")
    parser.add_argument("--publish", action="store_true",
                        help=f"also copy the outputs to {PUBLISHED}/ (committed: the "
                             "snapshot spec/12-numerics.md embeds)")
    args = parser.parse_args(argv)
    try:
        results = json.loads((args.bench / "results.json").read_text())
        sweeps = json.loads((args.bench / "sweeps.json").read_text())
        images = dict(np.load(args.bench / "picture.npz"))
    except FileNotFoundError as e:
        sys.exit(f"error: {e.filename} is missing: run `python -m bench.run` and "
                 "`python -m bench.sweeps` (or `make report`) first")
    if (args.bench / "generator.json").exists():    # the generator's goal (bench.generator)
        generator = json.loads((args.bench / "generator.json").read_text())
        results = {**results, "goals": results.get("goals", []) + generator.get("goals", [])}
    args.out.mkdir(parents=True, exist_ok=True)
    figures.speed_error(results, args.out / "speed_error.svg")
    figures.distance(sweeps, args.out / "distance.svg")
    figures.picture(images, sweeps.get("picture_distance", 2e3), args.out / "picture.svg")
    figures.growth(sweeps, args.out / "growth.svg")
    try:
        profile = json.loads((args.bench / "profile.json").read_text())
    except FileNotFoundError:
        profile = None
    write_atomically(args.out / "tables.md", tables.document(results, profile))
    print(f"wrote {', '.join(FILES)} to {args.out}/")
    if args.publish:
        PUBLISHED.mkdir(parents=True, exist_ok=True)
        for name in FILES:
            shutil.copyfile(args.out / name, PUBLISHED / name)
        print(f"published them to {PUBLISHED}/")


if __name__ == "__main__":
    main()

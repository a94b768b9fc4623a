"""python -m conformance.variants.client NAME: a mutant of the reference behind the answer protocol.

    python -m conformance run --precision binary32 -- python -m conformance.variants.client --precision binary32 tie-last-wins
"""
import argparse
import sys

from ..clients.python.__main__ import serve
from ..precision import NAMES
from . import MUTANTS


def main(argv=None):
    top = argparse.ArgumentParser(
        prog="python -m conformance.variants.client",
        description="Answer scenery's flat cases (stdin) with a deliberately wrong variant of the "
                    "reference (stdout), compiled for a precision.",
        epilog="mutants: " + "; ".join(f"{m.name}: {m.description}" for m in MUTANTS.values()))
    top.add_argument("--precision", default="binary64", choices=NAMES)
    top.add_argument("mutant", choices=sorted(MUTANTS), metavar="NAME", help="the mutant (see below)")
    args = top.parse_args(argv)
    return serve(MUTANTS[args.mutant].build(args.precision).answer)


if __name__ == "__main__":
    sys.exit(main())

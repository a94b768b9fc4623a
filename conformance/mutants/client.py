"""python -m conformance.mutants.client NAME: a mutant of the reference behind the answer protocol.

    python -m conformance run --precision binary64 -- python -m conformance.mutants.client tie-last-wins
"""
import argparse
import sys

from ..clients.python.__main__ import serve
from . import MUTANTS


def main(argv=None):
    top = argparse.ArgumentParser(
        prog="python -m conformance.mutants.client",
        description="Answer scenery's flat cases (stdin) with a deliberately wrong variant of the "
                    "reference (stdout), in binary64.",
        epilog="mutants: " + "; ".join(f"{m.name}: {m.description}" for m in MUTANTS.values()))
    top.add_argument("mutant", choices=sorted(MUTANTS), metavar="NAME", help="the mutant (see below)")
    args = top.parse_args(argv)
    return serve(MUTANTS[args.mutant].kit())


if __name__ == "__main__":
    sys.exit(main())

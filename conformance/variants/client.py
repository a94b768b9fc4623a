"""python -m conformance.variants.client NAME: a variant of the reference behind the answer protocol.

    python -m conformance run --precision binary32 -- python -m conformance.variants.client --precision binary32 tie-last-wins
    python -m conformance run --precision binary64 -- python -m conformance.variants.client origin-shift
"""
import argparse
import sys

from ..clients.python.__main__ import serve
from ..precision import NAMES
from . import FORMULATIONS, MUTANTS


def main(argv=None):
    variants = {**MUTANTS, **FORMULATIONS}
    top = argparse.ArgumentParser(
        prog="python -m conformance.variants.client",
        description="Answer scenery's flat cases (stdin) with a variant of the reference (stdout), "
                    "compiled for a precision: a mistake (must fail) or a correct formulation (must pass).",
        epilog="mutants: " + "; ".join(f"{m.name}: {m.description}" for m in MUTANTS.values())
               + ".  formulations: " + "; ".join(f"{f.name}: {f.description}" for f in FORMULATIONS.values()))
    top.add_argument("--precision", default="binary64", choices=NAMES)
    top.add_argument("variant", choices=sorted(variants), metavar="NAME", help="the variant (see below)")
    args = top.parse_args(argv)
    return serve(variants[args.variant].answer(args.precision))


if __name__ == "__main__":
    sys.exit(main())

"""python -m conformance.clients.python: the reference behind the answer protocol.

    python -m conformance run --precision binary64 -- python -m conformance.clients.python
    python -m conformance run --precision binary32 --max-ulps 0.5 -- python -m conformance.clients.python --rounded binary32

With --rounded PRECISION the answers are the rounds-once functions' of
reference/rounded.py (spec/15), every number the exact one rounded once to
PRECISION.  A variant of the reference (a mistake or a correct formulation) answers the same way through
`python -m conformance.variants.client NAME` (conformance/variants).
"""
import argparse
import functools
import sys
import traceback

from . import rounds_once
from .adapter import answer


def serve(reply_to=answer, lines=sys.stdin, out=sys.stdout):
    """Answer every case line of `lines` with `reply_to` (line -> answer line), one answer line each."""
    for line in lines:
        try:
            reply = reply_to(line)
        except Exception:   # a bug here must cost one case, not the run: no answer, and say why
            print(f"# cannot answer: {line.strip()[:80]}\n{traceback.format_exc()}", file=sys.stderr)
            continue
        if reply is not None:
            out.write(reply + "\n")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m conformance.clients.python",
        description="Answer scenery's flat cases (stdin) with the reference implementation (stdout), "
                    "in binary64.",
        epilog="A variant of the reference: python -m conformance.variants.client NAME")
    parser.add_argument("--rounded", choices=("binary32", "binary64"), metavar="PRECISION",
                        help="answer with the rounds-once functions (spec/15) at PRECISION "
                             "(binary32 or binary64) instead")
    args = parser.parse_args(argv)
    if args.rounded:
        return serve(functools.partial(rounds_once.answer, precision=args.rounded))
    return serve()


if __name__ == "__main__":
    sys.exit(main())

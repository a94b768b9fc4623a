"""python -m conformance.clients.python [--mutant NAME]: the reference behind the answer protocol.

    python -m conformance run --precision binary64 -- python -m conformance.clients.python
"""
import argparse
import sys
import traceback

from .adapter import REFERENCE, answer


def main(argv=None):
    from conformance import mutants
    top = argparse.ArgumentParser(
        prog="python -m conformance.clients.python",
        description="Answer scenery's flat cases (stdin) with the reference implementation (stdout), "
                    "in binary64.",
        epilog="mutants: " + "; ".join(f"{m.name}: {m.description}" for m in mutants.MUTANTS.values()))
    top.add_argument("--mutant", choices=sorted(mutants.MUTANTS), metavar="NAME",
                     help="answer with a deliberately wrong variant instead (see below)")
    args = top.parse_args(argv)
    kit = mutants.MUTANTS[args.mutant].kit() if args.mutant else REFERENCE
    for line in sys.stdin:
        try:
            reply = answer(line, kit)
        except Exception:   # a bug here must cost one case, not the run: no answer, and say why
            print(f"# cannot answer: {line.strip()[:80]}\n{traceback.format_exc()}", file=sys.stderr)
            continue
        if reply is not None:
            sys.stdout.write(reply + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

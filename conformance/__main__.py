"""python -m conformance: the runner's command line (conformance/runner/cli.py)."""
import os
import sys

from .runner.cli import main

try:
    status = main()
    sys.stdout.flush()
except BrokenPipeError:
    # The reader went away (`... list | head`): not an error of ours.  Point
    # stdout at devnull so the interpreter's final flush does not raise again.
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    status = 0
sys.exit(status)

"""python -m conformance: the runner's command line (conformance/runner/cli.py)."""
from .runner.cli import console

console()

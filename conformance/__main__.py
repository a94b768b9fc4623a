"""python -m conformance: the runner's command line (conformance/runner/cli.py)."""
import sys

from .runner.cli import main

sys.exit(main())

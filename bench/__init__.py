"""The benchmark: throughput and error of every method, side by side (python -m bench.run)."""

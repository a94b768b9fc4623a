"""The speed-against-error report: figures and tables from the benchmark's results.

`python -m bench.report` reads build/bench/ (written by `python -m
bench.run` and `python -m bench.sweeps`) and writes build/report/.  With
--publish it also copies them to spec/figures/numerics/, the snapshot that
spec/12-numerics.md embeds (timings differ run to run, so `make` never
writes a committed path; `make publish-report` does, on purpose).
"""

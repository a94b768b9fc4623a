"""Chapter 12's code (spec/12-numerics.md): speed against error, in one package.

    python -m bench.run         every method's throughput and error, side by side; the goals
    python -m bench.sweeps      error against distance, the far-sphere picture, cost growth
    python -m bench.profile     where the stable Dr.Jit kernel's time goes
    python -m bench.generator   the generator's cases per second, beside its former path; its goal
    python -m bench.instructions  the generator's instructions per case (valgrind), fragment by fragment
    python -m bench.calibrate   the stable and lab formulas against the vectors, in u kappa (K)
    python -m bench.report      figures and tables from build/bench/ [--publish]

batch/ holds the batch evaluators (numpy and Dr.Jit) that the benchmark
times and the calibration (calibrate.py) grades against the vectors; methods.py puts
them and the peers (the reference, Mitsuba, Embree, trimesh) behind one
interface; cases.py and exact.py are the benchmark's own rays and their
exact roots, vectors.py grades against the committed conformance vectors,
measure.py times and measures errors, goals.py says which goals are met;
generator.py times the generator, instructions.py counts its instructions.
"""

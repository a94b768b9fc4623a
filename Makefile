# scenery — `make` runs the main job, `make test` the tests.
# Both build the virtual environment from requirements.txt on first use.
SHELL := /bin/bash
PYTHON_BOOT ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
READY := $(VENV)/.ready

.PHONY: all test tangle check-tangle example summary dist clean-venv help

all: tangle example vectors check-slow variants crossval check-cpp dist report summary ## the main job: spec to reference, vectors, the slow tests (schema, audit, every case), variants (mutants and formulations), cross-validation, C++ check, release files, report, summary

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | expand -t 18

# The first run downloads and installs the pinned packages; say so before
# pip starts, and let pip show what it fetches.
$(READY): requirements.txt
	@echo "== first run: building $(VENV)/ from requirements.txt (about 500 MB: numpy, Mitsuba, Dr.Jit, trimesh, matplotlib, ...) =="
	$(PYTHON_BOOT) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --disable-pip-version-check --progress-bar on -r requirements.txt
	@touch $(READY)
	@echo "== $(VENV)/ is ready; later runs reuse it =="

tangle: $(READY) ## write reference/ from the code blocks in spec/
	$(PY) -m tools.tangle

check-tangle: $(READY) ## fail if reference/ differs from spec/
	$(PY) -m tools.tangle --check

example: $(READY) ## print the lab's worked example
	$(PY) -m reference

# Two workers, a file each at a time (pytest-xdist): the machine's two cores, and each
# file's module fixtures built once; the files sharing a costly session fixture go to one
# worker together (tests/conftest.py, SHARED).
test: $(READY) ## run the test suite (pytest, on two cores)
	$(PY) -m pytest -q -n 2 --dist loadgroup

summary: $(READY) ## one screen on what the main job produced
	$(PY) -m tools.summary

# The release files need hatchling and the standard library only, so dist has an
# environment of its own, hatchling alone, rather than the 500 MB one: hatchling and its
# dependencies at the versions requirements.txt pins (pip's -c), nothing else.
# DIST_PY=/some/python make dist uses an interpreter that has hatchling already.
DIST_VENV := build/dist-venv
DIST_PY ?= $(DIST_VENV)/bin/python
$(DIST_VENV)/.ready: requirements.txt
	$(PYTHON_BOOT) -m venv --clear $(DIST_VENV)
	$(DIST_VENV)/bin/python -m pip install --disable-pip-version-check -q -c requirements.txt hatchling
	@touch $@

dist: $(if $(filter $(DIST_VENV)/bin/python,$(DIST_PY)),$(DIST_VENV)/.ready) ## the release files in dist/: wheel, sdist, zipapp, vectors archive, SHA256SUMS; built twice, fails unless byte-identical
	$(DIST_PY) -m tools.dist --check

clean-venv: ## remove the virtual environment
	rm -rf $(VENV)

# -- the lab's C++ classes through the runner (spec/11-checking-an-implementation.md) --
CPP_BUILD := build/cpp
# The rounded build (SCENERY_STABLE=2, spec/15-16) is graded with the strict grade too:
# --max-ulps 0.5, every unflagged answer of every operation correctly rounded.
.PHONY: check-cpp
check-cpp: $(READY) ## build the C++ client (lab, stable and rounds-once formulas) and grade the three at binary32
	$(MAKE) --no-print-directory -C conformance/clients/cpp BUILD=$(CURDIR)/$(CPP_BUILD)
	@status=0; \
	echo "== stable build: must pass every binary32 case =="; \
	$(PY) -m conformance run --precision binary32 --json $(CPP_BUILD)/stable-report.json \
	    -- $(CPP_BUILD)/stable/driver || status=1; \
	echo "== lab build: must fail where spec/05 predicts, and nowhere else =="; \
	$(PY) -m conformance run --precision binary32 --json $(CPP_BUILD)/lab-report.json \
	    -- $(CPP_BUILD)/lab/driver; \
	$(PY) -m conformance.variants.predicted $(CPP_BUILD)/lab-report.json || status=1; \
	echo "== rounded build: must pass every binary32 case, every unflagged answer within 0.5 ulp of the exact value =="; \
	$(PY) -m conformance run --precision binary32 --max-ulps 0.5 --json $(CPP_BUILD)/rounded-report.json \
	    -- $(CPP_BUILD)/rounded/driver || status=1; \
	exit $$status

# -- the same classes over bulk files (spec/09, 'Bulk files'): the batch driver, batch.cc --
# Built with the same flags as check-cpp; fresh binary32 exports of the random sphere and
# plane families, answered by the stable and rounded builds and graded by `bulk grade`.
BULK_COUNT ?= 20000
.PHONY: check-cpp-bulk
check-cpp-bulk: $(READY) ## build the C++ batch client and grade its .npy answers to BULK_COUNT=N fresh binary32 sphere and plane cases (SEED=S)
	$(MAKE) --no-print-directory -C conformance/clients/cpp BUILD=$(CURDIR)/$(CPP_BUILD) batch
	@status=0; \
	for family in sphere/random plane/random; do \
	    export=$(CPP_BUILD)/bulk/$${family/\//-}; \
	    $(PY) -m conformance bulk export --family $$family --count $(BULK_COUNT) --seed $(SEED) \
	        --precision binary32 --out $$export || exit 2; \
	    for build in stable rounded; do \
	        echo "== $$build batch build, $$family: must pass every case =="; \
	        $(CPP_BUILD)/$$build/batch $$export $$export-$$build-answers && \
	        $(PY) -m conformance bulk grade $$export $$export-$$build-answers \
	            --json $$export-$$build-report.json || status=1; \
	    done; \
	done; \
	exit $$status

# -- the lab's classes in Rust through the runner (spec/11, 'A Rust client') --
# std only, so it builds offline; cargo's output goes to build/rust (git-ignored).
RUST_BUILD := build/rust
RUST_MANIFEST := conformance/clients/rust/Cargo.toml
# The binary32 build (--features binary32) has its own target directory, so
# that the two builds do not rebuild each other.
CARGO := cargo --quiet
.PHONY: check-rust
check-rust: $(READY) ## build the Rust client (cargo, offline), run its unit tests, grade it at binary64 and binary32
	CARGO_TARGET_DIR=$(RUST_BUILD) $(CARGO) build --release --offline --manifest-path $(RUST_MANIFEST)
	CARGO_TARGET_DIR=$(RUST_BUILD) $(CARGO) test --release --offline --manifest-path $(RUST_MANIFEST)
	CARGO_TARGET_DIR=$(RUST_BUILD)/binary32 $(CARGO) build --release --offline --features binary32 --manifest-path $(RUST_MANIFEST)
	CARGO_TARGET_DIR=$(RUST_BUILD)/binary32 $(CARGO) test --release --offline --features binary32 --manifest-path $(RUST_MANIFEST)
	@status=0; \
	echo "== binary64 build: must pass every binary64 case =="; \
	$(PY) -m conformance run --precision binary64 --json $(RUST_BUILD)/report.json \
	    -- $(RUST_BUILD)/release/scenery-driver || status=1; \
	echo "== binary32 build: must pass every binary32 case =="; \
	$(PY) -m conformance run --precision binary32 --json $(RUST_BUILD)/binary32/report.json \
	    -- $(RUST_BUILD)/binary32/release/scenery-driver || status=1; \
	exit $$status

# -- the lab's classes in JavaScript through the runner (spec/11, 'Notes for other languages') --
# node's standard library only: no npm, no package.json.
JS_CLIENT := conformance/clients/js
.PHONY: check-js
check-js: $(READY) ## run the JavaScript client's own tests (node --test) and grade it at binary64
	node --test --test-reporter=dot $(JS_CLIENT)/test.js
	@mkdir -p build/js
	@echo "== node driver: must pass every binary64 case =="
	$(PY) -m conformance run --precision binary64 --json build/js/report.json -- node $(JS_CLIENT)/driver.js

# -- the conformance vectors (spec/09-conformance.md) --
.PHONY: vectors check-vectors check-schema check-slow check-bulk check-rounded variants mutants soak calibrate
SOAK ?= 100000
SEED ?= 0
vectors: $(READY) ## regenerate conformance/vectors/ and its schema (atomic, byte for byte)
	$(PY) -m conformance.generator

check-vectors: $(READY) check-schema ## fail if the committed vectors differ from a fresh generation or the schema rejects a file
	$(PY) -m conformance.generator --check --quiet

# make test validates a sample of every file; this, every case of every file.  (The file's
# whole regeneration, slow too, is left to check-vectors' own --check.)
check-schema: $(READY) ## validate every case of every vector file against the schema (make test takes a sample)
	$(PY) -m pytest -q -p no:cacheprovider -m slow tests/test_vectors_files.py tests/test_interval_audit.py \
	    --deselect tests/test_vectors_files.py::test_regeneration_is_byte_identical

# make test runs samples of these; this, the whole of each (pytest -m slow).  The binary32
# rung's 10^7 rays (check-rounded) are not among them: a quarter of an hour.
SLOW_TESTS := tests/test_vectors_files.py tests/test_interval_audit.py tests/test_operations.py \
              tests/test_bulk_identity.py tests/test_dist.py tests/test_batch_bench.py \
              tests/test_bench_bulk.py tests/test_oracles.py \
              tests/test_bulk_fast_sphere.py tests/test_bulk_fast_plane.py tests/test_bulk_grade.py \
              tests/test_python_versions.py tests/test_variants.py
check-slow: $(READY) ## the tests too long for make test: every case against the schema, the whole generator byte for byte, the interval audit, the batch match, bulk statuses and the compiled reference on every case, the bulk draw against the exact generator on 100,000 cases per family, the fast paths and the oracles on larger samples, the refusal on one more older Python, the README's bulk example on its 10^7 cases from the installed wheel, the benchmarks' smoke runs
	$(PY) -m pytest -q -p no:cacheprovider -n 2 -m slow $(SLOW_TESTS)

# make test checks 2,000 bulk cases per family and precision; this, 100,000 (minutes: the
# exact generator builds every one).
check-bulk: $(READY) ## the bulk draw against its definition on 100,000 cases per bulk family and precision: the columns the fast path gives equal the exact generator's, record for record
	$(PY) -m pytest -q -p no:cacheprovider -m slow tests/test_bulk_identity.py

check-rounded: $(READY) ## the binary32 rung of spec/15 on 10^7 fresh rays (SCENERY_RUNG32_RAYS): numpy, Dr.Jit on both thread kinds, the reference and the exact roots on a sample
	$(PY) -m pytest -q -p no:cacheprovider -m slow tests/test_rounded_binary32.py

variants: $(READY) ## grade every mutant and every correct formulation (conformance/variants) on every case at both precisions; fail unless each mutant is caught and each formulation passes its contract
	$(PY) -m conformance.variants

mutants: variants ## the old name of variants, kept as an alias for one version

soak: $(READY) ## stream SOAK=N fresh cases (SEED=S) of every random family to the reference's client, graded as it answers
	$(PY) -m conformance run --soak $(SOAK) --seed $(SEED) --precision binary64 \
	    -- $(PY) -m conformance.clients.python

calibrate: $(READY) ## stable and lab formulas against the vectors, in units of u*kappa
	$(PY) -m bench.calibrate --json build/calibration.json

# -- speed against error (spec/12-numerics.md) --
# Timings differ from run to run, so these write build/ (git-ignored) only;
# the committed snapshot in spec/figures/numerics/ changes only by publish-report.
.PHONY: bench sweeps profile report publish-report
bench: $(READY) ## time and grade every method side by side, the generator beside its former path, and the bulk checker's rates (bench.bulk); prints each goal, met or missed
	$(PY) -m bench.run
	$(PY) -m bench.generator --sizes 1000 10000
	$(PY) -m bench.bulk

sweeps: $(READY) ## error against distance, the far-sphere picture, cost growth
	$(PY) -m bench.sweeps

profile: $(READY) ## where the stable Dr.Jit kernel's time goes: its parts swapped for cheaper ones, timed beside the lab's on one thread
	$(PY) -m bench.profile --threads 1 --rounds 15

report: bench sweeps profile ## the speed-against-error figures and tables, in build/report/
	$(PY) -m bench.report

publish-report: $(READY) ## copy build/report/ to spec/figures/numerics/ (after make report)
	$(PY) -m bench.report --publish

# -- cross-validation against trimesh and Mitsuba 3 (spec/10-cross-validation.md) --
.PHONY: crossval
crossval: $(READY) ## check every vector against trimesh and Mitsuba; writes conformance/crossval/report.{md,json}
	$(PY) -m conformance.crossval

# The lab's classes in C++17, in three builds (spec/11-checking-an-implementation.md):
#   lab:    the lab's formulas exactly          (SCENERY_STABLE=0)
#   stable: spec/05's stable formulation         (SCENERY_STABLE=1)
#   rounded: spec/15-16's answers that round once (SCENERY_STABLE=2; rounded.cc:
#            roots, plane t, points, normals and the closest hit)
# Outputs go under BUILD (default: the repository's build/cpp, git-ignored).
#
# -ffp-contract=off: by default GCC 12 turns a*b + c into one fused multiply-add,
#   rounded once instead of twice, whenever the target has FMA (any ARM64; x86-64
#   with -march=haswell or -march=native) — in C++ even with -std=c++17
#   (float f(float a, float b, float c) { return a*b + c; } compiles to vfmadd).
#   That changes results, not into the roundings the lab's formulas describe, and
#   makes them depend on the machine and on CXXFLAGS.
# -fno-fast-math (GCC's default, said explicitly): no reassociation, no
#   "finite math only" — the NaN and infinity checks must stay.
# std::fma is called explicitly where the rounded build wants one rounding
#   (TwoProduct in rounded.cc); -ffp-contract=off keeps every other a*b + c two.
# float is really float: x86-64 evaluates float in SSE registers in float
#   (FLT_EVAL_METHOD == 0, checked by a static_assert in vector3f.h).
CXX ?= g++
CXXFLAGS ?= -O2
WARNINGS := -Wall -Wextra -Wdouble-promotion -Wfloat-conversion -Werror
FPFLAGS := -std=c++17 -ffp-contract=off -fno-fast-math
HERE := $(dir $(lastword $(MAKEFILE_LIST)))
BUILD ?= $(abspath $(HERE)../../../build/cpp)
SOURCES := $(addprefix $(HERE),ray.cc plane.cc sphere.cc scene.cc driver.cc)
HEADERS := $(wildcard $(HERE)*.h)
ROUNDED_SOURCES := $(SOURCES) $(HERE)rounded.cc
# The batch driver (batch.cc): the same classes over bulk files (spec/09, 'Bulk files').
BATCH_SOURCES := $(addprefix $(HERE),ray.cc plane.cc sphere.cc batch.cc)

.PHONY: all batch clean
all: $(BUILD)/lab/driver $(BUILD)/stable/driver $(BUILD)/rounded/driver
batch: $(BUILD)/stable/batch $(BUILD)/rounded/batch

$(BUILD)/lab/driver: $(SOURCES) $(HEADERS) $(HERE)Makefile
	@mkdir -p $(@D)
	$(CXX) $(FPFLAGS) $(CXXFLAGS) $(WARNINGS) -DSCENERY_STABLE=0 -o $@ $(SOURCES)

$(BUILD)/stable/driver: $(SOURCES) $(HEADERS) $(HERE)Makefile
	@mkdir -p $(@D)
	$(CXX) $(FPFLAGS) $(CXXFLAGS) $(WARNINGS) -DSCENERY_STABLE=1 -o $@ $(SOURCES)

$(BUILD)/rounded/driver: $(ROUNDED_SOURCES) $(HEADERS) $(HERE)Makefile
	@mkdir -p $(@D)
	$(CXX) $(FPFLAGS) $(CXXFLAGS) $(WARNINGS) -DSCENERY_STABLE=2 -o $@ $(ROUNDED_SOURCES)

$(BUILD)/stable/batch: $(BATCH_SOURCES) $(HEADERS) $(HERE)Makefile
	@mkdir -p $(@D)
	$(CXX) $(FPFLAGS) $(CXXFLAGS) $(WARNINGS) -DSCENERY_STABLE=1 -o $@ $(BATCH_SOURCES)

$(BUILD)/rounded/batch: $(BATCH_SOURCES) $(HEADERS) $(HERE)rounded.cc $(HERE)Makefile
	@mkdir -p $(@D)
	$(CXX) $(FPFLAGS) $(CXXFLAGS) $(WARNINGS) -DSCENERY_STABLE=2 -o $@ $(BATCH_SOURCES) $(HERE)rounded.cc

clean:
	rm -rf $(BUILD)/lab $(BUILD)/stable $(BUILD)/rounded

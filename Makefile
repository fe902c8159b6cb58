# terrain_speed_arbiter: the README's commands. Everything runs from a fresh clone: missing Debian
# packages are installed, the catkin workspace is made under .build/ (git-ignored), then built.
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
BUILD_DIR ?= $(CURDIR)/.build
export TSA_BUILD_DIR := $(BUILD_DIR)

.PHONY: all deps build demo test test-asan test-cluster test-install fuzz lint bench clean

all: build

deps:
	@bash scripts/install_deps.sh

build: deps
	@bash scripts/build.sh

# Replay the demo bag (made when missing) through the node, print the limits per mode, plot them (PNG).
demo: build
	@bash scripts/run_demo.sh

# Build, lint (catkin_lint), then every gtest, rostest and Python unit test; ends with
# "N passed, N failed, N skipped".
test: build
	@bash scripts/lint.sh
	@bash scripts/run_tests.sh

# The install space: a staged install, then the installed node, tsa and demo with only it sourced.
test-install: build
	@bash scripts/test_install.sh

# Core unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (plain CMake, no ROS).
test-asan: deps
	@bash scripts/run_asan_tests.sh

# The sharded database build end to end: a private single-node Slurm (started and stopped under the build
# directory) runs it as a job array, GNU parallel runs the README's lines; each merge must equal the
# single-process build byte for byte; then the faults. Installs Slurm, MUNGE and GNU parallel when missing.
test-cluster: build
	@bash scripts/install_deps.sh cluster
	@bash scripts/test_cluster.sh

# libFuzzer targets (clang, ASan + UBSan) of every parser and map converter, FUZZ_SECONDS each
# (default 30); fails on any finding. Not part of `make test`: .ci/run calls it (see README).
FUZZ_SECONDS ?= 30
fuzz: build
	@FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/run_fuzz.sh

lint: build
	@bash scripts/lint.sh

# Google Benchmark figures for every stage (see README).
bench: build
	@bash scripts/run_benchmarks.sh

clean:
	rm -rf $(BUILD_DIR)

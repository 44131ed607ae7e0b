# Thin wrapper over CMake. `make demo` and `make test` are the two commands of the README:
# each installs the system packages (scripts/setup), configures, builds, then runs.
# `make validate` runs the cases against their references (docs/validation.md).
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
BUILD_TYPE ?= Release

.PHONY: all setup configure build build-cli test demo bench validate clean

all: build

setup:
	@bash scripts/setup

configure: setup
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The stages need only the executable: `make demo` and `make validate` build that target alone
# (the whole tree, tests and benchmarks included, is `make build`).
build-cli: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target slidewave

# Idle OpenMP threads sleep during the tests unless the caller chose otherwise: libgomp's
# default spin-wait, with `ctest -j` running several threaded tests on few cores, burns the
# cores the other tests need (Hydrostatic.Column3d took 519 s once under load).
# The slidewave executable does the same for itself (cli/main.cpp); test executables cannot.
test: build
	@cd $(BUILD_DIR) && OMP_WAIT_POLICY=$${OMP_WAIT_POLICY:-PASSIVE} ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: build-cli
	@$(MAKE) --no-print-directory -C cases/demo SLIDEWAVE=$(abspath $(BUILD_DIR))/cli/slidewave

# Every case with a `validate` target (cases/README.md), at its CI or medium resolution
# (RES=... overrides), aggregated into docs/validation.md (generated, never edited by hand).
# A resolution its case declares unable to finish here yet is reported "not run" (FORCE=1
# runs it); a case still running after TIMEOUT seconds (default 3600) is stopped and reported.
# CASES="a b" runs those cases only (the report still lists every case, the others as their
# last make left them); THREADS=1 runs every case with one worker thread.
validate: build-cli
	@/usr/bin/python3 scripts/validation_report.py --slidewave $(abspath $(BUILD_DIR))/cli/slidewave \
	  $(if $(RES),--res $(RES)) $(foreach c,$(CASES),--case $(c)) $(if $(FORCE),--force) \
	  $(if $(TIMEOUT),--timeout $(TIMEOUT)) $(if $(THREADS),--threads $(THREADS))

bench: build
	@$(MAKE) --no-print-directory -C bench BUILD_DIR=$(abspath $(BUILD_DIR))

clean:
	rm -rf $(BUILD_DIR)

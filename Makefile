# Thin wrapper over CMake. `make demo` and `make test` are the two commands of the README:
# each installs the system packages (scripts/setup), configures, builds, then runs.
# `make validate` runs the cases against their references (docs/validation.md).
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
BUILD_TYPE ?= Release

.PHONY: all setup configure build test demo bench validate clean

all: build

setup:
	@bash scripts/setup

configure: setup
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: build
	@$(MAKE) --no-print-directory -C cases/demo SLIDEWAVE=$(abspath $(BUILD_DIR))/cli/slidewave

# Every case with a `validate` target (cases/README.md), at its CI or medium resolution
# (RES=... overrides), aggregated into docs/validation.md (generated, never edited by hand).
validate: build
	@/usr/bin/python3 scripts/validation_report.py --slidewave $(abspath $(BUILD_DIR))/cli/slidewave \
	  $(if $(RES),--res $(RES)) $(foreach c,$(CASES),--case $(c))

bench: build
	@$(MAKE) --no-print-directory -C bench BUILD_DIR=$(abspath $(BUILD_DIR))

clean:
	rm -rf $(BUILD_DIR)

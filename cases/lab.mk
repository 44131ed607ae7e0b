# Stage rules shared by the single-folder lab cases (materials validation cases).
# A case's Makefile sets CASE_FILES (default case.toml), then includes this file.
# Every stage runs with --overwrite so that a re-run replaces its own outputs.
# Note: case files in one folder share its build/, run/ and out/ (DESIGN: outputs live
# next to the case file), so the variants run one after the other, each replacing the
# previous one's results; cases/pipeline.mk gives each variant its own folder instead.
SLIDEWAVE ?= $(abspath $(dir $(lastword $(MAKEFILE_LIST)))../build/cli/slidewave)
SLIDEWAVE_FLAGS ?= --overwrite
CASE_FILES ?= case.toml

.PHONY: all validate prep run clean

all: run

validate prep:
	@for c in $(CASE_FILES); do $(SLIDEWAVE) $@ $(SLIDEWAVE_FLAGS) $$c || exit $$?; done

run:
	@for c in $(CASE_FILES); do \
	  $(SLIDEWAVE) prep $(SLIDEWAVE_FLAGS) $$c && $(SLIDEWAVE) run $(SLIDEWAVE_FLAGS) $$c || exit $$?; \
	done

clean:
	rm -rf build run out

# The stage rules every multi-resolution case shares (cases/README.md is the contract).
# A case's Makefile sets, then includes this file:
#   RESOLUTIONS      the names it accepts for RES (e.g. demo medium paper)
#   RES              the default resolution (what `make validate` at the top runs)
#   VARIANT_<res>    scripts/case_variant.py overrides of ./case.toml for that resolution
#   INPUTS           the input files of prep (a change re-meshes)
#   VALIDATE         the case's script: `$(VALIDATE) RES_DIR out/validation.json`
#   NOT_RUN_<res>    optional: why that resolution cannot finish on the project's machine yet
#                    (measured figures, one line). `make validate` at the top then reports
#                    it as "not run" with this reason instead of starting a run it cannot end
#                    (`make validate FORCE=1` runs it); `make validate` in the case folder
#                    always runs it.
#
# Each resolution lives in its own folder (RES/: case.toml derived from ./case.toml, then
# build/, run/, out/ of the stages, logs/ with one /usr/bin/time -v log per stage), so the
# resolutions never overwrite each other. Stage targets are files: a stage re-runs when its
# inputs are newer. A stage's time log is its completion stamp, renamed into place only when
# the stage succeeded, so a failed or interrupted stage is re-run by the next make.
SLIDEWAVE ?= $(abspath $(dir $(lastword $(MAKEFILE_LIST)))../build/cli/slidewave)
PYTHON ?= /usr/bin/python3
SLIDEWAVE_FLAGS ?= --progress=never --overwrite
RUN_FLAGS ?=
# THREADS=N: the run's worker threads (overrides the case's [solver] threads), as in lab.mk.
THREADS ?=
TIME := /usr/bin/time -v -o
# OpenMP threads that wait sleep instead of spinning: on a machine shared with other jobs a
# spinning thread takes the CPU the working one needs. Measured on the Vajont demo (10 steps,
# --threads 2, load average ~15): 175 s of CPU spinning, 6.0 s passive, 5.8 s with one thread.
export OMP_WAIT_POLICY ?= PASSIVE
SCRIPTS := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))../scripts)

ifeq ($(filter $(RES),$(RESOLUTIONS)),)
$(error RES must be one of: $(RESOLUTIONS) (got '$(RES)'))
endif
R := $(RES)

.PHONY: all case prep run post validate validate-partial clean clean-all validate-plan
all: validate

case: $(R)/case.toml
prep: $(R)/logs/prep.time
run: $(R)/logs/run.time
post: $(R)/logs/post.time
validate: out/validation.json

# The variant is rewritten only when its text changes (case_variant.py keeps the file
# otherwise), so editing the Makefile does not re-mesh.
$(R)/case.toml: case.toml Makefile $(SCRIPTS)/case_variant.py
	@$(PYTHON) $(SCRIPTS)/case_variant.py case.toml $@ $(VARIANT_$(RES))

# The executable is a prerequisite too (when it is a file): results belong to the code that
# made them, and a new build may change the formats between stages.
$(R)/logs/prep.time: $(R)/case.toml $(INPUTS) $(wildcard $(SLIDEWAVE))
	@mkdir -p $(R)/logs
	$(TIME) $@.partial $(SLIDEWAVE) prep $(SLIDEWAVE_FLAGS) $(R)/case.toml
	@mv $@.partial $@

$(R)/logs/run.time: $(R)/logs/prep.time $(R)/case.toml
	$(TIME) $@.partial $(SLIDEWAVE) run $(SLIDEWAVE_FLAGS) $(if $(THREADS),--threads $(THREADS)) $(RUN_FLAGS) $(R)/case.toml
	@mv $@.partial $@

$(R)/logs/post.time: $(R)/logs/run.time
	$(TIME) $@.partial $(SLIDEWAVE) post $(SLIDEWAVE_FLAGS) $(R)/case.toml
	@mv $@.partial $@

out/validation.json: $(R)/logs/post.time $(VALIDATE) $(SCRIPTS)/validation_tools.py
	$(PYTHON) $(VALIDATE) $(R) $@

# The case's script on whatever the stages have written so far (a run stopped before its end
# time: the script marks the result partial, with the event time reached). No stage is run.
validate-partial:
	$(PYTHON) $(VALIDATE) $(R) out/validation.json

# For scripts/validation_report.py: the resolution folder, why it is not run (empty when it
# is expected to finish), then "res: reason" for each other resolution declared not to finish.
validate-plan:
	$(info $(R))
	$(info $(NOT_RUN_$(RES)))
	$(foreach r,$(filter-out $(RES),$(RESOLUTIONS)),$(if $(NOT_RUN_$(r)),$(info $(r): $(NOT_RUN_$(r)))))
	@:

clean:
	rm -rf $(R) out
clean-all:
	rm -rf $(RESOLUTIONS) out

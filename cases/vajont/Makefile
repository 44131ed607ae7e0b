# Vajont 1963 (reference paper Sec. 4): prep -> run -> post -> validate at one resolution.
#
#   make                    demo (60 m): all stages, then out/validation.json (`make demo`)
#   make RES=medium         20 m
#   make RES=paper          the paper's 10 m mesh (long: see README.md)
#   make RES=demo prep      one stage: case, prep, run, post, validate
#
# Stage rules, folders and the completion stamps: ../pipeline.mk; the contract: ../README.md.
# The default is the demo: the one resolution that can finish on the project's 2-core machine
# (`make validate` at the top runs the default; NOT_RUN_* say why the others are not run).
RESOLUTIONS := demo medium paper
RES ?= demo
# dt = 0.25 s: with one thread a step costs about the same CPU whatever dt (0.74 s at 0.025,
# 0.58 s at 0.1, 0.60 s at 0.2, 0.64 s at 0.25; 60 m mesh, 10 iterations every step at this
# commit), so the largest step the flow allows makes the cheapest event: 400 steps for 100 s.
# The CFL limit of 60 m cells is about 1 s at 30 m/s (the run cuts dt where the flow is faster).
# K by cholmod at the demo's 4.1k nodes and dt = 0.25 s (the 3D default cg_jacobi pays on
# large meshes at small dt, where K is mostly its mass term): the first 5 s took 10.7 s of CPU
# against 13.4-13.9 with cg_jacobi, same iterations and state at 5 s to 6 digits (bench/solver/README.md).
# One thread: on the idle 2-core machine the first 8 s took 15.1 s wall with one thread, 55.3 s
# with two (27.4 s user, 21.2 s system: the executable's passive OpenMP wait wakes the second
# thread through the kernel for every small parallel loop of a 4.1k-node step) and 14.7 s with
# two spinning (OMP_WAIT_POLICY=ACTIVE, twice the CPU for nothing); the whole demo run took
# 273 s with one thread against 782 s with two (main 1a1ea17).
VARIANT_demo := mesh.size=60 mesh.part_size.landslide=60 mesh.part_size.water=60 \
  mesh.part_size.terrain=120 solver.dt=0.25 solver.threads=1 output.raster_resolution=40 \
  solver.momentum_solver='"cholmod"'
VARIANT_medium :=
VARIANT_paper := mesh.size=10 mesh.part_size.landslide=10 mesh.part_size.water=10 \
  mesh.part_size.terrain=20 solver.dt=0.02 output.raster_resolution=10 output.snapshot_interval=2
# Why `make validate` at the top does not run these (measured with one thread):
NOT_RUN_medium := 20 m, 52 794 nodes: a step with one thread costs ~25 s of CPU at dt = 0.05 s and 46-70 s at 0.2 s (0.4 GB; main 38ecf77), so the 100 s would take 6-14 h of CPU on this machine (README.md: the medium's first seconds, make RES=medium run-partial)
NOT_RUN_paper := 10 m, about 8 times the medium's nodes: not attempted on this machine (the medium already needs 6-14 h of CPU)
INPUTS := ../../data/vajont/dem.tif ../../data/vajont/failure_surface.tif ../../data/vajont/dam.geojson
VALIDATE := validate.py

# A partial run, for a resolution that cannot finish here (the medium: README.md, "medium,
# first N s"):
#   make RES=medium THREADS=1 DT=0.2 END_TIME=30 run-partial    to 30 s of event at dt 0.2 s
#   make RES=medium THREADS=1 DT=0.2 END_TIME=30 RESTART=1 run-partial   on from run/checkpoint.h5
#   make RES=medium validate-partial                             the table of what it wrote
# With END_TIME set, the variant also gets DT (the largest step: a choice for this machine, not
# the case's; empty keeps the variant's) and a checkpoint every CHECKPOINT s of event, so that
# a stopped run (Ctrl-C, SIGTERM) goes on with RESTART=1. The run's /usr/bin/time -v logs are
# logs/run-partial.time, run-partial-restart.time, ... (one a piece: below), never the stage's
# completion stamp logs/run.time, which run-partial removes, so validate.py marks the table partial and a later
# `make RES=...` runs the whole event again (its variant's text differs, so it re-meshes too).
# Without END_TIME nothing here changes the stages (the demo's `make` is the same).
DT ?=
END_TIME ?=
CHECKPOINT ?= 1
RESTART ?=
ifneq ($(END_TIME),)
VARIANT_$(RES) += $(if $(DT),solver.dt=$(DT)) output.checkpoint_interval=$(CHECKPOINT)
endif

include ../pipeline.mk

# The variant's text depends on make's variables (DT, CHECKPOINT, END_TIME's presence), not only
# on its files: case_variant.py runs every time and rewrites the file only when the text
# changed, so the stages re-run only when it did (after a partial run, a plain `make` goes
# back to the variant's own dt and re-meshes; otherwise nothing re-runs).
.PHONY: run-partial FORCE
$(R)/case.toml: FORCE
FORCE:

# Each piece keeps its own time log, so that validate.py reports the whole run (wall, CPU and
# peak memory over the pieces): run-partial.time, then run-partial-restart.time,
# run-partial-restart-2.time, ... A run from the start removes the pieces of the run before.
RESTART_LOGS := $(wildcard $(R)/logs/run-partial-restart*.time)
PARTIAL_LOG := $(R)/logs/run-partial$(if $(RESTART),-restart$(if $(RESTART_LOGS),-$(words 1 $(RESTART_LOGS)))).time

run-partial: $(R)/logs/prep.time $(R)/case.toml
	@test -n "$(END_TIME)" || { echo "run-partial: set END_TIME=SECONDS (and DT=, RESTART=1)" >&2; exit 2; }
	rm -f $(R)/logs/run.time $(if $(RESTART),,$(RESTART_LOGS))
	$(TIME) $(PARTIAL_LOG) $(SLIDEWAVE) run $(SLIDEWAVE_FLAGS) \
	  $(if $(THREADS),--threads $(THREADS)) $(if $(RESTART),--restart) --end-time $(END_TIME) \
	  $(RUN_FLAGS) $(R)/case.toml

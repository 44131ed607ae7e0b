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
# dt = 0.1 s: the cheapest event second with the solver at this commit (CPU per step grows
# with dt: 0.74 s at 0.025, 1.15 s at 0.1, 18 s at 0.25 with 2 threads), far below the CFL
# limit of 60 m cells (about 1 s at 30 m/s).
VARIANT_demo := mesh.size=60 mesh.part_size.landslide=60 mesh.part_size.water=60 \
  mesh.part_size.terrain=120 solver.dt=0.1 solver.threads=2 output.raster_resolution=40
VARIANT_medium :=
VARIANT_paper := mesh.size=10 mesh.part_size.landslide=10 mesh.part_size.water=10 \
  mesh.part_size.terrain=20 solver.dt=0.02 output.raster_resolution=10 output.snapshot_interval=2
INPUTS := ../../data/vajont/dem.tif ../../data/vajont/failure_surface.tif ../../data/vajont/dam.geojson
VALIDATE := validate.py

include ../pipeline.mk

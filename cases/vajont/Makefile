# Vajont 1963 (reference paper Sec. 4): prep -> run -> post -> validate at one resolution.
#
#   make                    medium (20 m): all stages, then out/validation.json
#   make RES=demo           coarse (60 m): the quick look
#   make RES=paper          the paper's 10 m mesh (long: see README.md)
#   make RES=demo prep      one stage: case, prep, run, post, validate
#
# Stage rules, folders and the completion stamps: ../pipeline.mk; the contract: ../README.md.
RESOLUTIONS := demo medium paper
RES ?= medium
VARIANT_demo := mesh.size=60 mesh.part_size.landslide=60 mesh.part_size.water=60 \
  mesh.part_size.terrain=120 solver.dt=0.1 output.raster_resolution=40
VARIANT_medium :=
VARIANT_paper := mesh.size=10 mesh.part_size.landslide=10 mesh.part_size.water=10 \
  mesh.part_size.terrain=20 solver.dt=0.02 output.raster_resolution=10 output.snapshot_interval=2
INPUTS := ../../data/vajont/dem.tif ../../data/vajont/failure_surface.tif ../../data/vajont/dam.geojson
VALIDATE := validate.py

include ../pipeline.mk

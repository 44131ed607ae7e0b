# Big Tujunga (hypothetical reservoir and slide on real SRTM terrain): prep -> run -> post ->
# validate. `make` runs the 60 m demo (what `make validate` at the top runs), `make RES=medium`
# the 40 m case file. Stage rules: ../pipeline.mk; the contract: ../README.md.
RESOLUTIONS := demo medium
RES ?= demo
VARIANT_demo := mesh.size=60 mesh.part_size.landslide=60 mesh.part_size.water=60 \
  mesh.part_size.terrain=120 solver.dt=0.1 output.raster_resolution=60
VARIANT_medium :=
# Measured with the solver of commit ec782af, one thread, on the shared machine:
NOT_RUN_medium := 40 m, 3 617 nodes, 60 s at dt = 0.05 s: stopped at t = 43 s after 46 min of wall time (11 min of CPU, 0.76 s a step), its water volume 3.3 and its rock volume 10 times the initial ones
INPUTS := ../../data/tujunga/srtm_bigtujunga30m_utm11.tif ../../data/tujunga/failure_surface.tif \
  ../../data/tujunga/dam.geojson
VALIDATE := validate.py

include ../pipeline.mk

# Big Tujunga (hypothetical reservoir and slide on real SRTM terrain): prep -> run -> post ->
# validate. `make` runs the medium resolution (40 m), `make RES=demo` a 60 m quick look.
# Stage rules: ../pipeline.mk; the contract: ../README.md.
RESOLUTIONS := demo medium
RES ?= medium
VARIANT_demo := mesh.size=60 mesh.part_size.landslide=60 mesh.part_size.water=60 \
  mesh.part_size.terrain=120 solver.dt=0.1 output.raster_resolution=60
VARIANT_medium :=
INPUTS := ../../data/tujunga/srtm_bigtujunga30m_utm11.tif ../../data/tujunga/failure_surface.tif \
  ../../data/tujunga/dam.geojson
VALIDATE := validate.py

include ../pipeline.mk

# sliding-block: basal friction 20 deg (case.toml: slides) and 40 deg (case_basal40.toml: stays),
# each run in RES/RUN/; `make validate` writes out/validation.json (README.md). RES=ci is the
# coarse version the CI test runs (tests/validation/materials), RES=full the case as written.
RUNS := basal20 basal40
CASE_basal20 := case.toml
CASE_basal40 := case_basal40.toml
GEO_basal20 := block.geo
GEO_basal40 := block.geo
RESOLUTIONS := ci full
RES ?= full
GEO_SED_ci := s|^H = 0.1; h = H / 10;|H = 0.1; h = H / 5;|
GEO_SED_full :=
VARIANT_ci := solver.end_time=0.6 output.snapshot_interval=0.02
VARIANT_full := output.snapshot_interval=0.02
VALIDATE := validate.py
include ../lab.mk

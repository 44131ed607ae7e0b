# bingham-incline: the layer 1.5 h_c thick (case.toml: flows with the film profile) and the one
# 0.8 h_c thick (case_thin.toml: stays), each run in RES/RUN/; `make validate` writes
# out/validation.json (README.md). RES=ci is the coarse version the CI test runs
# (tests/validation/materials), RES=full the case as written.
RUNS := flowing thin
CASE_flowing := case.toml
CASE_thin := case_thin.toml
GEO_flowing := incline_flowing.geo
GEO_thin := incline_thin.geo
RESOLUTIONS := ci full
RES ?= full
GEO_SED_ci := s|^h = H / 10;|h = H / 5;|
GEO_SED_full :=
VARIANT_ci := solver.end_time=1.0 output.snapshot_interval=0.1
VARIANT_full := output.snapshot_interval=0.1
VALIDATE := validate.py
include ../lab.mk

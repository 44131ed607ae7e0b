# bingham-slump: one run (case.toml) in RES/slump/; `make validate` writes out/validation.json
# (README.md). RES=ci is the coarse version the CI test runs (tests/validation/materials),
# RES=full the case as written.
RUNS := slump
CASE_slump := case.toml
GEO_slump := slump.geo
RESOLUTIONS := ci full
RES ?= full
GEO_SED_ci := s|^h = a / 20;|h = a / 8;|
GEO_SED_full :=
VARIANT_ci := output.snapshot_interval=0.1
VARIANT_full := output.snapshot_interval=0.1
VALIDATE := validate.py
include ../lab.mk

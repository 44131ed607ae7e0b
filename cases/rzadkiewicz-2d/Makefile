# rzadkiewicz-2d: one run (case.toml) in RES/slide/; `make validate` writes out/validation.json,
# the free-surface profiles (out/free_surface_2d.csv) and their plot (README.md). RES=ci is
# the coarse version the CI test runs (tests/validation/materials), medium (default) h = 5 cm,
# full the paper's mesh (h = 2.75 cm).
RUNS := slide
CASE_slide := case.toml
GEO_slide := rzadkiewicz_2d.geo
RESOLUTIONS := ci medium full
RES ?= medium
GEO_SED_ci := s|^h = 0.0275; |h = 0.1; |
GEO_SED_medium := s|^h = 0.0275; |h = 0.05; |
GEO_SED_full :=
VARIANT_ci := solver.dt=2.0e-3
VALIDATE := validate.py
include ../lab.mk

# hydrostatic-2d: a water column at rest (README.md): prep -> run -> post -> validate.py,
# which writes out/validation.json (the contract: ../README.md; stage rules: ../pipeline.mk).
#   make               the medium resolution (h = 2.5 cm, the .geo's own size)
#   make RES=demo      h = 5 cm
RESOLUTIONS := demo medium
RES ?= medium
VARIANT_demo := mesh.size=0.05
VARIANT_medium :=
INPUTS := column.geo
VALIDATE := validate.py

include ../pipeline.mk

# The shared measurements of the issue-3 lab cases.
out/validation.json: ../../scripts/lab_validation.py

# hydrostatic-3d: a water column at rest (README.md): prep -> run -> post -> validate.py,
# which writes out/validation.json (the contract: ../README.md; stage rules: ../pipeline.mk).
#   make               the demo resolution (h = 10 cm: 6 x 6 x 11 nodes in the water)
#   make RES=medium    h = 6.25 cm (the .geo's own size)
RESOLUTIONS := demo medium
RES ?= demo
VARIANT_demo := mesh.size=0.1
VARIANT_medium :=
INPUTS := column.geo
VALIDATE := validate.py

include ../pipeline.mk

# The shared measurements of the issue-3 lab cases.
out/validation.json: ../../scripts/lab_validation.py

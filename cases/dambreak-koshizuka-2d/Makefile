# Koshizuka & Oka (1996) dam break in 2D (README.md): prep -> run -> post -> validate.py,
# which writes out/validation.json (the contract: ../README.md; stage rules: ../pipeline.mk).
#   make               the medium resolution (h = L/20, the .geo's own size)
#   make RES=demo      h = L/10 (the CI resolution)
RESOLUTIONS := demo medium
RES ?= medium
# L = 0.146 m: h = L/10 and L/20 (dambreak.geo).
VARIANT_demo := mesh.size=0.0146
VARIANT_medium :=
INPUTS := dambreak.geo
VALIDATE := validate.py

include ../pipeline.mk

# The shared measurements of the issue-3 lab cases.
out/validation.json: ../../scripts/lab_validation.py

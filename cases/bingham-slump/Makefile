# bingham-slump: prep -> run of case.toml.
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
include ../lab.mk

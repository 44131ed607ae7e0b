# bingham-incline: prep -> run of the flowing layer (case.toml) and the layer below h_c (case_thin.toml).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
CASE_FILES := case.toml case_thin.toml
include ../lab.mk

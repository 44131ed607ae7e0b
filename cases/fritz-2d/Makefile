# fritz-2d: prep -> run of Fr = 2.8 with water (case.toml) and Fr = 1.7 slide only (case_fr17.toml).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
CASE_FILES := case.toml case_fr17.toml
include ../lab.mk

# sliding-block: prep -> run with basal friction 20 deg (case.toml) and 40 deg (case_basal40.toml).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
CASE_FILES := case.toml case_basal40.toml
include ../lab.mk

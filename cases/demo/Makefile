# The demo pipeline, run by `make demo` at the top of the repository with
# SLIDEWAVE=<the built executable>. At this stage it validates the case; prep, run and post
# join as they land.
SLIDEWAVE ?= slidewave

.PHONY: all check clean

# `check`, not `validate`: the `validate` target of a case means out/validation.json
# (cases/README.md), which the demo does not write yet.
all: check

check:
	$(SLIDEWAVE) validate case.toml

clean:
	rm -rf build run out

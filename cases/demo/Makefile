# The demo pipeline, run by `make demo` at the top of the repository with
# SLIDEWAVE=<the built executable>. At this stage it validates the case; prep, run and post
# join as they land.
SLIDEWAVE ?= slidewave

.PHONY: all validate clean

all: validate

validate:
	$(SLIDEWAVE) validate case.toml

clean:
	rm -rf build run out

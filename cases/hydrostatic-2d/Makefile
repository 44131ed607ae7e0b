# hydrostatic-2d: `make` meshes, runs and checks the column at rest (README.md).
SLIDEWAVE ?= ../../build/cli/slidewave
THREADS ?= 2

.PHONY: all check clean
all: check

build/mesh.msh: case.toml column.geo
	$(SLIDEWAVE) prep case.toml --overwrite --progress=never

run/monitors.h5: build/mesh.msh
	$(SLIDEWAVE) run case.toml --overwrite --progress=never --threads $(THREADS)

check: run/monitors.h5
	./check_hydrostatic.py run

clean:
	rm -rf build run out

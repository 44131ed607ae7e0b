# Martin & Moyce dam break in 2D: `make` meshes, runs and checks the surge front (README.md).
# SLIDEWAVE: the slidewave executable (default: the one built in the repository's build/).
SLIDEWAVE ?= ../../build/cli/slidewave
THREADS ?= 2

.PHONY: all check refinement clean

all: check

build/mesh.msh: case.toml dambreak.geo
	$(SLIDEWAVE) prep case.toml --overwrite

run/monitors.h5: build/mesh.msh
	$(SLIDEWAVE) run case.toml --overwrite --threads $(THREADS)

check: run/monitors.h5
	./check_front.py run

# Refinement study: 10, 20 and 40 elements across the column; the front error and the
# volume drift must shrink with h (printed by check_front.py for each).
RESOLUTIONS = 10 20 40
refinement:
	@for n in $(RESOLUTIONS); do \
	  mkdir -p refine-$$n && \
	  sed "s|^h = a / 20;|h = a / $$n;|" dambreak.geo > refine-$$n/dambreak.geo && \
	  cp case.toml refine-$$n/case.toml && \
	  ( cd refine-$$n && ../$(SLIDEWAVE) prep case.toml --overwrite && \
	    ../$(SLIDEWAVE) run case.toml --overwrite --progress=never --threads $(THREADS) ) || exit 1; \
	done
	@for n in $(RESOLUTIONS); do echo "== $$n elements across the column"; ./check_front.py refine-$$n/run | tail -1; done

clean:
	rm -rf build run out refine-*

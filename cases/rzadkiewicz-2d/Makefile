# rzadkiewicz-2d: prep -> run with the slidewave executable (SLIDEWAVE=<built executable>).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
SLIDEWAVE ?= slidewave

.PHONY: all validate prep run clean

all: run

validate:
	$(SLIDEWAVE) validate case.toml

prep:
	$(SLIDEWAVE) prep case.toml

run: prep
	$(SLIDEWAVE) run case.toml

clean:
	rm -rf build run out

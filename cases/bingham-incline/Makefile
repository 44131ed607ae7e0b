# bingham-incline: prep -> run with the slidewave executable (SLIDEWAVE=<built executable>).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
SLIDEWAVE ?= slidewave

.PHONY: all validate prep run clean

all: run

validate:
	$(SLIDEWAVE) validate case.toml
	$(SLIDEWAVE) validate case_thin.toml

prep:
	$(SLIDEWAVE) prep case.toml
	$(SLIDEWAVE) prep case_thin.toml

run: prep
	$(SLIDEWAVE) run case.toml
	$(SLIDEWAVE) run case_thin.toml

clean:
	rm -rf build run out

# sliding-block: prep -> run with the slidewave executable (SLIDEWAVE=<built executable>).
# Outside CI (minutes to hours); the coarse CI version is named in README.md.
SLIDEWAVE ?= slidewave

.PHONY: all validate prep run clean

all: run

validate:
	$(SLIDEWAVE) validate case.toml
	$(SLIDEWAVE) validate case_basal40.toml

prep:
	$(SLIDEWAVE) prep case.toml
	$(SLIDEWAVE) prep case_basal40.toml

run: prep
	$(SLIDEWAVE) run case.toml
	$(SLIDEWAVE) run case_basal40.toml

clean:
	rm -rf build run out

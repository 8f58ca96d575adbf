# The two commands a newcomer runs (README.md):
#   make demo    installs what is missing, builds Release, runs the paper's
#                bridge deck end to end and prints the Table-I-style result
#   make check   the same set-up, then the test suite through ctest
# Both are idempotent. `make check-all` also runs the tests labelled slow.

JOBS ?= $(shell nproc)
DEMO_DIR ?= runs/demo

.PHONY: all setup configure build demo check check-all bench clean

all: build

setup:
	@cmake/install-deps.sh

configure: setup
	@cmake --preset release >/dev/null

build: configure
	@cmake --build --preset release -j $(JOBS)

demo: build
	@build/trisense run --out $(DEMO_DIR)

check: build
	@ctest --preset release -j $(JOBS) -LE slow

check-all: build
	@ctest --preset release -j $(JOBS)

bench: build
	@for b in build/bench/bench_*; do $$b; done

clean:
	@rm -rf build build-debug build-asan

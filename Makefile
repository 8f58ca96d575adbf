# The two commands a newcomer runs (README.md):
#   make demo    installs what is missing, builds Release, runs the paper's
#                bridge deck end to end and prints the Table-I-style result
#   make check   the same set-up, then the test suite through ctest, the unit
#                tests again under AddressSanitizer + UBSan, and each libFuzzer
#                target for FUZZ_SECONDS (JOBS of them at once)
# Both are idempotent. `make check-all` also runs the tests labelled slow.

JOBS ?= $(shell nproc)
DEMO_DIR ?= runs/demo
FUZZ_SECONDS ?= 60
BENCH_REPETITIONS ?= 3

.PHONY: all setup configure build demo check check-all bench clean

all: build

setup:
	@cmake/install-deps.sh

configure: setup
	@cmake --preset release >/dev/null

build: configure
	@cmake --build --preset release -j $(JOBS)

demo: build
	@build/trisense run --force --out $(DEMO_DIR)

# The sanitizer pass runs every unit test. Its preset keeps Eigen's plain
# malloc (EIGEN_MALLOC_ALREADY_ALIGNED=1, which Eigen turns off under ASan), so
# that Eigen matrices allocated inside Debian's uninstrumented libceres (Ceres's
# GradientChecker) and freed in instrumented code agree on the allocator.
check: build
	@ctest --preset release -j $(JOBS) -LE slow
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS) --target unit_tests
	@ctest --preset asan -j $(JOBS)
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)
	@tests/fuzz/run_fuzzers.sh build-fuzz $(FUZZ_SECONDS) $(JOBS)

check-all: build
	@ctest --preset release -j $(JOBS)

# Each benchmark BENCH_REPETITIONS times (medians), its JSON (the format
# github-action-benchmark reads) in build/bench/results/, then the guarded
# ratios of that one run: a row appended to bench/results.csv, and
# docs/benchmarks.md regenerated from it.
bench: build
	@mkdir -p build/bench/results
	@for b in build/bench/bench_*; do \
	  $$b --benchmark_repetitions=$(BENCH_REPETITIONS) --benchmark_report_aggregates_only=true \
	    --benchmark_out=build/bench/results/$$(basename $$b).json --benchmark_out_format=json \
	    || exit 1; \
	done
	@build/bench/ratios --append bench/results.csv --docs docs/benchmarks.md \
	  --commit "$$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
	  --machine "$$(nproc) cores, $$(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)" \
	  build/bench/results/*.json

clean:
	@rm -rf build build-debug build-asan build-fuzz

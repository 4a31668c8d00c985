# hazsim — the two commands a newcomer needs are `make experiment` and `make test`.
# Both run the set-up first (tools/setup.sh): missing Debian packages, data, build.

BUILD ?= build
JOBS ?= $(shell nproc)
export HAZSIM_BUILD_DIR := $(abspath $(BUILD))

.PHONY: all setup build test test-repeat experiment bench test-sanitize fuzz fuzz-long clean help

all: build

help:
	@echo "make experiment  set up, then run the paper's experiment and print where the results are"
	@echo "make test        set up, then run the whole test suite through ctest"
	@echo "make test-repeat the signal, kill, resume and MPI tests (ctest label signals) REPEAT (default 20) times in a row"
	@echo "make setup       install missing packages, fetch and prepare the data, build"
	@echo "make build       configure and build only"
	@echo "make bench       set up, then run the benchmarks (timings, not tests)"
	@echo "make test-sanitize  the suite under ASan+UBSan, threaded tests under TSan, fuzz smoke"
	@echo "make fuzz        every fuzz target for FUZZ_SECONDS (default 60) each"
	@echo "make fuzz-long   the long campaign: every target for 10^7 executions or 2 CPU-hours, new coverage into tests/fuzz/corpus"
	@echo "make clean       remove the build directory (the data cache stays)"

setup:
	@tools/setup.sh

build:
	@tools/setup.sh build

test: setup
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

REPEAT ?= 20
test-repeat: setup
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -L signals --repeat until-fail:$(REPEAT)

experiment: setup
	@tools/experiment.sh

bench: setup
	@tools/bench.sh

test-sanitize: setup
	@tools/sanitize.sh

fuzz: setup
	@tools/fuzz.sh

fuzz-long: setup
	@tools/fuzz_long.sh

clean:
	rm -rf $(BUILD) build-asan build-tsan build-fuzz

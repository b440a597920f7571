# flexsim: a thin front over CMake.  Every target that needs packages depends on `deps`, which
# installs what is missing from Debian's archive (so a fresh machine needs only `make demo` or
# `make test`).
#
#   make demo       build and run the paper's case 1, write out/case1/ and its plots
#   make test       build and run every test (unit, physics, generated-code freshness)
#   make sanitize   the test suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench      the benchmarks (bench/)
#   make generate   regenerate generated/ (MODES=0-4 LONG=0-1 by default)

MODES ?= 0-4
LONG ?= 0-1
JOBS ?= $(shell nproc)
BUILD ?= build
PYTHON := /usr/bin/python3
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

DEBS := build-essential cmake libeigen3-dev libsundials-dev libyaml-cpp-dev libgtest-dev libbenchmark-dev \
        python3 python3-sympy python3-jinja2 python3-numpy python3-matplotlib python3-mpmath python3-pytest \
        clang libclang-rt-14-dev

.PHONY: all deps build test sanitize bench generate demo fuzz clean

all: build

deps:
	@missing=""; for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

$(BUILD)/Makefile: CMakeLists.txt generated/sources.cmake
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/Makefile
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXSIM_SANITIZE=ON -DFLEXSIM_BUILD_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS) -E codegen_fresh

bench: build
	$(BUILD)/flexsim_bench_rhs --benchmark_counters_tabular=true

generate: deps
	PYTHONHASHSEED=0 $(PYTHON) codegen/generate.py --out generated --modes $(MODES) --long $(LONG) --jobs $(JOBS)

clean:
	rm -rf $(BUILD) build-asan

# flexsim: a thin front over CMake.  Every target that needs packages depends on `deps`, which
# installs what is missing from Debian's archive (so a fresh machine needs only `make demo` or
# `make test`).
#
#   make demo       build and run the paper's case 1, write out/case1/ and its plots
#   make cases      all the paper's cases (1-4, Fig. 8) and their plots into out/
#   make test       build and run every test (unit, physics, generated-code freshness)
#   make sanitize   the test suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench      the benchmarks (bench/)
#   make generate   regenerate generated/ (MODES=0-4 LONG=0-1 by default)
#   make spinup     the spin-up beam with and without geometric stiffening (docs/accuracy.md)
#   make install    install into PREFIX (default /usr/local): the command, the libraries, their
#                   headers and CMake package, the Python package, the man page (docs/install.md)
#   make deb        the same as a Debian package, $(BUILD)/flexsim_VERSION_ARCH.deb (apt-get install ./...)

MODES ?= 0-4
LONG ?= 0-1
JOBS ?= $(shell nproc)
BUILD ?= build
PYTHON := /usr/bin/python3
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

DEBS := build-essential cmake libeigen3-dev libsundials-dev libyaml-cpp-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev \
        python3 python3-sympy python3-jinja2 python3-numpy python3-matplotlib python3-mpmath python3-pytest \
        clang libclang-rt-14-dev python3-dev pybind11-dev python3-pybind11 python3-pandas python3-scipy \
        python3-dask python3-distributed python3-yaml python3-venv python3-setuptools python3-wheel \
        chromium ffmpeg

.PHONY: all deps build install deb test sanitize bench generate demo cases stress wp fuzz clean figures-motion spinup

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

# PREFIX/bin/flexsim, lib/, include/flexsim/, lib/cmake/flexsim/, lib/python3/dist-packages/flexsim/,
# share/flexsim/, share/man/ (cmake/install.cmake)
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# $(BUILD)/flexsim_VERSION_ARCH.deb: the install tree under /usr (CPack, cmake/package.cmake)
deb: build
	cd $(BUILD) && cpack

# every test but the full regeneration of generated/ (label `full`: `cd build && ctest -L full`)
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE full

# The Python module is left out: a shared object built with ASan loads into /usr/bin/python3 only
# with the ASan runtime preloaded, and its C++ core is the same libraries the C++ suites check here.
# Debug information is line tables only (-g1), compressed (-gz): enough for file:line in ASan's
# and UBSan's stack traces, while full -g made every test executable about 500 MB (16 GB for the
# build directory, which filled CI's disk; -g1 alone gives some 175 MB, most of it ASan's own).
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -gz -DNDEBUG" \
	  -DFLEXSIM_SANITIZE=ON -DFLEXSIM_BUILD_BENCH=OFF -DFLEXSIM_BUILD_PYTHON=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS) -E codegen

bench: build
	$(BUILD)/flexsim_bench_rhs --benchmark_counters_tabular=true
	$(BUILD)/flexsim_bench_phases
	$(BUILD)/flexsim_bench_phases --chain paper1 10 100 1000
	$(BUILD)/flexsim_bench_accel scenes/case1.yaml 100000
	$(BUILD)/flexsim_bench_kernel_call

generate: deps
	PYTHONHASHSEED=0 $(PYTHON) codegen/generate.py --out generated --modes $(MODES) --long $(LONG) --jobs $(JOBS)

demo: build
	$(BUILD)/flexsim run scenes/case1.yaml --out out/case1 --force
	$(PYTHON) tools/plot.py out/case1

# the paper's cases 1-4 and Fig. 8, with their figures, into out/
cases: build
	for s in case1 case2 case2_rigid case3 case4 fig8; do $(BUILD)/flexsim run scenes/$$s.yaml --out out/$$s --force || exit 1; done
	$(PYTHON) tools/plot.py out/case1
	$(PYTHON) tools/plot.py out/case2 --compare out/case2_rigid
	for s in case3 case4 fig8; do $(PYTHON) tools/plot.py out/$$s || exit 1; done

# the README's animation of case 3 and the viewer's screenshot in docs/outputs.md
figures-motion: build
	$(BUILD)/flexsim run scenes/case3.yaml --out out/case3 --force
	$(BUILD)/flexsim animate out/case3 --out docs/figures/case3.gif --magnify 20 --duration 12 --fps 12 --width 480
	$(PYTHON) tests/viewer_test.py $(BUILD)/flexsim . --screenshot docs/figures/viewer.png
	$(PYTHON) tests/viewer3d_test.py $(BUILD)/flexsim . --screenshot docs/figures/viewer3d.png

# stiff and extreme cases under every integrator (docs/stress.md); QUICK=1 shortens the long ones
stress: build
	$(PYTHON) tools/stress.py --build $(BUILD) --out out/stress --timeout 300 $(if $(QUICK),--quick)

# the Kane-Ryan-Banerjee spin-up beam with geometric stiffening at 1-4 modes and without it:
# the convergence table of docs/accuracy.md and docs/figures/spinup_beam.png
spinup: build
	$(PYTHON) tools/spinup.py --build $(BUILD) --out out/spinup

# work-precision studies of the paper's cases (docs/accuracy.md), about 20 minutes
wp: build
	for spec in "case1 100" "case2 30" "case3 200" "case4 200" "fig8 60"; do set -- $$spec; \
	  $(BUILD)/flexsim wp scenes/$$1.yaml --out out/wp/$$1 --t-end $$2 || exit 1; \
	  $(PYTHON) tools/plot_wp.py out/wp/$$1 || exit 1; done

clean:
	rm -rf $(BUILD) build-asan build-pip

# flexsim against MuJoCo 2.2 and Simbody 3.7 on the same planar rigid chain (bench/peers_bench.cpp)
# and against MuJoCo, Simbody and DART 6.12 on the spatial one (bench/peers_spatial_bench.cpp), in
# their own build folder.  Installs the engines' Debian packages if they are missing.
PEER_DEBS := libmujoco-dev libsimbody-dev libdart-dev
PEERS_BUILD ?= build-peers

# whole runs (bench/whole_runs.py, docs/performance.md): the targets of issue 16 with the error
# each reached, and every paper scene; BASELINE=OTHER/flexsim (main's build) for the CPU ratios
.PHONY: bench-runs
bench-runs: build
	$(PYTHON) bench/whole_runs.py --build $(BUILD) $(if $(BASELINE),--baseline $(BASELINE)) $(if $(QUICK),--quick)

.PHONY: bench-peers
bench-peers: deps
	@missing=""; for p in $(PEER_DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	cmake -S . -B $(PEERS_BUILD) -DCMAKE_BUILD_TYPE=Release -DFLEXSIM_BUILD_PEERS=ON -DFLEXSIM_BUILD_TESTS=OFF
	cmake --build $(PEERS_BUILD) -j $(JOBS) --target flexsim_bench_peers flexsim_bench_peers_spatial
	$(PEERS_BUILD)/flexsim_bench_peers
	$(PEERS_BUILD)/flexsim_bench_peers_spatial

# make fuzz: libFuzzer (clang, ASan + UBSan) on the scene parser for FUZZ_SECONDS, starting from
# the test scenes; the corpus it grows and any crash file stay in build-fuzz/, not in the tree.
FUZZ_SECONDS ?= 60
FUZZ_BUILD := build-fuzz

fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXSIM_BUILD_FUZZ=ON \
	  -DFLEXSIM_BUILD_TESTS=OFF -DFLEXSIM_BUILD_BENCH=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target scene_fuzz
	rm -rf $(FUZZ_BUILD)/corpus && mkdir -p $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/crashes
	cp tests/scenes/good/*.yaml tests/scenes/bad/*.yaml $(FUZZ_BUILD)/corpus/
	if ls scenes/*.yaml >/dev/null 2>&1; then cp scenes/*.yaml $(FUZZ_BUILD)/corpus/; fi
	$(FUZZ_BUILD)/scene_fuzz -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  -dict=fuzz/scene.dict -artifact_prefix=$(FUZZ_BUILD)/crashes/ $(FUZZ_BUILD)/corpus

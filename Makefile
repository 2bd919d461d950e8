# Thin convenience targets over CMake. The two a new user needs:
#   make demo   installs what is missing, builds, runs the default office scenario
#   make test   installs what is missing, builds, runs every test
# CMAKE_ARGS is passed to the configure step, e.g. make test CMAKE_ARGS=-DCAMNET_UNITY_BUILD=OFF
# (one translation unit per file: faster edit-compile loops, a slower cold build).
PRESET ?= release
BUILD_DIR ?= build/$(PRESET)
JOBS ?= $(shell nproc)
CAMNET := $(BUILD_DIR)/bin/camnet

# The sanitizer and fuzzing builds (docs/reliability.md):
#   make test PRESET=asan   the whole suite under ASan + UBSan (clang; a cold build is long)
#   make fuzz               every libFuzzer target for FUZZ_SECONDS each (default 600)
#   make killtest           SIGKILL at random moments of map/compare/calibrate/simulate
FUZZ_SECONDS ?= 600
KILLS ?= 52

.PHONY: all deps deps-asan configure build test demo bench format clean fuzz killtest

all: build

# The asan preset and make fuzz also need clang with its sanitizer and libFuzzer runtimes.
deps:
	@bash apps/scripts/install_deps.sh $(if $(filter asan,$(PRESET)),asan)

deps-asan:
	@bash apps/scripts/install_deps.sh asan

configure:
	@cmake --preset $(PRESET) $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

fuzz: deps-asan
	@cmake --preset asan >/dev/null
	@cmake --build build/asan -j $(JOBS) --target fuzz_targets
	@FUZZ_SECONDS=$(FUZZ_SECONDS) bash apps/scripts/fuzz.sh build/asan $(FUZZ_TARGETS)

killtest: deps build
	@/usr/bin/python3 apps/scripts/kill_test.py --camnet $(CAMNET) --kills $(KILLS)

demo: deps build
	@bash apps/scripts/demo.sh $(CAMNET) out/demo

bench: deps build
	@for b in $(BUILD_DIR)/bench/bench_*; do echo "== $$b"; $$b; done

format:
	@clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	@rm -rf build

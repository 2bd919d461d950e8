# Thin convenience targets over CMake. The two a new user needs:
#   make demo   installs what is missing, builds, runs the default office scenario
#   make test   installs what is missing, builds, runs every test
PRESET ?= release
BUILD_DIR ?= build/$(PRESET)
JOBS ?= $(shell nproc)
CAMNET := $(BUILD_DIR)/bin/camnet

.PHONY: all deps configure build test demo bench format clean

all: build

deps:
	@bash apps/scripts/install_deps.sh

configure:
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: deps build
	@bash apps/scripts/demo.sh $(CAMNET) out/demo

bench: deps build
	@for b in $(BUILD_DIR)/bench/bench_*; do echo "== $$b"; $$b; done

format:
	@clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	@rm -rf build

# SPDX-License-Identifier: GPL-3.0-or-later
# A thin wrapper over CMake presets (as Neovim's Makefile is over CMake).
#   make demo   install deps, build, run the paper-labyrinth comparison
#   make test   install deps, build, run every test through ctest
MAKEFLAGS += --no-print-directory
PRESET ?= release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
BUILD_DIR_release := build
BUILD_DIR_debug := build-debug
BUILD_DIR_asan := build-asan
BUILD_DIR_fuzz := build-asan
BUILD_DIR := $(BUILD_DIR_$(PRESET))
FUZZYNAV := $(BUILD_DIR)/bin/fuzzynav

.PHONY: format-check all deps configure build test demo bench format clean fuzz

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	@ctest --preset $(PRESET) -j $(JOBS)

demo: build
	@scripts/demo $(FUZZYNAV)

bench: build
	@for b in $(BUILD_DIR)/bin/bench_*; do [ -x "$$b" ] && "$$b"; done; true

# make fuzz FUZZ_SECONDS=N: builds the libFuzzer targets (the fuzz preset: the asan preset's
# clang build in build-asan, which `make test PRESET=asan` also uses) and runs each for N seconds
# (FUZZ_JOBS at a time); fails on a crash, leak, timeout or OOM (docs/reliability.md).
FUZZ_SECONDS ?= 60
FUZZ_JOBS ?= 1
fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)
	@FUZZ_JOBS=$(FUZZ_JOBS) fuzz/run-fuzzers $(BUILD_DIR_fuzz) $(FUZZ_SECONDS)

SOURCE_DIRS = apps bench common control dsl examples experiment export_c fuzz fuzzy_engine nav report sim tests tune vehicle

format:
	@find $(SOURCE_DIRS) \( -name '*.cpp' -o -name '*.hpp' \) -print0 | xargs -0 clang-format -i

# Fails (and lists the files) when a source does not follow .clang-format; `make format` fixes it.
format-check:
	@bad=$$(find $(SOURCE_DIRS) \( -name '*.cpp' -o -name '*.hpp' \) | sort | while read -r f; do \
	  clang-format --dry-run -Werror "$$f" >/dev/null 2>&1 || echo "  $$f"; done); \
	if [ -n "$$bad" ]; then echo "not formatted as .clang-format says (run: make format):"; echo "$$bad"; exit 1; fi
	@heavy=$$(grep -l '#include <CLI/CLI.hpp>' apps/*.cpp apps/*.hpp fuzz/*.cpp 2>/dev/null | grep -v '^apps/main.cpp$$'); \
	if [ -n "$$heavy" ]; then echo "include <CLI/App.hpp>, not <CLI/CLI.hpp> (apps/cli_options.hpp says why):"; echo "$$heavy"; exit 1; fi
	@unlicensed=$$(find $(SOURCE_DIRS) \( -path '*/corpus/*' -o -path '*/data/*' \) -prune -o \
	  \( -name '*.cpp' -o -name '*.hpp' \) -type f -print | sort | xargs grep -L 'SPDX-License-Identifier'); \
	if [ -n "$$unlicensed" ]; then echo "no SPDX licence line (run: scripts/add-spdx-headers):"; echo "$$unlicensed"; exit 1; fi

clean:
	@rm -rf build build-debug build-asan build-fuzz

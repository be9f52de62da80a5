# SPDX-License-Identifier: GPL-3.0-or-later
# A thin front over CMake (see CMakePresets.json). `make demo` and `make test` each
# install any missing Debian package first (scripts/install-deps.sh), then build.
.PHONY: all deps build demo test test-sanitize fuzz bench docs clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release

demo: build
	@scripts/demo.sh build/release/delfs

test: build
	@scripts/run-tests.sh release

# The whole suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc).
test-sanitize: deps
	@cmake --preset sanitize >/dev/null
	@cmake --build --preset sanitize
	@scripts/run-tests.sh sanitize

# libFuzzer targets (clang), each run FUZZ_SECONDS on a seed corpus (scripts/fuzz.sh).
FUZZ_SECONDS ?= 60
fuzz:
	@scripts/install-deps.sh --fuzz
	@FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/fuzz.sh

# The benchmarks (bench/run.py): writes BENCHMARKS.md and bench/scaling.svg. About 70
# minutes on 2 cores with BENCH_ARGS="--before REV" (REV's delfs-bench built in a git
# worktree under build/ and measured in the same run, interleaved); BENCH_ARGS=--quick is a
# smoke run of a few minutes. `bench/run.py --help` lists the options.
BENCH_ARGS ?=
bench: build
	@scripts/install-deps.sh --bench
	@python3 bench/run.py $(BENCH_ARGS)

# The user guide (docs/*.md, mkdocs.yml) and the C++ API reference (Doxygen, Doxyfile) into
# build/docs (open build/docs/index.html; the API is build/docs/api/index.html), then the
# links, anchors and figures of README.md and docs/ checked (scripts/check_docs.py).
docs: deps
	@mkdocs build --strict --quiet -d build/docs
	@doxygen Doxyfile
	@/usr/bin/python3 scripts/check_docs.py --site build/docs
	@echo "docs: build/docs/index.html (the C++ API: build/docs/api/index.html)"

clean:
	rm -rf build out

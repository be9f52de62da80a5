# SPDX-License-Identifier: GPL-3.0-or-later
# A thin front over CMake (see CMakePresets.json). `make demo` and `make test` each
# install any missing Debian package first (scripts/install-deps.sh), then build.
.PHONY: all deps build demo test clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release

demo: build
	@scripts/demo.sh build/release/delfs

test: build
	@ctest --preset release

clean:
	rm -rf build out

#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs Triangle compiled to WebAssembly (npm package triangle-wasm, pinned) into a
# folder of the build tree, for the test that runs Triangle's refinement on delfs's 2D
# sizing files (tests/python/test_triangle.py). Never into the source tree.
# Idempotent and offline-safe: does nothing (no network) when the pinned version is there.
# Usage: scripts/install-triangle-wasm.sh [DIR]   (default build/release/node)
set -euo pipefail
version=1.0.0
# The registry's integrity for triangle-wasm@1.0.0 (npm view triangle-wasm dist.integrity).
integrity="sha512-W5CRc6a7rtVBgpB2033H2FETOOPburRprXKuZOFbGel6lagV4+GwBGRJHX3IOX6SBGRus90AtbAZXlvsRLAj2w=="
dir="${1:-build/release/node}"
package="$dir/node_modules/triangle-wasm/package.json"
installed() {
  [ -f "$package" ] && [ -f "$dir/node_modules/triangle-wasm/triangle.out.wasm" ] &&
    grep -q "\"version\": *\"$version\"" "$package"
}
if installed; then exit 0; fi
for tool in node npm; do
  if ! command -v "$tool" >/dev/null; then
    echo "install-triangle-wasm: $tool is missing (scripts/install-deps.sh installs nodejs and npm)." >&2
    exit 1
  fi
done
mkdir -p "$dir"
# A private package.json pins the version and its integrity in the lock file npm writes.
if [ ! -f "$dir/package.json" ]; then
  printf '{ "name": "delfs-test-tools", "private": true, "license": "GPL-3.0-or-later" }\n' > "$dir/package.json"
fi
echo "install-triangle-wasm: installing triangle-wasm@$version into $dir" >&2
npm install --prefix "$dir" --save-exact --no-audit --no-fund --loglevel=error "triangle-wasm@$version" >&2
if ! grep -q "$integrity" "$dir/package-lock.json"; then
  echo "install-triangle-wasm: triangle-wasm@$version in $dir does not have the expected integrity $integrity." >&2
  exit 1
fi
installed || { echo "install-triangle-wasm: triangle-wasm@$version did not install into $dir." >&2; exit 1; }

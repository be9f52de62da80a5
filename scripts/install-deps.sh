#!/usr/bin/env bash
# Installs the Debian 12 packages delfs needs to build and test, if any is missing.
# Idempotent: does nothing (and needs no network) when everything is there.
# Usage: scripts/install-deps.sh [--fuzz | --bench]
# tetgen, gmsh and python3-meshio are the real tools the output tests run on our files;
# python3-gmsh is gmsh's Python API (Result.sizing_at as gmsh's size callback).
set -euo pipefail
pkgs=(build-essential cmake ninja-build libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libcli11-dev nlohmann-json3-dev libfmt-dev libgtest-dev python3
      tetgen gmsh python3-meshio python3-gmsh
      pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib nodejs
      libcairo2-dev pkg-config fonts-dejavu-core)
# libcairo2-dev draws and encodes the PNG pictures (src/io/png_picture.cpp), in DejaVu Sans.
# The Python module (pybind11, numpy) and its tests (pytest, matplotlib for the example);
# nodejs and npm run Triangle compiled to WebAssembly (scripts/install-triangle-wasm.sh).
# npm only when no npm is there: some nodejs builds (NodeSource's) bundle their own, and
# Debian's npm package conflicts with them.
if ! command -v npm >/dev/null; then pkgs+=(npm); fi
# mkdocs and doxygen build the documentation (`make docs`) and its test (docs.build).
pkgs+=(mkdocs doxygen)
# --fuzz adds clang and its runtime (libFuzzer, sanitizers) for `make fuzz`.
if [ "${1:-}" = "--fuzz" ]; then pkgs+=(clang libclang-rt-14-dev); fi
# --bench adds perf and heaptrack, for the time and memory profiles of BENCHMARKS.md
# (`make bench`), and scipy
# for bench/face_vertices.py (how far face vertices lie from the subsegments).
if [ "${1:-}" = "--bench" ]; then pkgs+=(linux-perf heaptrack python3-scipy); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

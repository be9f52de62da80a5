#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the test suite of one CMake preset (default: release) through CTest.
# Tests that read the real input files (not part of the repository; by default the
# project's ../shared/data beside the checkout, or DELFS_DATA_DIR) carry the CTest label
# `needs-data`. When that folder is absent they are left out, and the run says how many;
# under CI (CI=true) a missing folder is an error, so CI always runs them.
# Usage: scripts/run-tests.sh [PRESET] [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
shift || true
data="${DELFS_DATA_DIR:-$PWD/../shared/data}"
if [ -d "$data/2d" ] && [ -d "$data/3d" ]; then
  DELFS_DATA_DIR="$(cd "$data" && pwd)"
  export DELFS_DATA_DIR
  exec ctest --preset "$preset" "$@"
fi
if [ "${CI:-}" = "true" ]; then
  echo "run-tests: error: the real input files are not in $data (CI=true: they must be; set DELFS_DATA_DIR)." >&2
  exit 1
fi
needs=$(ctest --preset "$preset" -N -L needs-data | sed -n 's/^Total Tests: *//p')
rc=0
ctest --preset "$preset" -LE needs-data "$@" || rc=$?
echo "run-tests: ${needs:-0} tests need ../shared/data and were not run (no folder $data); set DELFS_DATA_DIR to run them."
exit $rc

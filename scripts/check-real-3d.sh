#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Theorems 4 and 5 on the real 3D files too costly for `make test` (docs/testing.md, "The real test
# files"): for each, `delfs estimate` then `delfs check` against the brute-force oracle,
# which exits 1 if any bound fails. CI runs it after the test suite (.ci/run).
# Usage: [DELFS=build/release/delfs] scripts/check-real-3d.sh ["FILE [OPTIONS]" ...]
set -euo pipefail
cd "$(dirname "$0")/.."
delfs="${DELFS:-build/release/delfs}"
data="${DELFS_DATA_DIR:-../shared/data}/3d"
out=build/check-real-3d
rm -rf "$out"
mkdir -p "$out"

# file, then the options both commands take.
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then
  runs=("fandisk.off --merge-coplanar" "joint.off" "casting.off" "anchor.off")
fi
status=0
for run in "${runs[@]}"; do
  read -r file options <<<"$run"
  name="${file%.*}"
  start=$(date +%s)
  # shellcheck disable=SC2086  # options are words
  if ! "$delfs" estimate "$data/$file" $options -o "$out/$name" --no-svg --no-vtu -q; then
    echo "check-real-3d: $file: delfs estimate failed" >&2
    status=1
    continue
  fi
  mid=$(date +%s)
  # shellcheck disable=SC2086
  if "$delfs" check "$data/$file" "$out/$name/$name.1.node" $options > "$out/$name.check.txt"; then
    verdict="all bounds hold"
  else
    verdict="A BOUND FAILS"
    status=1
  fi
  end=$(date +%s)
  vertices=$(awk '!/^#/ {print $1; exit}' "$out/$name/$name.1.node")
  echo "check-real-3d: $file $options: $vertices vertices, estimate $((mid - start)) s," \
       "check $((end - mid)) s: $verdict"
  sed 's/^/  /' "$out/$name.check.txt"
done
exit $status

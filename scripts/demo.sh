#!/usr/bin/env bash
# The demo behind `make demo`: runs delfs on the built-in examples and checks each result
# against the brute-force oracle. Usage: scripts/demo.sh PATH/TO/delfs
set -euo pipefail
delfs="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/out/demo"
mkdir -p "$out"
for f in "$root"/examples/2d/*.poly; do
  name="$(basename "$f" .poly)"
  echo "== delfs estimate examples/2d/$name.poly -o out/demo"
  "$delfs" estimate "$f" -o "$out"
  echo "== delfs check examples/2d/$name.poly out/demo/$name.1.node"
  "$delfs" check "$f" "$out/$name.1.node"
  echo
done
echo "Results and pictures are in $out (open the .svg files in a browser)."

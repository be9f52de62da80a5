#!/usr/bin/env bash
# The demo behind `make demo`: runs delfs on the built-in examples (a 2D comb, and the
# paper's four 3D examples), checks every result against the brute-force oracle, and prints
# the wheel's vertex counts after each step beside the paper's Table 1.
# Usage: scripts/demo.sh PATH/TO/delfs
set -euo pipefail
delfs="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/out/demo"
rm -rf "$out"
mkdir -p "$out"
cd "$root"

for f in examples/2d/*.poly; do
  name="$(basename "$f" .poly)"
  echo "== delfs estimate $f -o out/demo"
  "$delfs" estimate "$f" -o "$out"
  echo "== delfs check $f out/demo/$name.1.node"
  "$delfs" check "$f" "$out/$name.1.node"
  echo
done

echo "== delfs example all -o out/demo"
"$delfs" example all -o "$out"
for name in three-squares pyramid wheel nonconvex; do
  echo
  echo "== delfs estimate out/demo/$name.poly -o out/demo"
  "$delfs" estimate "$out/$name.poly" -o "$out"
  echo "== delfs check out/demo/$name.poly out/demo/$name.1.node"
  "$delfs" check "$out/$name.poly" "$out/$name.1.node"
done

echo
echo "== the wheel with Step 2a in halves"
mkdir -p "$out/halves"
"$delfs" estimate "$out/wheel.poly" -o "$out/halves" --step2a halves --no-svg -q
"$delfs" check "$out/wheel.poly" "$out/halves/wheel.1.node" -q && echo "  Theorems 4 and 5 hold (delfs check)"

echo
python3 - "$out/wheel.lfs.json" "$out/halves/wheel.lfs.json" <<'PY'
import json, sys
paper = [72, 202, 518, 2051, 11351]
runs = [json.load(open(p)) for p in sys.argv[1:]]
print("The wheel (Example 2): vertices after each step, beside the paper's Table 1")
print("  %-30s %8s %8s %8s %8s %8s" % ("", "0", "1a", "1b", "2a", "2b"))
print("  %-30s %8d %8d %8d %8d %8d" % tuple(["paper, Table 1"] + paper))
for label, run in zip(["delfs, Step 2a in fourths", "delfs, Step 2a in halves"], runs):
    counts = [s["vertices"] for s in run["steps"]]
    print("  %-30s %8d %8d %8d %8d %8d" % tuple([label] + counts))
print("  (our wheel is rebuilt from the paper's description: it has %d input points, the"
      % runs[0]["counts"]["input_points"])
print("   paper's 72; see docs/algorithm.md, 'The paper's examples')")
PY
echo
echo "Results and pictures are in $out:"
echo "  NAME.png: where it is thin, coloured by the estimate, the thin spots numbered as"
echo "  delfs report numbers them; NAME.html: the same in a browser (rotate, zoom, values);"
echo "  2D: NAME.svg; 3D: NAME.overview.svg, NAME.step-S.svg (all faces after step S),"
echo "  NAME.face-F.step-S.svg (face F after step S, as in the paper's Figures 23-29)."

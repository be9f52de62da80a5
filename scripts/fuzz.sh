#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang) in build/fuzz and runs each for FUZZ_SECONDS
# (default 60), or for FUZZ_RUNS executions when that is set, one target at a time with one
# job, on a seed corpus made from ../shared/data, tests/data/bad and tests/data/quirks (a
# .poly whose points are in a .node beside it is one seed: the .poly, a NUL byte, the .node).
# Exits non-zero on the first finding; the reproducer is left in build/fuzz/findings/TARGET/.
# Usage: FUZZ_SECONDS=60 scripts/fuzz.sh [TARGET...]   FUZZ_RUNS=10000000 scripts/fuzz.sh ...
# (FUZZ_RUNS with FUZZ_SECONDS: whichever comes first). FUZZ_MAX_LEN (default 65536) is
# libFuzzer's -max_len, FUZZ_TIMEOUT (default 20 s, wall clock) its -timeout: a starved
# process (run under nice while the machine compiles) can pass it on a fast input.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
build=build/fuzz
data="${DELFS_DATA_DIR:-../shared/data}"  # absent: the seeds of the repository only
cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(parse_triangle_poly parse_triangle_node parse_tetgen_poly parse_tetgen_smesh
           parse_off parse_stl read_validate_estimate)
fi
cmake --build "$build" -j 2 --target "${targets[@]/#/fuzz_}"

# seed_files TARGET: the files whose format the target reads.
seed_files() {
  local pattern
  case "$1" in
    parse_triangle_poly) pattern='2d/*.poly' ;;
    parse_triangle_node) pattern='*.node' ;;
    parse_tetgen_poly) pattern='3d/*.poly' ;;
    parse_tetgen_smesh) pattern='*.smesh' ;;
    parse_off) pattern='*.off' ;;
    parse_stl) pattern='*.stl' ;;
  esac
  find "$data" tests/data/bad tests/data/quirks examples -type f -path "*$pattern" 2>/dev/null || true
  case "$1" in
    parse_triangle_poly) find tests/data/bad tests/data/quirks -name '*.poly' ;;
    parse_tetgen_poly) find tests/data/bad tests/data/quirks -name '*.poly'; find examples/3d -name '*.poly' ;;
    parse_tetgen_smesh) find tests/data/quirks -name '*.smesh' ;;
    parse_off) find tests/data/quirks -name '*.off' ;;
  esac
}

# companion_seeds TARGET CORPUS: NAME.poly, a NUL byte, NAME.node, for the .poly readers.
companion_seeds() {
  local poly node i=0
  case "$1" in parse_triangle_poly|parse_tetgen_poly) ;; *) return 0 ;; esac
  for poly in tests/data/io/zero_points.poly tests/data/io/zero_points3.poly \
              tests/data/quirks/*.poly; do
    node="${poly%.poly}.node"
    [ -f "$node" ] || continue
    { cat "$poly"; printf '\0'; cat "$node"; } > "$2/companion-$i"
    i=$((i + 1))
  done
}

# The pipeline target's first byte picks the format (fuzz/read_validate_estimate.cpp);
# its seeds are the small files (under 4 kB), so each run ends quickly.
pipeline_seeds() {
  local corpus="$1" i=0 file byte
  for spec in 0:parse_triangle_poly 1:parse_triangle_node 2:parse_tetgen_poly \
              3:parse_tetgen_smesh 4:parse_off 5:parse_stl; do
    byte="${spec%%:*}"
    while IFS= read -r file; do
      [ "$(stat -c %s "$file")" -le 4096 ] || continue
      { printf "\\$(printf %03o "$byte")"; cat "$file"; } > "$corpus/seed-$i"
      i=$((i + 1))
    done < <(seed_files "${spec#*:}" | sort -u)
  done
}

summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  if [ "$t" = read_validate_estimate ]; then
    pipeline_seeds "$corpus"
  else
    seed_files "$t" | sort -u | while IFS= read -r f; do cp "$f" "$corpus/"; done
    companion_seeds "$t" "$corpus"
  fi
  log="$build/$t.log"
  if [ -n "${FUZZ_RUNS:-}" ]; then
    # With FUZZ_SECONDS too, whichever ends first.
    budget=(-runs="$FUZZ_RUNS")
    [ -n "${FUZZ_SECONDS:-}" ] && budget+=(-max_total_time="$FUZZ_SECONDS")
    echo "fuzz: $t for $FUZZ_RUNS executions ($(ls "$corpus" | wc -l) files in the corpus)"
  else
    budget=(-max_total_time="$seconds")
    echo "fuzz: $t for $seconds s ($(ls "$corpus" | wc -l) files in the corpus)"
  fi
  if ! "$build/fuzz_$t" "$corpus" "${budget[@]}" -max_len="${FUZZ_MAX_LEN:-65536}" -timeout="${FUZZ_TIMEOUT:-20}" \
        -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    echo "fuzz: $t found a problem; reproducer in $findings/" >&2
    exit 1
  fi
  runs=$(grep -o 'Done [0-9]* runs' "$log" | tail -1 | awk '{print $2}')
  summary+=("$t: ${runs:-?} executions, no finding")
done
printf 'fuzz: %s\n' "${summary[@]}"

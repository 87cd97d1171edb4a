#!/usr/bin/env bash
# Whole-process speed at 1M points: `connect2d reconstruct` on a file of dense curve samples
# (parsing, reconstruction and writing the JSON included) against connect2d_parse_and_triangulate,
# a program that only parses the same file and builds CGAL's Delaunay_triangulation_2 of it, run
# in turn so that the ratio is taken run by run. Target: within 2.0x of it (median ratio).
# Also the uniform-random workload, where the stages after the triangulation do the most work.
# Usage: scripts/bench-whole.sh [BUILD_DIR]   (environment: RUNS, default 5; N, default 1000000)
#   Uses farm-bench when it is installed (medians, min, max, peak memory, paired ratios);
#   otherwise times each command RUNS times with /usr/bin/time and prints the medians.
set -euo pipefail
build="${1:-$(dirname "$0")/../build/release}"
runs="${RUNS:-5}"
n="${N:-1000000}"
bin="$build/bin"
for program in connect2d connect2d_bench connect2d_parse_and_triangulate; do
  [ -x "$bin/$program" ] || { echo "bench-whole: $bin/$program is missing (build with benchmarks and CGAL)" >&2; exit 2; }
done
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# Median wall seconds and peak MiB of "$@" over $runs runs.
measure() {
  local walls="" peaks=""
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$dir/time" "$@" >/dev/null
    read -r wall peak <"$dir/time"
    walls+="$wall"$'\n'
    peaks+="$peak"$'\n'
  done
  printf '%s s, peak %s MiB' "$(printf '%s' "$walls" | median)" \
    "$(printf '%s' "$peaks" | median | awk '{ printf "%.0f", $1 / 1024 }')"
}

for workload in curve uniform; do
  file="$dir/$workload.txt"
  "$bin/connect2d_bench" --write-points "$workload" "$n" "$file"
  echo "== $workload, $n points ($(du -h "$file" | cut -f1)): connect2d reconstruct vs parse and triangulate"
  if command -v farm-bench >/dev/null; then
    farm-bench -n "$runs" --timeout 900 --vs "$bin/connect2d_parse_and_triangulate $file" -- \
      "$bin/connect2d" reconstruct "$file" -o "$dir/out.json"
  else
    echo "connect2d reconstruct:   $(measure "$bin/connect2d" reconstruct "$file" -o "$dir/out.json")"
    echo "parse and triangulate:   $(measure "$bin/connect2d_parse_and_triangulate" "$file")"
  fi
done

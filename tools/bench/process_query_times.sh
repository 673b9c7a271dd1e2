#!/usr/bin/env bash
# The query seconds a whole vkisect process reports (--timing's query line,
# which includes creating the query's pipelines), --backend gpu, for two
# builds side by side: each query once per build untimed (filling Mesa's
# disk cache), then three times per build alternated; the best of three
# each, and their ratio (BENCHMARKS.md, "Pipeline creation").
#
#   tools/bench/process_query_times.sh BUILD_A BUILD_B
#
# Inputs, written with awk into a temporary directory: 3D, 16,000 and
# 100,000 segments of length 0.5 in the unit cube against UV spheres of
# 4,080 and 159,200 triangles; 2D, 20,000 and 100,000 segments of length
# 0.05 in the unit square (the bench's map).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 BUILD_A BUILD_B" >&2; exit 2; }
A="$(realpath "$1")/bin/vkisect"
B="$(realpath "$2")/bin/vkisect"
for cli in "$A" "$B"; do
  [ -x "$cli" ] || { echo "process_query_times.sh: no $cli (build first)" >&2; exit 2; }
done
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# shellcheck source=bench_inputs.sh
. "$(dirname "$0")/bench_inputs.sh"
segments3d 100000 5 0.5 > "$dir/segs100k.csv"
head -16000 "$dir/segs100k.csv" > "$dir/segs16k.csv"
uv_sphere 60 35 > "$dir/sphere4k.obj"
uv_sphere 400 200 > "$dir/sphere160k.obj"
segments2d 100000 1 0.05 centred > "$dir/map100k.csv"
head -20000 "$dir/map100k.csv" > "$dir/map20k.csv"

# The query seconds of one run: the last "... pairs in S s" line of --timing.
query_seconds() {
  local cli=$1
  shift
  (cd "$dir" && "$cli" "$@" --backend gpu --timing -o /dev/null 2>&1) | grep -E "pairs in [0-9.]+ s" | tail -1 |
    sed -E 's/.* in ([0-9.]+) s.*/\1/'
}
row() { # label args...
  local label=$1
  shift
  query_seconds "$A" "$@" > /dev/null
  query_seconds "$B" "$@" > /dev/null
  local a=() b=()
  for _ in 1 2 3; do
    a+=("$(query_seconds "$A" "$@")")
    b+=("$(query_seconds "$B" "$@")")
  done
  local best_a best_b
  best_a=$(printf '%s\n' "${a[@]}" | sort -g | head -1)
  best_b=$(printf '%s\n' "${b[@]}" | sort -g | head -1)
  echo "| $label | $best_a | $best_b | $(awk -v a="$best_a" -v b="$best_b" 'BEGIN { printf "%.2f", a / b }') |"
}

echo "device: $("$B" info | grep chosen | sed 's/^ *[0-9]*: //; s/  <- chosen//')"
echo
echo "| query | $1 s | $2 s | ratio |"
echo "| --- | ---: | ---: | ---: |"
row "segtri 16k x 4080, all pairs, count" segtri segs16k.csv sphere4k.obj --accel off --mode count
row "segtri 16k x 4080, all pairs, closest" segtri segs16k.csv sphere4k.obj --accel off --mode closest
row "segtri 16k x 4080, all pairs, any" segtri segs16k.csv sphere4k.obj --accel off --mode any
row "segtri 16k x 4080, all pairs, hits" segtri segs16k.csv sphere4k.obj --accel off --mode hits
row "segtri 100k x 159k, BVH, closest" segtri segs100k.csv sphere160k.obj --accel on --mode closest
row "segtri 100k x 159k, BVH, any" segtri segs100k.csv sphere160k.obj --accel on --mode any
row "segtri 100k x 159k, BVH, count" segtri segs100k.csv sphere160k.obj --accel on --mode count
row "segtri 100k x 159k, BVH, hits" segtri segs100k.csv sphere160k.obj --accel on --mode hits
row "seg2d 20k self, all pairs, count" seg2d map20k.csv --accel off --mode count
row "seg2d 20k self, all pairs, hits" seg2d map20k.csv --accel off --mode hits
row "seg2d 20k x 20k rays, all pairs, closest" seg2d map20k.csv map20k.csv --rays --accel off --mode closest
row "seg2d 100k self, groups, count" seg2d map100k.csv --accel on --mode count
row "seg2d 100k self, groups, hits" seg2d map100k.csv --accel on --mode hits
row "seg2d 20k rays x 100k, BVH, closest" seg2d map20k.csv map100k.csv --rays --accel on --mode closest

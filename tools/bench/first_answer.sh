#!/usr/bin/env bash
# Process start to first result: the vkisect CLI on small queries of every
# mode, cold (Mesa's disk shader cache off: MESA_SHADER_CACHE_DISABLE=true)
# and warm (after a run that filled it), on --backend gpu, cpu and auto
# (BENCHMARKS.md, "First answers and the backend choice").
#
#   tools/bench/first_answer.sh [BUILD_DIR]   (default: build)
#
# Inputs, written with awk into a temporary directory: 2D, 2000 x 2000
# segments of length 0.1 in the unit square (4e6 pairs); 3D, 5000
# segments of length 0.5 in the unit cube against a UV sphere of 60 x 50
# (5,880 triangles, 2.9e7 pairs), the size of the cow model the cold-start
# issue measured. Prints one markdown row per query: median of three wall
# times each, in seconds.
set -euo pipefail
build=${1:-build}
cli="$build/bin/vkisect"
[ -x "$cli" ] || { echo "first_answer.sh: no $cli (build first)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# shellcheck source=bench_inputs.sh
. "$(dirname "$0")/bench_inputs.sh"
segments2d 2000 1 0.1 > "$dir/a.csv"
segments2d 2000 2 0.1 > "$dir/b.csv"
segments3d 5000 3 0.5 > "$dir/segs.csv"
uv_sphere 60 50 > "$dir/sphere.obj"

# Median of three wall times of "$@" (output discarded), in seconds.
median_time() {
  local times=()
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1 || { echo "first_answer.sh: failed: $*" >&2; exit 1; }
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')")
  done
  printf '%s\n' "${times[@]}" | sort -g | sed -n 2p | xargs printf '%.3f'
}

echo "device: $("$cli" info | grep chosen | sed 's/^ *[0-9]*: //; s/  <- chosen//')"
echo
echo "| query | backend | cold s | warm s |"
echo "| --- | --- | --- | --- |"
row() { # label backend args...
  local label=$1 backend=$2
  shift 2
  local cold warm
  cold=$(MESA_SHADER_CACHE_DISABLE=true median_time "$cli" "$@" --backend "$backend")
  "$cli" "$@" --backend "$backend" > /dev/null 2>&1 # fills the cache
  warm=$(median_time "$cli" "$@" --backend "$backend")
  echo "| $label | $backend | $cold | $warm |"
}
echo "| vkisect info | - | $(MESA_SHADER_CACHE_DISABLE=true median_time "$cli" info) | $(median_time "$cli" info) |"
for mode in hits closest count pairs; do
  for backend in gpu cpu auto; do
    row "seg2d 2000 x 2000 --mode $mode" "$backend" seg2d "$dir/a.csv" "$dir/b.csv" --mode "$mode"
  done
done
for mode in hits closest any count pairs; do
  for backend in gpu cpu auto; do
    row "segtri 5000 x 5880 --mode $mode" "$backend" segtri "$dir/segs.csv" "$dir/sphere.obj" --mode "$mode"
  done
done

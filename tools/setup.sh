#!/usr/bin/env bash
# Installs the Debian packages vkisect needs (only those missing), then
# configures and builds into build/. Usage: tools/setup.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

packages=(
  g++ cmake make
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers   # loader, lavapipe, validation layer
  glslang-tools spirv-tools                                   # shader compiler and optimizer (build time)
  libglm-dev libcli11-dev libfast-float-dev libgtest-dev
  gnuplot-nox                                                 # vkisect-bench --plot
  libglfw3-dev libstb-dev xvfb xauth                          # vkisect-view: window, PNG screenshots; its window test (xvfb-run needs xauth)
  libcgal-dev libembree-dev libgeos-dev                       # optional: vkisect-bench's CGAL, Embree and GEOS baselines
  clang libclang-rt-14-dev                                    # tools/fuzz: libFuzzer targets, the fuzz tests
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "vkisect setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DVKISECT_BUILD_FUZZERS=ON >/dev/null
cmake --build "$build_dir" -j"$(nproc)"

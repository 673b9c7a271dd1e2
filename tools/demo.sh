#!/usr/bin/env bash
# The main job on the built-in default scene: installs and builds if needed,
# then intersects the scene on the GPU (lavapipe without one) and on the CPU
# reference, compares them pair for pair, and writes the hits to demo_hits.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh build
build/bin/vkisect demo -o demo_hits.csv "$@"

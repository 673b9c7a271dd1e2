#!/usr/bin/env bash
# The main job on the built-in default scene: installs and builds if needed,
# then intersects the scene on the GPU (lavapipe without one) and on the CPU
# reference, compares them pair for pair, and writes the hits to demo_hits.csv;
# then the same for the built-in 3D scene (segments x a closed lattice mesh),
# hits in demo_segtri_hits.csv; last, vkisect-view's off-screen screenshots of
# both scenes (no display needed): docs/demo2d.png and docs/demo3d.png.
# Arguments go to the 2D run.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh build
build/bin/vkisect demo -o demo_hits.csv "$@"
build/bin/vkisect demo --3d -o demo_segtri_hits.csv
mkdir -p docs
build/bin/vkisect-view --screenshot docs/demo2d.png
build/bin/vkisect-view --3d --screenshot docs/demo3d.png

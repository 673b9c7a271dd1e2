#!/usr/bin/env bash
# Installs and builds if needed, then runs the whole test suite (GPU tests on
# lavapipe without a GPU, with the Vulkan validation layer on).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh build
cd build
ctest --output-on-failure "$@"

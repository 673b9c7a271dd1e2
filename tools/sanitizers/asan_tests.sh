#!/usr/bin/env bash
# The fast tests (all but the labels large and fuzz) under AddressSanitizer,
# LeakSanitizer and UndefinedBehaviorSanitizer on lavapipe: the asan-ubsan
# presets of CMakePresets.json (build in build-asan). CI runs it after the
# README's test command (.ci/run); RELIABILITY.md has its figures.
# Expects the packages tools/setup.sh installs (run that first).
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --preset asan-ubsan > /dev/null
cmake --build --preset asan-ubsan -j "$(nproc)"
ctest --preset asan-ubsan -j "$(nproc)" "$@"

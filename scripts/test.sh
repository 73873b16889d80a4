#!/usr/bin/env bash
# Set up (packages + release build) and run the whole test suite, then a short fuzzing run of
# every fuzz target (clang, AddressSanitizer, UBSan; 2000 fixed inputs each from the seed
# corpus, the same on every machine; scripts/fuzz.sh SECONDS fuzzes for longer).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --preset release -j "$(nproc)"
scripts/fuzz.sh --runs 2000

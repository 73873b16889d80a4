#!/usr/bin/env bash
# Set up (packages + release build) and run the whole test suite, then the fast tests again
# built with clang, AddressSanitizer, UBSan and the code's assertions (scripts/tests/sanitized_tests.sh),
# then a short fuzzing run of every fuzz target in that same build (2000 fixed inputs each
# from the seed corpus, the same on every machine; scripts/tests/fuzz.sh SECONDS fuzzes for longer).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup/setup.sh
ctest --preset release -j "$(nproc)"
scripts/tests/sanitized_tests.sh
scripts/tests/fuzz.sh --runs 2000

#!/usr/bin/env bash
# The sanitizer leg of the test suite: the fast tests built with clang, AddressSanitizer,
# UBSan and FROTH_ASSERT on (the "fuzz" preset's build in build/fuzz, which scripts/tests/fuzz.sh
# reuses for its targets), without OpenMP (so the tests that compare thread counts skip,
# saying so). Memory errors, undefined behaviour, leaks and broken invariants fail it.
# Slow tests (whole runs through the froth program, long trajectories) are left to the
# release leg: under the sanitizers they take ten times as long and add no code paths.
#   scripts/tests/sanitized_tests.sh        (called by scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
for p in clang libclang-rt-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  echo "sanitized tests: installing $p" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$p" >&2
done
cmake --preset fuzz >/dev/null
cmake --build build/fuzz -j "$(nproc)" --target froth_tests froth >/dev/null
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/ubsan.supp
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
slow='^(RunCli|Cli|BenchCli|ShearCli|Ensemble|Integrators|EveryMethod)\.|TheContactScreenMissesNothing(UnderShear|AtLargeStrainSteps)|SteadyShearOfARandomFroth|MatchesEuler|ForcedProcessesOnALargeFroth|ScreenFindsEveryContact|LocalCatchUp|Seed[0-9]+CutDown|SteppingWithAndWithoutSimd|ProcessesLeaveTheLocalRates|Determinism|ManySmallRandomFroths'
ctest --test-dir build/fuzz -j "$(nproc)" --output-on-failure -E "$slow"

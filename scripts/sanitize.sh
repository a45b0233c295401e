#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds scm in build-asan (SCM_SANITIZE=ON)
# and runs, under both, every unit test (scm_tests) and the bad-input suites through the
# sanitized `scm`. Any report from scm's own code fails the run; the suppression files in
# tests/sanitizers/ cover only dependencies, each entry explained there. docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null   # the packages (and the Release build the suites share)
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSCM_SANITIZE=ON -DSCM_BUILD_BENCH=OFF -DSCM_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
cmake --build build-asan -j"$(nproc)"
sup="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$sup/ubsan.supp:print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -R '^[A-Z]'      # the GoogleTest cases
ctest --test-dir build-asan --output-on-failure -R '^cli\.bad_inputs'          # both bad-input suites

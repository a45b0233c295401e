#!/usr/bin/env bash
# Set-up, build, and the whole default test suite through ctest. Sweeps labelled `long`
# are left out here; run them with: ctest --test-dir build -L long
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" -LE long

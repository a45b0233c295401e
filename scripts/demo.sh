#!/usr/bin/env bash
# Set-up, build, and the default scene: the paper's validation, a tethered six-wheel rover's
# drawbar pull against slip on DLR-D (plots, CSV, JSON and the deformed terrain as VDB).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/scm run datasets/scenes/rover-drawbar-dlr-d.json --out out/rover-drawbar-dlr-d

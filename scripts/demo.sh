#!/usr/bin/env bash
# Set-up, build, and the default scene: the bevameter verification on DLR-A.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/scm run datasets/scenes/bevameter-dlr-a.json --out out/bevameter-dlr-a

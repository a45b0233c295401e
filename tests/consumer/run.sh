#!/usr/bin/env bash
# Installs scm from BUILD_DIR into a scratch prefix, builds tests/consumer and examples/ against
# it with find_package(scm), and runs them. Usage: run.sh SOURCE_DIR BUILD_DIR
set -eu
src="$(cd "$1" && pwd)"; build="$(cd "$2" && pwd)"; work="$build/consumer-check"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
# The C++ API's example (examples/, #include <scm/scm.hpp>) against the same install.
cmake -S "$src/examples" -B "$work/examples" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/examples" >/dev/null
"$work/examples/drive_wheel" "$src/datasets/soils/dry-sand.json" "$work/terrain.vdb" | tee "$work/drive_wheel.txt"
grep -q "rut depth behind the wheel" "$work/drive_wheel.txt" && [ -s "$work/terrain.vdb" ]
echo "2 passed, 0 failed"

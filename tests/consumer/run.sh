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
# The Python package from the install (not the build tree), where the build made one.
passed=2
pkg=$(find "$work/prefix" -path "*-packages/scm/__init__.py" -print -quit)
if [ -n "$pkg" ]; then
  (cd "$work" && PYTHONPATH="$(dirname "$(dirname "$pkg")")" /usr/bin/python3 -c "
import scm, sys
assert scm.__file__.startswith('$work/prefix'), scm.__file__
s = scm.run_scene('$src/datasets/scenes/wheel-sinkage-dry-sand.json', '$work/py-sinkage')
assert s['sinkage'] > 0, s
print('installed Python scm from', scm.__file__, ': sinkage', s['sinkage'], 'm')
")
  passed=3
fi
echo "$passed passed, 0 failed"

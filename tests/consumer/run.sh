#!/usr/bin/env bash
# Installs scm from BUILD_DIR into a scratch prefix, builds tests/consumer against it with
# find_package(scm), and runs it. Usage: run.sh SOURCE_DIR BUILD_DIR
set -eu
src="$(cd "$1" && pwd)"; build="$(cd "$2" && pwd)"; work="$build/consumer-check"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
echo "1 passed, 0 failed"

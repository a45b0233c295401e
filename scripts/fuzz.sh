#!/usr/bin/env bash
# libFuzzer with ASan and UBSan on the three readers (tests/fuzz): the scene reader, the mesh
# importer and the DEM readers. Builds them with clang in build-fuzz, seeds each corpus from
# datasets/ and tests/fuzz/seeds/, runs each for SECONDS (default 60), and keeps what it found
# in build-fuzz/crashes-READER/. Exit 1 on any crash, leak, timeout or sanitizer report.
#   bash scripts/fuzz.sh [SECONDS]
#   bash scripts/fuzz.sh ci     # what .ci/run does: a fixed number of inputs per reader (about
#                               # 60 s each here) from a fresh corpus, so a slower machine tries as
#                               # many as this one (the inputs themselves still differ from run to
#                               # run: two runs with one seed diverge after a few hundred inputs)
# A crash input becomes a regression case: copy it to tests/fuzz/regressions/READER/ (each one
# is rerun by scripts/fuzz.sh before fuzzing) and fix the reader.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
declare -A runs=()
if [ "$seconds" = ci ]; then
  seconds=600  # only a safety limit: the runs below end each reader first
  runs=([scene]=150000 [mesh]=4000 [dem]=250000)
fi
# A fixed seed (FUZZ_SEED, default 1) starts every run alike; FUZZ_SEED=0 lets libFuzzer pick.
seed="${FUZZ_SEED:-1}"
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ -n "${missing[*]:-}" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSCM_FUZZ=ON \
  -DSCM_BUILD_TESTS=OFF -DSCM_BUILD_BENCH=OFF -DSCM_BUILD_APPS=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_scene fuzz_mesh fuzz_dem
sup="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$sup/ubsan.supp:print_stacktrace=1:halt_on_error=1"
status=0
for reader in scene mesh dem; do
  corpus="build-fuzz/corpus-$reader"; crashes="build-fuzz/crashes-$reader"
  [ -n "${runs[$reader]:-}" ] && rm -rf "$corpus"
  mkdir -p "$corpus" "$crashes"
  case "$reader" in
    scene) cp datasets/scenes/*.json datasets/soils/*.json "$corpus/" ;;
    *) cp tests/fuzz/seeds/"$reader"/* "$corpus/" ;;
  esac
  bin="build-fuzz/tests/fuzz/fuzz_$reader"
  # Regressions first: every input that once crashed must now be refused cleanly.
  if compgen -G "tests/fuzz/regressions/$reader/*" >/dev/null; then
    "$bin" -timeout=20 -runs=0 tests/fuzz/regressions/"$reader"/* >"build-fuzz/regressions-$reader.log" 2>&1 \
      || { status=1; echo "fuzz_$reader: a regression input fails again"; tail -30 "build-fuzz/regressions-$reader.log"; }
  fi
  # The scene harness reads datasets' soil and mesh paths relative to its input: run in datasets/scenes.
  limit=(-max_total_time="$seconds"); [ -n "${runs[$reader]:-}" ] && limit+=(-runs="${runs[$reader]}")
  echo "fuzz_$reader: ${runs[$reader]:-$seconds s}${runs[$reader]:+ inputs}"
  (cd "$( [ "$reader" = scene ] && echo datasets/scenes || echo . )" && \
    "$OLDPWD/$bin" -seed="$seed" "${limit[@]}" -timeout=20 -rss_limit_mb=4096 -max_len=65536 \
      -artifact_prefix="$OLDPWD/$crashes/" -print_final_stats=1 "$OLDPWD/$corpus" 2>"$OLDPWD/build-fuzz/fuzz-$reader.log") \
    || { status=1; echo "fuzz_$reader: FOUND something, see build-fuzz/fuzz-$reader.log and $crashes/"; tail -30 "build-fuzz/fuzz-$reader.log"; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz-$reader.log" | sed "s/^/fuzz_$reader: /" || true
done
exit $status

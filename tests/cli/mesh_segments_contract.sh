#!/usr/bin/env bash
# scripts/mesh_segments.py: a scene's wheels meshed at several segment counts, one row per
# count in CSV and JSON, the finest the reference (its cost ratio 1, its differences 0), and
# the same physics in every repeat of a count; a scene without a generated wheel and a count
# below 3 are refused with a message and a non-zero exit.
# Usage: mesh_segments_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/mesh_segments_contract"
rm -rf "$work"; mkdir -p "$work"
/usr/bin/python3 "$src/scripts/mesh_segments.py" --scm "$scm" --scene bench-wheel-matched-10mm:0.3 \
  --segments 180 120 --repeat 2 --out "$work/ok" >/dev/null 2>&1
/usr/bin/python3 - "$work/ok" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/mesh_segments.csv")))
js = json.load(open(f"{d}/mesh_segments.json"))
assert [int(r["segments"]) for r in rows] == [180, 120], rows
assert [r["segments"] for r in js["rows"]] == [180, 120]
ref, coarse = js["rows"]
assert ref["cost_vs_finest"] == 1.0 and ref["drawbar_pull_diff_pct"] == 0.0 and ref["sinkage_diff_pct"] == 0.0
for r in js["rows"]:
    assert r["repeats"] == 2 and r["us_per_step"] > 0 and r["us_per_step"] <= r["us_per_step_median"]
    for k in ("drawbar_pull", "sinkage", "torque", "cost_vs_finest"):
        assert math.isfinite(r[k]), (k, r)
# a coarser mesh is a different body: its sinkage is not the finest's to the last bit
assert coarse["sinkage"] != ref["sinkage"], (coarse, ref)
PY
if /usr/bin/python3 "$src/scripts/mesh_segments.py" --scm "$scm" --scene probe-press-dry-sand --segments 90 \
     --out "$work/probe" >"$work/probe.txt" 2>&1; then
  echo "a scene without a wheel was accepted"; exit 1
fi
grep -q "probe-press-dry-sand.json: no body with a generated wheel mesh" "$work/probe.txt"
test ! -e "$work/probe"
if /usr/bin/python3 "$src/scripts/mesh_segments.py" --scm "$scm" --segments 360 2 --out "$work/two" >"$work/two.txt" 2>&1; then
  echo "a 2-segment wheel was accepted"; exit 1
fi
grep -q -- "--segments: every count must be at least 3" "$work/two.txt"
test ! -e "$work/two/mesh_segments.csv"
echo "mesh_segments.py: contract holds"

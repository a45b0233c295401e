#!/usr/bin/env bash
# Soil maps from scene files (issue 12): the label raster and the polygon scenes run, their
# rig_series.csv names the soil under the footprint at every step, summary.json "soil_map"
# gives each soil's steps and sinkage, and the numbers are the same on 1 and on 2 threads.
# Usage: soil_map_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/soil_map_contract"
rm -rf "$work"
"$scm" run "$src/datasets/scenes/wheel-soil-patches.json" --out "$work/t1" --threads 1 --no-plot >/dev/null
"$scm" run "$src/datasets/scenes/wheel-soil-patches.json" --out "$work/t2" --threads 2 --no-plot >/dev/null
cmp "$work/t1/rig_series.csv" "$work/t2/rig_series.csv"
"$scm" run "$src/datasets/scenes/wheel-soil-crossing.json" --out "$work/cross" --no-plot >/dev/null
python3 - "$work/t2" "$work/cross" <<'PY'
import csv, json, sys
patches, cross = sys.argv[1], sys.argv[2]
soils = {r["soil"]: r for r in json.load(open(patches + "/summary.json"))["soil_map"][0]["soils"]}
assert set(soils) == {"default", "lete", "crust"}, soils
for name, r in soils.items():
    assert r["steps"] > 50 and r["mean_sinkage"] > 0, r
# LETE sand is the stiffest, dry sand the softest; the crust (2.5 mm of sandy loam over dry sand) between.
assert soils["lete"]["mean_sinkage"] < soils["crust"]["mean_sinkage"] < soils["default"]["mean_sinkage"], soils
rows = list(csv.DictReader(open(patches + "/rig_series.csv")))
seen = [r["soil"] for r in rows]
order = [s for k, s in enumerate(seen) if k == 0 or s != seen[k - 1]]
assert order == ["default", "crust", "default", "lete"], order  # the raster's stripes along x, in order
c = {r["soil"]: r for r in json.load(open(cross + "/summary.json"))["soil_map"][0]["soils"]}
assert c["default"]["steps_spanning_two_soils"] > 0 and c["lete"]["mean_sinkage"] < 0.2 * c["default"]["mean_sinkage"], c
print("soil map contract ok:", {k: round(1e3 * v["mean_sinkage"], 3) for k, v in soils.items()})
PY

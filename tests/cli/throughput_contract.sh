#!/usr/bin/env bash
# The throughput issue's contract: the matched-wheel and traverse scenes exist and run with
# `scm run SCENE --out DIR [--threads N]`; every summary.json has "timing" (steps, wall and
# simulated seconds, real-time factor, the seconds of every stage) and "memory"; the
# traverse's has "terrain" (touched nodes, bytes, bytes per touched node). The matched wheel
# and a shortened traverse (six wheels stepping in parallel) give byte-identical outputs on
# 1 and 2 threads; the shortened traverse on its rolling base
# keeps every wheel on its load share and streams its series every 10th step.
# Usage: throughput_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/throughput_contract"
rm -rf "$work"; mkdir -p "$work"
scenes="$src/datasets/scenes"
for s in bench-wheel-matched-10mm bench-wheel-matched-5mm rover-traverse-100m rover-traverse-1km; do
  test -f "$scenes/$s.json"
done
"$scm" run "$scenes/bench-wheel-matched-10mm.json" --out "$work/m1" --no-plot --threads 1 >/dev/null
"$scm" run "$scenes/bench-wheel-matched-10mm.json" --out "$work/m2" --no-plot --threads 2 >/dev/null
for f in sweep.csv sweep_wheels.csv rig_series.csv; do cmp "$work/m1/$f" "$work/m2/$f"; done
# A shortened traverse (the same rover, base and physics; 2.5 s).
for s in rover-traverse-100m rover-traverse-1km; do
  python3 - "$scenes/$s.json" "$work/$s.json" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["duration"] = 2.5
s["rig"]["steady_from"] = 1.5
s["outputs"]["vdb"] = False
json.dump(s, open(sys.argv[2], "w"))
PY
done
"$scm" run "$work/rover-traverse-100m.json" --out "$work/t100" --no-plot --threads 2 >/dev/null
# The six wheels step in parallel (their windows are disjoint): the same numbers on 1 thread.
"$scm" run "$work/rover-traverse-100m.json" --out "$work/t100s" --no-plot --threads 1 >/dev/null
for f in sweep.csv sweep_wheels.csv rig_series.csv; do cmp "$work/t100/$f" "$work/t100s/$f"; done
"$scm" run "$work/rover-traverse-1km.json" --out "$work/t1k" --no-plot >/dev/null
python3 - "$work" <<'PY'
import csv, json, sys
work = sys.argv[1]
stages = {"pose", "footprint", "contact", "displacement", "deposition", "erosion", "output"}
for run, steps in (("m1", 10000), ("m2", 10000), ("t100", 2500), ("t1k", 2500)):
    s = json.load(open(f"{work}/{run}/summary.json"))
    t = s["timing"]
    assert {"steps", "wall_seconds", "simulated_seconds", "real_time_factor", "stages"} <= set(t), t
    assert set(t["stages"]) == stages, t["stages"]
    assert t["steps"] == steps, t
    assert abs(t["simulated_seconds"] - steps * 1e-3) < 1e-6, t
    assert t["wall_seconds"] > 0 and abs(t["real_time_factor"] - t["simulated_seconds"] / t["wall_seconds"]) < 1e-9, t
    assert all(v >= 0 for v in t["stages"].values()), t
    if run == "m1":  # one thread: the stages run one after another inside the wall time
        assert sum(t["stages"].values()) <= t["wall_seconds"], t
    assert s["memory"]["peak_rss_bytes"] > 0, s["memory"]
    terrain = s["terrain"]
    assert terrain["touched_nodes"] > 0 and terrain["bytes"] > 0, terrain
    assert abs(terrain["bytes_per_touched_node"] - terrain["bytes"] / terrain["touched_nodes"]) < 1e-9, terrain
for run in ("t100", "t1k"):
    s = json.load(open(f"{work}/{run}/summary.json"))
    p = s["sweep"][0]
    share = s["load"] / len(p["wheels"])
    # On the rolling base the wheels meet the surface at different heights, and each carries
    # its share (within the vertical accelerations over the hills).
    heights = [w["surface_ahead"] for w in p["wheels"]]
    assert max(heights) - min(heights) > 0.01, heights
    for w in p["wheels"]:
        assert abs(w["vertical_force"] / share - 1) < 0.3, w
        assert 0 < w["sinkage_below_met_surface"] < 0.05, w
    rows = list(csv.DictReader(open(f"{work}/{run}/rig_series.csv")))
    assert len(rows) == 250, len(rows)                        # every 10th of 2500 steps
    assert abs(float(rows[1]["time_s"]) - float(rows[0]["time_s"]) - 0.01) < 1e-9, rows[:2]
print("throughput contract: timing, memory and terrain present; 1 = 2 threads")
PY
echo "1 passed, 0 failed"

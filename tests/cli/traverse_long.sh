#!/usr/bin/env bash
# The traverse scenes in full (ctest label `long`): the six-wheel DLR-D rover over its
# rolling base at 1 cm, dt 1 ms, full physics. Checks what the throughput issue asks of a
# long run that is not a time: the terrain at <= 8 bytes per touched node, memory flat over
# the run (peak RSS before the final VDB export, beyond a 2.5 s run of the same scene grows by no more than the
# terrain's own bytes plus 10 MB), every wheel on its load share, and the summary's
# timing/terrain/memory fields. Prints the run's figures (the real-time factor is reported,
# never asserted).
# Usage: traverse_long.sh SCM_BINARY SOURCE_DIR WORK_DIR SCENE_NAME
set -eu
scm="$1"; src="$2"; name="$4"; work="$3/traverse_long_$name"
rm -rf "$work"; mkdir -p "$work"
scene="$src/datasets/scenes/$name.json"
python3 - "$scene" "$work/short.json" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["duration"] = 2.5
s["rig"]["steady_from"] = 1.5
json.dump(s, open(sys.argv[2], "w"))
PY
"$scm" run "$work/short.json" --out "$work/short" --no-plot >/dev/null
"$scm" run "$scene" --out "$work/full" --no-plot
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
short = json.load(open(f"{work}/short/summary.json"))
full = json.load(open(f"{work}/full/summary.json"))
t = full["timing"]
terrain = full["terrain"]
assert terrain["bytes_per_touched_node"] <= 8.0, terrain
growth = full["memory"]["run_peak_rss_bytes"] - short["memory"]["run_peak_rss_bytes"]
terrain_growth = terrain["bytes"] - short["terrain"]["bytes"]
assert growth <= terrain_growth + 10 * 2**20, (growth, terrain_growth)
p = full["sweep"][0]
share = full["load"] / len(p["wheels"])
for w in p["wheels"]:
    assert abs(w["vertical_force"] / share - 1) < 0.3, w
    assert 0 < w["sinkage_below_met_surface"] < 0.05, w
print(f"{full['name']}: {t['steps']} steps, {t['wall_seconds']:.1f} s wall, real-time factor "
      f"{t['real_time_factor']:.3f}; stages " +
      ", ".join(f"{k} {v / t['wall_seconds'] * 100:.1f}%" for k, v in t["stages"].items()) +
      f"; terrain {terrain['touched_nodes']} touched nodes, {terrain['bytes_per_touched_node']:.2f} B/node; "
      f"peak RSS {full['memory']['run_peak_rss_bytes'] / 2**20:.1f} MiB before the VDB export, "
      f"{full['memory']['peak_rss_bytes'] / 2**20:.1f} MiB with it (a 2.5 s run: "
      f"{short['memory']['run_peak_rss_bytes'] / 2**20:.1f} MiB; growth {growth / 2**20:.1f} MiB, "
      f"terrain growth {terrain_growth / 2**20:.1f} MiB); drawbar pull {p['drawbar_pull']:.1f} N, "
      f"sinkage {p['sinkage'] * 1e3:.2f} mm")
PY
echo "1 passed, 0 failed"

#!/usr/bin/env bash
# The MuJoCo-driven rover (issue 12, part 5). mujoco-rover-flat-dlr-d.json shares its slips,
# soil, total mass, wheels and wheel positions with rover-drawbar-dlr-d.json and its summary
# has "sweep" as that scene's; at slips 0.2 and 0.5 its drawbar pull is within 5 % of its
# tethered twin's (the same scene run as a wheel_rig: the ideal load-equalising suspension)
# and each wheel's mean load within 3 % of its share (scripts/mujoco_rover.py --check); a
# short copy gives byte-identical CSVs on 1 and 2 threads; over the DEM hill the chassis
# pitches nose-up climbing and nose-down descending, and load moves to the downhill wheels;
# turning, the rover follows its commanded circle. Usage: mujoco_rover_contract.sh SCM SRC WORK
set -eu
scm="$1"; src="$2"; work="$3/mujoco_rover_contract"
rm -rf "$work"; mkdir -p "$work"
scenes="$src/datasets/scenes"
python3 - "$scenes/mujoco-rover-flat-dlr-d.json" "$scenes/rover-drawbar-dlr-d.json" <<'PY'
import json, sys
mj, te = (json.load(open(p)) for p in sys.argv[1:3])
assert mj["scenario"] == "mujoco_rover" and mj["mujoco"]["drive"] == "tethered", mj["scenario"]
assert mj["soil"] == te["soil"] and mj["options"] == te["options"], (mj["soil"], te["soil"])
for key in ("slips", "mass", "gravity", "wheels", "speed", "steady_from", "start_x"):
    assert mj["rig"][key] == te["rig"][key], key
assert mj["bodies"] == te["bodies"] and mj["duration"] == te["duration"]
PY
# The pull against the tethered twin at two slips (each run in full: the rear wheels need
# 12 s to reach steady state in the front wheels' ruts).
/usr/bin/python3 "$src/scripts/mujoco_rover.py" --scm "$scm" --out "$work/cmp" --slips 0.2 0.5 --check 0.05
python3 - "$work/cmp/out-mujoco/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["scenario"] == "mujoco_rover"
sw = s["sweep"]
assert [p["slip"] for p in sw] == [0.2, 0.5], [p["slip"] for p in sw]
for p, c in zip(sw, s["mujoco"]["cases"]):
    assert {"slip", "drawbar_pull", "drawbar_pull_min", "drawbar_pull_max", "torque", "sinkage", "wheels"} <= set(p), p
    assert p["drawbar_pull_min"] <= p["drawbar_pull"] <= p["drawbar_pull_max"], p
    assert abs(c["measured_slip"] - p["slip"]) < 0.005, c    # the servos hold the commanded slip
    assert p["contact_lost_share"] == 0.0, p                 # no wheel lifts off: the coupling is stable
PY
# 1 and 2 threads: two slips, 1 s.
python3 - "$scenes/mujoco-rover-flat-dlr-d.json" "$work/short.json" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["duration"] = 1.0
s["rig"]["slips"] = [0.2, 0.6]
s["rig"]["steady_from"] = 0.5
s["outputs"] = {"png": False, "vdb": False, "series_every": 1}
json.dump(s, open(sys.argv[2], "w"))
PY
# On the tethered scene's own grid every wheel's side wall lies on a grid line; a multibody
# wheel tilts by ~1e-4 rad, and the sub-cell footprint once extrapolated that near-vertical
# face across a cell (sinkage of hundreds of metres, MuJoCo's state non-finite at 0.15 s).
python3 - "$work/short.json" "$work/aligned.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["terrain"]["origin"] = [-1.0, -0.5]
s["dt"] = 0.002
s["rig"]["slips"] = [0.0, 0.5]
json.dump(s, open(sys.argv[2], "w"))
PY
"$scm" run "$work/aligned.json" --out "$work/aligned" --no-plot --threads 2 >/dev/null
python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
assert all(p['sinkage_max'] < 0.03 for p in s['sweep']), [p['sinkage_max'] for p in s['sweep']]
" "$work/aligned/summary.json"
"$scm" run "$work/short.json" --out "$work/short1" --no-plot --threads 1 >/dev/null
"$scm" run "$work/short.json" --out "$work/short2" --no-plot --threads 2 >/dev/null
for f in sweep.csv sweep_wheels.csv rig_series.csv rover_series.csv rover.xml; do cmp "$work/short1/$f" "$work/short2/$f"; done
# Over the hill, and turning.
for name in hill turn; do
  "$scm" run "$scenes/mujoco-rover-$name-dlr-d.json" --out "$work/$name" --no-plot --threads 2 >/dev/null
done
python3 - "$work/hill/rover_series.csv" "$work/turn/summary.json" <<'PY'
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
pitch = [float(r["pitch_rad"]) for r in rows]
deg = math.radians
assert min(pitch) < -deg(3) and max(pitch) > deg(3), (min(pitch), max(pitch))  # nose up, then down
def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs)
front, rear = (0, 3), (2, 5)  # wheel indices by rig.wheels: x = +0.35 and -0.35
climb = [r for r in rows if float(r["pitch_rad"]) < -deg(2)]
down = [r for r in rows if float(r["pitch_rad"]) > deg(2)]
load = lambda rs, ks: mean(float(r[f"fz{k}_N"]) for r in rs for k in ks)
share = 100 * 9.81 / 6
print(f"hill: climbing front {load(climb, front):.1f} N, rear {load(climb, rear):.1f} N; "
      f"descending front {load(down, front):.1f} N, rear {load(down, rear):.1f} N (share {share:.1f} N)")
assert load(climb, rear) > load(climb, front) + 0.1 * share   # load moves downhill
assert load(down, front) > load(down, rear) + 0.1 * share
assert max(abs(float(r["roll_rad"])) for r in rows) > deg(1)    # the hill lies left of the path
t = json.load(open(sys.argv[2]))
c = t["mujoco"]["cases"][0]
print(f"turn: radius {c['turn_radius']:.3f} m (commanded {t['mujoco']['turn_radius']} m), yaw rate {c['yaw_rate']:.4f} rad/s")
assert c["yaw_rate"] > 0 and abs(c["turn_radius"] / t["mujoco"]["turn_radius"] - 1) < 0.1, c
assert c["end"][2] - c["start"][2] > deg(45), c  # it turned
PY
echo "1 passed, 0 failed"

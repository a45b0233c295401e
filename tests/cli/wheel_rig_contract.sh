#!/usr/bin/env bash
# The wheel-rig scenes' contracts (issue 4): wheel-sinkage-dry-sand.json has "sinkage" and
# "bekker_exact" (and settles within 3 % of it at 5 mm); wheel-slip-sweep.json has "sweep"
# in increasing slip, with pull rising with slip and levelling off and torque rising.
# Usage: wheel_rig_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/wheel_rig_contract"
rm -rf "$work"
"$scm" run "$src/datasets/scenes/wheel-sinkage-dry-sand.json" --out "$work/sinkage" --no-plot >/dev/null
# The same wheel under the Moon's and Mars's gravity (a copy of the scene, soil path made absolute).
for g in moon mars; do
  python3 - "$src/datasets/scenes/wheel-sinkage-dry-sand.json" "$work/$g.json" "$g" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["rig"]["gravity"] = sys.argv[3]
json.dump(s, open(sys.argv[2], "w"))
PY
  "$scm" run "$work/$g.json" --out "$work/$g" --no-plot >/dev/null
done
"$scm" run "$src/datasets/scenes/wheel-slip-sweep.json" --out "$work/sweep" --no-plot --threads 2 >/dev/null
"$scm" run "$src/datasets/scenes/wheel-slip-sweep.json" --out "$work/sweep1" --no-plot --threads 1 >/dev/null
cmp "$work/sweep/sweep.csv" "$work/sweep1/sweep.csv"
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
s = json.load(open(f"{w}/sinkage/summary.json"))
err = s["sinkage"] / s["bekker_exact"] - 1
assert abs(err) < 0.03, (s["sinkage"], s["bekker_exact"])
print(f"sinkage {1e3 * s['sinkage']:.3f} mm against Bekker {1e3 * s['bekker_exact']:.3f} mm ({100 * err:+.2f} %)")
for g, accel in (("moon", 1.62), ("mars", 3.71)):
    o = json.load(open(f"{w}/{g}/summary.json"))
    assert abs(o["load"] / s["load"] - accel / 9.81) < 1e-9, (g, o["load"], s["load"])
    assert o["sinkage"] < s["sinkage"] and o["bekker_exact"] < s["bekker_exact"], (g, o["sinkage"], s["sinkage"])
    print(f"{g}: load {o['load']:.2f} N, sinkage {1e3 * o['sinkage']:.3f} mm (Bekker {1e3 * o['bekker_exact']:.3f} mm)")
sw = json.load(open(f"{w}/sweep/summary.json"))["sweep"]
slips = [p["slip"] for p in sw]
assert slips == sorted(slips), slips
for p in sw:
    assert {"slip", "drawbar_pull", "drawbar_pull_min", "drawbar_pull_max", "torque", "sinkage"} <= set(p), p
    assert p["drawbar_pull_min"] <= p["drawbar_pull"] <= p["drawbar_pull_max"], p
pull = [p["drawbar_pull"] for p in sw]
torque = [p["torque"] for p in sw]
assert pull[0] < 0 < pull[-1], pull                         # compaction resistance at s = 0, traction later
assert all(b >= a - 0.01 * abs(pull[-1]) for a, b in zip(pull, pull[1:])), pull  # rises (to 1 % noise)
assert abs(pull[-1] - pull[-2]) < 0.05 * abs(pull[-1]), pull  # and levels off
assert all(b >= a - 0.01 * abs(torque[-1]) for a, b in zip(torque, torque[1:])), torque
print("sweep:", [(p["slip"], round(p["drawbar_pull"], 2), round(p["torque"], 3)) for p in sw])
PY
echo "1 passed, 0 failed"

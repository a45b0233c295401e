#!/usr/bin/env bash
# The tethered rover's contract and behaviour (issue 4): rover-drawbar-dlr-d.json's summary
# has "sweep" in increasing slip with the per-case keys; the tether force rises with slip and
# levels off; every wheel carries its share of the load; the middle and rear wheels, in the
# ruts of the wheels ahead, meet less compaction + bulldozing (rolling) resistance than the
# front wheels at every slip and sink less below the surface they meet; a shortened copy of
# the scene gives byte-identical CSVs on 1 and 2 threads. Prints the per-wheel table.
# Usage: rover_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/rover_contract"
rm -rf "$work"; mkdir -p "$work"
scene="$src/datasets/scenes/rover-drawbar-dlr-d.json"
"$scm" run "$scene" --out "$work/rover" --no-plot --threads 2 >/dev/null
# The determinism check on a short copy: two slips, 3 s.
python3 - "$scene" "$work/short.json" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["duration"] = 3.0
s["rig"]["slips"] = [0.2, 0.6]
s["rig"]["steady_from"] = 2.0
json.dump(s, open(sys.argv[2], "w"))
PY
"$scm" run "$work/short.json" --out "$work/short1" --no-plot --threads 1 >/dev/null
"$scm" run "$work/short.json" --out "$work/short2" --no-plot --threads 2 >/dev/null
for f in sweep.csv sweep_wheels.csv rig_series.csv; do cmp "$work/short1/$f" "$work/short2/$f"; done
python3 - "$work/rover/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
sw = s["sweep"]
slips = [p["slip"] for p in sw]
assert slips == sorted(slips) and slips[0] == 0.0 and slips[-1] >= 0.9, slips
for p in sw:
    assert {"slip", "drawbar_pull", "drawbar_pull_min", "drawbar_pull_max", "torque", "sinkage"} <= set(p), p
    assert p["drawbar_pull_min"] <= p["drawbar_pull"] <= p["drawbar_pull_max"], p
    # steady: the two halves of the steady window agree to 2 % (of the pull, or of 5 % of the load)
    assert abs(p["drawbar_pull_drift"]) < 0.02 * max(abs(p["drawbar_pull"]), 0.05 * s["load"]), p
pull = [p["drawbar_pull"] for p in sw]
torque = [p["torque"] for p in sw]
assert pull[0] < 0 < pull[-1], pull
assert all(b > a for a, b in zip(pull, pull[1:])), pull                    # rises with slip
assert pull[-1] - pull[-2] < 0.1 * (pull[2] - pull[1]), pull              # and levels off
assert all(b > a for a, b in zip(torque, torque[1:])), torque
share = s["load"] / len(sw[0]["wheels"])
print("| slip | x [m] (y > 0 side) | pull [N] | torque [N m] | rolling [N] | Fz [N] | sinkage below undisturbed [mm] | below surface met [mm] |")
for p in sw:
    ws = p["wheels"]
    front = max(w["x_offset"] for w in ws)
    for w in ws:
        assert abs(w["vertical_force"] / share - 1) < 0.01, (p["slip"], w)  # the suspension's share
        if w["y_offset"] > 0:
            print(f"| {p['slip']:.1f} | {w['x_offset']:+.2f} | {w['drawbar_pull']:.1f} | {w['torque']:.2f} | "
                  f"{w['rolling_resistance']:.2f} | {w['vertical_force']:.1f} | {1e3 * w['sinkage']:.2f} | "
                  f"{1e3 * w['sinkage_below_met_surface']:.2f} |")
    for side in (-1, 1):
        lane = sorted((w for w in ws if w["y_offset"] * side > 0), key=lambda w: -w["x_offset"])
        f, rear = lane[0], lane[1:]
        assert f["x_offset"] == front and abs(f["surface_ahead"]) < 1e-4, f  # the front wheels meet fresh soil
        for r in rear:
            assert r["rolling_resistance"] < f["rolling_resistance"], (p["slip"], f, r)
            assert r["surface_ahead"] < 0, r                               # a rut
            assert r["sinkage_below_met_surface"] < f["sinkage_below_met_surface"], (p["slip"], f, r)
print("tether force:", [(p["slip"], round(p["drawbar_pull"], 1)) for p in sw])
PY
echo "1 passed, 0 failed"

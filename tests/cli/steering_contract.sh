#!/usr/bin/env bash
# The steering sweep's contract (issue 12): summary.json "steer_sweep", a list of
# {slip_angle [rad], lateral_force [N], aligning_moment [N m], sinkage [m]} in increasing slip
# angle (and sidewall_force [N], the side walls' part), and steer_sweep.csv; the same numbers on
# 1 and on 2 threads.
# Usage: steering_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/steering_contract"
rm -rf "$work"
"$scm" run "$src/datasets/scenes/wheel-steering-sweep.json" --out "$work/t1" --threads 1 --no-plot >/dev/null
"$scm" run "$src/datasets/scenes/wheel-steering-sweep.json" --out "$work/t2" --threads 2 --no-plot >/dev/null
cmp "$work/t1/steer_sweep.csv" "$work/t2/steer_sweep.csv"
python3 - "$work/t2/summary.json" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
rows = s["steer_sweep"]
assert len(rows) >= 3, rows
for r in rows:
    for k in ("slip_angle", "lateral_force", "aligning_moment", "sinkage"):
        assert k in r and math.isfinite(r[k]), (k, r)
angles = [r["slip_angle"] for r in rows]
assert angles == sorted(angles) and len(set(angles)) == len(angles), angles
# The soil pushes a wheel that slides sideways back: the lateral force takes the slip angle's sign.
for r in rows:
    if abs(r["slip_angle"]) > 0.05:
        assert r["lateral_force"] * r["slip_angle"] > 0, r
        # The scene has sidewall bulldozing on: the side wall the wheel slides toward pushes too,
        # with the slip angle's sign, and it is part of the lateral force.
        assert r["sidewall_force"] * r["slip_angle"] > 0, r
        assert abs(r["sidewall_force"]) < abs(r["lateral_force"]), r
    assert r["sinkage"] > 0, r
zero = [r for r in rows if r["slip_angle"] == 0]
assert zero and abs(zero[0]["sidewall_force"]) < 1e-9, zero
print("steering contract ok:", [(round(r["slip_angle"], 4), round(r["lateral_force"], 2)) for r in rows])
PY
# Inside a rut: two wheels in line, both turned; each wheel's own values in steer_sweep[].wheels.
"$scm" run "$src/datasets/scenes/wheel-steering-rut.json" --out "$work/rut" --no-plot >/dev/null
python3 - "$work/rut/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for r in s["steer_sweep"]:
    front, rear = r["wheels"]
    assert front["x_offset"] > rear["x_offset"], r
    # The rear wheel meets the front one's rut: shallower below the surface it meets.
    assert rear["sinkage_below_met_surface"] < front["sinkage_below_met_surface"], r
    if abs(r["slip_angle"]) > 0.05:
        assert front["lateral_force"] * r["slip_angle"] > 0 and rear["lateral_force"] * r["slip_angle"] > 0, r
    assert abs(front["lateral_force"] + rear["lateral_force"] - r["lateral_force"]) <= 1e-9 * (1 + abs(r["lateral_force"])), r
    assert abs(front["sidewall_force"] + rear["sidewall_force"] - r["sidewall_force"]) <= 1e-9 * (1 + abs(r["sidewall_force"])), r
    if abs(r["slip_angle"]) > 0.05:
        assert front["sidewall_force"] * r["slip_angle"] > 0 and rear["sidewall_force"] * r["slip_angle"] > 0, r
print("steering in a rut ok:", [(round(r["slip_angle"], 4), [round(w["lateral_force"], 2) for w in r["wheels"]])
                                for r in s["steer_sweep"]])
PY
echo "2 passed, 0 failed"

#!/usr/bin/env bash
# Every press scene in datasets/scenes runs, writes its series and a summary whose numbers
# are finite, and the 10 km terrain costs kilobytes, not terabytes.
# Usage: press_scenes.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/press_scenes"
rm -rf "$work"
n=0
for scene in "$src"/datasets/scenes/*.json; do
  grep -q '"scenario": "press"' "$scene" || continue
  name=$(basename "$scene" .json)
  "$scm" run "$scene" --out "$work/$name" --no-plot >/dev/null
  python3 - "$work/$name" "$name" <<'PY'
import csv, json, math, sys
out, name = sys.argv[1], sys.argv[2]
s = json.load(open(f"{out}/summary.json"))
rows = list(csv.DictReader(open(f"{out}/series.csv")))
assert rows, name
for r in rows:
    for k, v in r.items():
        if k != "body":
            assert math.isfinite(float(v)), (name, k, v)
assert s["non_finite_node_forces"] == 0, name
for b in s["bodies"]:
    assert b["max_sinkage"] > 0 and b["displaced_volume"] > 0, (name, b)
    # Each body carries load at some step (a foot that ends its gait in the air carries none at the end).
    assert b["final_force"][2] >= 0, (name, b)
    assert max(float(r["fz_N"]) for r in rows if r["body"] == b["name"]) > 0, (name, b)
t = s["terrain"]
assert t["touched_nodes"] > 0
v = s["volume"]
if v["conserving"]:  # deposition on: every displaced unit is deposited, erosion only moves soil
    assert v["relative_error"] <= 1e-6 and abs(v["displaced"] - v["deposited"]) <= 1e-12 + 1e-9 * v["displaced"], v
else:  # deposition off: the soil volume falls by exactly the displaced volume
    assert v["deposited"] == 0 and abs(v["total_change"] + v["displaced"]) <= 1e-9 * v["displaced"], v
assert v["eroded_net"] == 0, v
if name == "multipass":
    w = s["wheels"]
    assert [x["name"] for x in w] == ["wheel1", "wheel2", "wheel3"], w
    for x in w:
        assert {"displaced_volume", "refill_volume", "rolling_resistance", "sinkage"} <= set(x), x
    for k, x in enumerate(w[1:], start=1):
        # A following wheel at the same axle height displaces only soil that erosion moved
        # back into the rut of the wheel ahead: more than zero, no more than that refill,
        # and it meets less rolling resistance than the first wheel in fresh soil.
        assert x["displaced_volume"] > 0, x
        assert x["displaced_refill"] >= 0.999 * x["displaced_volume"], x
        assert x["displaced_volume"] <= x["refill_volume"], x
        assert x["total_displaced_from_ruts"] <= w[k - 1]["total_refill_onto_rut"], (x, w[k - 1])
        assert x["rolling_resistance"] < w[0]["rolling_resistance"], (x, w[0])
    print("multipass wheels:", [(x["name"], x["displaced_volume"], x["refill_volume"], round(x["rolling_resistance"], 3)) for x in w])
if name == "multipass-deposition":
    # Deposition on and compaction memory: the soil the wheels heap and the refill are loose,
    # so the followers meet less rolling resistance than the first wheel (issue 12's contract:
    # "wheels" as in the multipass scene).
    w = s["wheels"]
    assert [x["name"] for x in w] == ["wheel1", "wheel2", "wheel3"], w
    for x in w:
        assert {"displaced_volume", "refill_volume", "rolling_resistance", "sinkage"} <= set(x), x
    for x in w[1:]:
        assert x["rolling_resistance"] < w[0]["rolling_resistance"], (x, w[0])
    print("multipass with deposition, rolling resistance:", [round(x["rolling_resistance"], 3) for x in w])
if name == "probe-10km-terrain":
    assert t["nodes"] == [1000001, 1000001]
    assert t["memory_bytes"] < 4 << 20, t
print(f"{name}: ok, touched {t['touched_nodes']}, {t['bytes_per_touched_node']:.0f} B/touched node")
PY
  n=$((n+1))
done
[ "$n" -ge 3 ]
echo "$n passed, 0 failed"

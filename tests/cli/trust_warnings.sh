#!/usr/bin/env bash
# Whether a wheel-rig result can be trusted (issue 9): each sweep case reports its share of
# steady-window steps without contact, its vertical force's min and max and its sinkage's
# trend, and `scm run` warns (file, case, figure) where they say the window is not steady or
# the model is outside its validity, and nowhere else. Cases: the shipped sinkage scene (no
# warning; both Bekker references beside each other), a wheel dropped with the window opened
# while it still falls (lost contact, a force swing, a trend), a 10 kN load (deeper than the
# radius).
# Usage: trust_warnings.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -u
scm="$1"; src="$2"; work="$3/trust_warnings"
rm -rf "$work"; mkdir -p "$work"
fail=0
variant() {  # variant NAME PYTHON-EXPRESSION-ON-s: a 10 mm copy of the sinkage scene, changed
  python3 - "$src/datasets/scenes/wheel-sinkage-dry-sand.json" "$work/$1.json" "$2" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
s["soil"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), s["soil"])
s["terrain"]["spacing"] = 0.01
exec(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"))
PY
}
run() {  # run NAME SCENE: stderr to NAME.err
  "$scm" run "$2" --out "$work/$1" --no-plot >/dev/null 2>"$work/$1.err" || { echo "FAIL $1: exit $?"; cat "$work/$1.err"; fail=1; }
}
expect() {  # expect NAME PATTERN: a warning line naming the file with PATTERN
  if grep -q "^scm: warning: $2: slip [0-9.]*: .*$3" "$work/$1.err"; then echo "ok   $1 warns: $3"
  else echo "FAIL $1: no warning matching '$3'"; cat "$work/$1.err"; fail=1; fi
}
run shipped "$src/datasets/scenes/wheel-sinkage-dry-sand.json"
if grep -q "scm: warning" "$work/shipped.err"; then echo "FAIL shipped: warned"; cat "$work/shipped.err"; fail=1
else echo "ok   shipped: no warning"; fi
variant dropped 's["rig"]["start_z"] = 0.25; s["duration"] = 1.5; s["rig"]["steady_from"] = 0.2'
run dropped "$work/dropped.json"
expect dropped "$work/dropped.json" "no contact in"
expect dropped "$work/dropped.json" "vertical force swings"
expect dropped "$work/dropped.json" "sinkage still grows"
variant heavy 's["rig"]["mass"] = 1019.37; s["duration"] = 3.0; s["rig"]["steady_from"] = 2.0'
run heavy "$work/heavy.json"
expect heavy "$work/heavy.json" "deeper than its radius"
python3 - "$work" <<'PY' || fail=1
import csv, json, sys
w = sys.argv[1]
s = json.load(open(f"{w}/shipped/summary.json"))
assert 0 < s["bstar"] < 0.1 and s["bekker_exact_bstar"] < s["bekker_exact"], (s["bstar"], s["bekker_exact_bstar"])
for name in ("shipped", "dropped", "heavy"):
    case = json.load(open(f"{w}/{name}/summary.json"))["sweep"][0]
    row = next(csv.DictReader(open(f"{w}/{name}/sweep.csv")))
    for k in ("contact_lost_share", "vertical_force_min", "vertical_force_max", "sinkage_trend", "bekker_exact_bstar"):
        assert k in case, (name, k)
    assert abs(float(row["contact_lost_share"]) - case["contact_lost_share"]) < 1e-9, (row["contact_lost_share"], case["contact_lost_share"])
    print(f"{name}: lost {case['contact_lost_share']:.3f}, Fz {case['vertical_force_min']:.1f}..{case['vertical_force_max']:.1f} N, "
          f"trend {1e3 * case['sinkage_trend']:+.4f} mm/s, sinkage {1e3 * case['sinkage']:.2f} mm")
shipped = json.load(open(f"{w}/shipped/summary.json"))["sweep"][0]
assert shipped["contact_lost_share"] == 0 and shipped["vertical_force_max"] - shipped["vertical_force_min"] < 10
assert json.load(open(f"{w}/dropped/summary.json"))["sweep"][0]["contact_lost_share"] > 0
PY
exit $fail

#!/usr/bin/env bash
# Bad input gets a one-line error ("scm: error: ...") naming the file, the field and the value,
# exit status 2, and no summary.json. tests/cli/bad_inputs.py holds the full table by category.
# Usage: bad_inputs.sh SCM_BINARY WORK_DIR
set -u
scm="$1"
work="$2/bad_inputs"
rm -rf "$work" && mkdir -p "$work"
fail=0; passed=0

# expect NAME FILE EXPECTED_SUBSTRING... : scm run must fail and print every substring.
expect() {
  local name="$1" scene="$2"; shift 2
  local out="$work/out_$name"
  local msg rc
  msg=$("$scm" run "$scene" --out "$out" --no-plot 2>&1 >/dev/null); rc=$?
  if [ "$rc" -ne 2 ]; then echo "FAIL $name: exit $rc (want 2)"; fail=$((fail+1)); return; fi
  if [ "${msg#scm: error: }" = "$msg" ]; then echo "FAIL $name: not an 'scm: error:' line: $msg"; fail=$((fail+1)); return; fi
  for s in "$@"; do
    if ! grep -qF -- "$s" <<<"$msg"; then echo "FAIL $name: message lacks '$s': $msg"; fail=$((fail+1)); return; fi
  done
  if [ -e "$out/summary.json" ]; then echo "FAIL $name: summary.json written"; fail=$((fail+1)); return; fi
  if [ "$(wc -l <<<"$msg")" -ne 1 ]; then echo "FAIL $name: error is not one line: $msg"; fail=$((fail+1)); return; fi
  echo "ok   $name (exit $rc): $msg"; passed=$((passed+1))
}

press_scene() {  # press_scene FILE SOIL_JSON MESH_JSON [TERRAIN_JSON]
  local terrain="${4:-{\"spacing\": 0.01, \"size\": [1, 1], \"origin\": [-0.5, -0.5]\}}"
  cat >"$1" <<JSON
{"scenario": "press", "soil": $2, "terrain": $terrain, "dt": 0.01, "steps": 3,
 "bodies": [{"name": "b", "mesh": $3, "position": [0, 0, 0.0], "velocity": [0, 0, -0.5]}]}
JSON
}
soil='{"n": 0.63, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8}'
probe='{"type": "probe", "diameter": 0.15}'

printf '{"scenario": "press", "soil": ' >"$work/malformed.json"
expect malformed_json "$work/malformed.json" "$work/malformed.json" "malformed JSON"

expect missing_scene "$work/nope.json" "$work/nope.json" "cannot open"

echo '{"soil": "x.json"}' >"$work/noscenario.json"
expect missing_scenario "$work/noscenario.json" "noscenario.json" "'scenario'"

press_scene "$work/soil_n.json" '{"n": 5, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8}' "$probe"
expect soil_n_out_of_range "$work/soil_n.json" "soil_n.json" "'soil.n'" "5"

press_scene "$work/soil_phi.json" '{"n": 1, "kc": 2370, "kphi": 63000, "c": 880, "phi": 95}' "$probe"
expect soil_phi_out_of_range "$work/soil_phi.json" "'soil.phi'" "95"

press_scene "$work/soil_c.json" '{"n": 1, "kc": 2370, "kphi": 63000, "c": -3, "phi": 30}' "$probe"
expect soil_negative_c "$work/soil_c.json" "'soil.c'" "-3"

press_scene "$work/soil_missing.json" '{"n": 1, "kc": 2370, "kphi": 63000, "phi": 30}' "$probe"
expect soil_missing_field "$work/soil_missing.json" "'soil.c'" "missing"

press_scene "$work/soil_nan.json" '{"n": "NaN", "kc": 2370, "kphi": 63000, "c": 1, "phi": 30}' "$probe"
expect soil_nan "$work/soil_nan.json" "'soil.n'" "NaN"

echo '{"n": 0.63, "kc": 2370, "kphi": -1, "c": 880, "phi": 24.8}' >"$work/bad_soil_file.json"
press_scene "$work/soil_file.json" '"bad_soil_file.json"' "$probe"
expect soil_file_bad_kphi "$work/soil_file.json" "bad_soil_file.json" "'kphi'" "-1"

press_scene "$work/mesh_missing.json" "$soil" '{"type": "file", "path": "no_such_mesh.obj"}'
expect mesh_missing_file "$work/mesh_missing.json" "no_such_mesh.obj"

printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n' >"$work/degenerate.obj"
press_scene "$work/mesh_degenerate.json" "$soil" '{"type": "file", "path": "degenerate.obj"}'
expect mesh_all_degenerate "$work/mesh_degenerate.json" "degenerate.obj" "degenerate"

printf '# nothing\n' >"$work/empty.obj"
press_scene "$work/mesh_empty.json" "$soil" '{"type": "file", "path": "empty.obj"}'
expect mesh_empty "$work/mesh_empty.json" "empty.obj"

press_scene "$work/mesh_scale.json" "$soil" '{"type": "file", "path": "degenerate.obj", "scale": -1}'
expect mesh_bad_scale "$work/mesh_scale.json" "'bodies[0].mesh.scale'" "-1"

press_scene "$work/probe_bad.json" "$soil" '{"type": "probe", "diameter": -0.1}'
expect probe_negative_diameter "$work/probe_bad.json" "'bodies[0].mesh.diameter'" "-0.1"

press_scene "$work/mesh_type.json" "$soil" '{"type": "banana"}'
expect mesh_unknown_type "$work/mesh_type.json" "'bodies[0].mesh.type'" "banana"

press_scene "$work/spacing.json" "$soil" "$probe" '{"spacing": -0.01, "size": [1, 1]}'
expect negative_spacing "$work/spacing.json" "'terrain.spacing'" "-0.01"

cat >"$work/method.json" <<JSON
{"scenario": "bevameter", "soil": $soil, "options": {"footprint": "pixels"},
 "bevameter": {"diameters": [0.15, 0.3], "resolutions": [0.01], "methods": ["subcell"], "probes": ["fine"]}}
JSON
expect unknown_footprint "$work/method.json" "'options.footprint'" "pixels"

rig_scene() {  # rig_scene FILE RIG_EXTRA_JSON
  cat >"$1" <<JSON
{"scenario": "wheel_rig", "soil": $soil, "terrain": {"spacing": 0.01, "size": [1, 0.4], "origin": [-0.3, -0.2]},
 "dt": 0.01, "duration": 0.05,
 "rig": {"mass": 10, "radius": 0.15, "width": 0.1, "speed": 0.1, $2},
 "bodies": [{"name": "wheel", "mesh": {"type": "wheel", "radius": 0.15, "width": 0.1}, "position": [0, 0, 0.15]}]}
JSON
}
rig_scene "$work/rig_slip.json" '"slips": [0.1, 1.5]'
expect rig_slip_out_of_range "$work/rig_slip.json" "'rig.slips[1]'" "1.5"
rig_scene "$work/rig_zeta.json" '"zeta": -1'
expect rig_negative_zeta "$work/rig_zeta.json" "'rig.zeta'" "-1"
rig_scene "$work/rig_wheels.json" '"wheels": [[0.1, 0.0], [0.2]]'
expect rig_bad_wheel_offset "$work/rig_wheels.json" "'rig.wheels[1]" 

# A doubtful but valid setting warns (file, field, value) and still runs: grousers thinner than
# two grid spacings alias between the vertical rays (docs/equations.md §3).
cat >"$work/thin_grousers.json" <<JSON
{"scenario": "wheel_rig", "soil": $soil, "terrain": {"spacing": 0.01, "size": [1, 0.4], "origin": [-0.3, -0.2]},
 "dt": 0.01, "duration": 0.05, "rig": {"mass": 10, "radius": 0.15, "width": 0.1, "speed": 0.1},
 "bodies": [{"name": "wheel", "mesh": {"type": "grouser_wheel", "radius": 0.15, "width": 0.1, "grousers": 12,
             "grouser_height": 0.01, "grouser_thickness": 0.005}, "position": [0, 0, 0.15]}]}
JSON
msg=$("$scm" run "$work/thin_grousers.json" --out "$work/out_thin" --no-plot 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 0 ] && grep -qF "'bodies[0].mesh.grouser_thickness' = 0.005" <<<"$msg" && [ -e "$work/out_thin/summary.json" ]; then
  echo "ok   thin_grousers_warn: $msg"; passed=$((passed+1))
else
  echo "FAIL thin_grousers_warn (exit $rc): $msg"; fail=$((fail+1))
fi

msg=$("$scm" run "$work/method.json" --out "$work/out_threads" --threads 0 2>&1); rc=$?
if [ "$rc" -eq 2 ]; then echo "ok   threads_zero (exit $rc)"; passed=$((passed+1)); else echo "FAIL threads_zero (exit $rc)"; fail=$((fail+1)); fi

echo "$passed passed, $fail failed"
[ "$fail" -eq 0 ]

#!/usr/bin/env bash
# The wheel-rut scene's contract (issue 3): a .vdb with a grid named `height`, summary.json
# with the volume bookkeeping; and the same terrain and forces on 1 and on 2 threads.
# Usage: wheel_rut_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/wheel_rut_contract"
rm -rf "$work"
"$scm" run "$src/datasets/scenes/wheel-rut.json" --out "$work/t1" --threads 1 --no-plot >/dev/null
"$scm" run "$src/datasets/scenes/wheel-rut.json" --out "$work/t2" --threads 2 --no-plot >/dev/null
cmp "$work/t1/series.csv" "$work/t2/series.csv"
# .vdb files carry a random UUID: compare the terrain through its checksum instead.
python3 -c "import json,sys; a,b=(json.load(open(f))['terrain']['checksum'] for f in sys.argv[1:]); assert a==b,(a,b)" \
  "$work/t1/summary.json" "$work/t2/summary.json"
ls "$work"/t2/*.vdb >/dev/null
if [ -x /usr/bin/vdb_print ]; then
  /usr/bin/vdb_print -l "$work/t2/terrain_final.vdb" | grep -q "Name: height"
  /usr/bin/vdb_print -l "$work/t2/terrain_final.vdb" | grep -q "voxel size: 0.005"
else
  echo "vdb_print missing: install libopenvdb-tools"; exit 1
fi
python3 - "$work/t2/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
v = s["volume"]
for k in ("displaced", "deposited", "eroded_net", "relative_error"):
    assert k in v, k
assert v["displaced"] > 0 and v["relative_error"] <= 1e-6, v
assert any(x.get("vdb") for x in s["snapshots"]), s["snapshots"]
print("wheel-rut contract ok:", v)
PY
echo "1 passed, 0 failed"

#!/usr/bin/env bash
# The bevameter scene's summary.json contract (issue 2), and the same numbers on 1 and on
# 2 threads. Usage: bevameter_contract.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/bevameter_contract"
rm -rf "$work"
"$scm" run "$src/datasets/scenes/bevameter-dlr-a.json" --out "$work/t1" --threads 1 --no-plot >/dev/null
"$scm" run "$src/datasets/scenes/bevameter-dlr-a.json" --out "$work/t2" --threads 2 --no-plot >/dev/null
cmp "$work/t1/bevameter_curves.csv" "$work/t2/bevameter_curves.csv"
cmp "$work/t1/identification.csv" "$work/t2/identification.csv"
python3 - "$work/t2/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ids = s["identification"]
keys = {(i["method"], i["probe"], i["resolution"]) for i in ids}
want = {(m, p, r) for m in ("columns", "rays", "subcell") for p in ("fine", "paper") for r in (0.005, 0.0075, 0.01)}
assert keys == want, sorted(want - keys)
for i in ids:
    for part in ("applied", "identified"):
        assert set(i[part]) >= {"n", "kc", "kphi"}, i
    if i["method"] == "subcell" and i["probe"] == "fine":
        for k in ("n", "kc", "kphi"):
            err = abs(i["identified"][k] / i["applied"][k] - 1)
            assert err < 0.01, (i, k, err)
mfe = s["max_force_error"]
assert set(mfe) == {"columns", "rays", "subcell"}, mfe
assert mfe["subcell"] < 0.01, mfe
print("bevameter contract ok; max_force_error", mfe)
PY
echo "1 passed, 0 failed"

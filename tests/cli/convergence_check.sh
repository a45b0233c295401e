#!/usr/bin/env bash
# The Bekker wheel's steady sinkage over grid spacing x time step (issue 9; label `long`, ~5 min):
# scripts/convergence.py runs the matrix; here, every run is steady (no step of its window
# without contact, no warning) and at every dt the error against Bekker with the run's own b*
# falls as the grid is refined.
# Usage: convergence_check.sh SCM_BINARY SOURCE_DIR WORK_DIR
set -eu
scm="$1"; src="$2"; work="$3/convergence"
rm -rf "$work"
python3 "$src/scripts/convergence.py" --scm "$scm" --out "$work"
python3 - "$work/convergence.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
for r in c["runs"]:
    assert r["contact_lost_share"] == 0, r
    assert not r["warnings"], r["warnings"]
for dt in sorted({r["dt_s"] for r in c["runs"]}):
    rs = sorted((r for r in c["runs"] if r["dt_s"] == dt), key=lambda r: -r["d_m"])
    errs = [abs(r["error_bstar"]) for r in rs]
    assert all(a > b for a, b in zip(errs, errs[1:])), (dt, errs)
print("every run steady; the error against Bekker (b*) falls with d at every dt")
PY

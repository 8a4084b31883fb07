#!/usr/bin/env bash
# run_scaling.sh - `isosweep run` with each [scaling] method: logls, pga and sat1 jobs all run
# (pga and sat1 have no band of their own and must not ask the job for one) and give
# finite, positive, different record factors.
set -euo pipefail
bin=${ISW_BIN:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no h5py/numpy"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for m in logls pga sat1; do
  extra=""
  [ "$m" = sat1 ] && extra="t1 = 1.0"
  cat > "$tmp/$m.job" <<JOB
[job]
name = scaling-$m
[grid g]
C = 50
K = 200
h1h0 = 1.0/0.8
mu0 = 0.02, 0.1
r = 0.01
[records]
source = synth
count = 3
seed = 2
[scaling]
method = $m
$extra
[levels]
pga = 0.2, 0.6
JOB
  "$bin" run "$tmp/$m.job" -o "$tmp/$m.h5" --quiet --threads 1 || { echo "$m: run failed"; exit 1; }
done
$py - "$tmp" <<'PY'
import sys, h5py, numpy as np
d = sys.argv[1]
scales = {m: h5py.File(f"{d}/{m}.h5", "r")["records/scale"][:] for m in ("logls", "pga", "sat1")}
for m, s in scales.items():
    assert s.shape == (3,) and np.all(np.isfinite(s)) and np.all(s > 0), (m, s)
# the three methods give different factors for the same records
assert not np.allclose(scales["pga"], scales["logls"]) and not np.allclose(scales["pga"], scales["sat1"])
print("factors:", {m: np.round(s, 4).tolist() for m, s in scales.items()})
PY

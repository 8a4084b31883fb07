#!/usr/bin/env bash
# demo_run.sh - the README's main command: jobs/demo.job through mpiexec -n 2. Exit 0, a
# complete cube with the job's sizes and text, counts equal to the peaks' exceedances, plain
# progress lines (stderr is not a terminal) and a summary; a second run without --force is
# refused and leaves the cube alone.
set -euo pipefail
bin=${ISW_BIN:?}
mpiexec=${ISW_MPIEXEC:-mpiexec}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no h5py/numpy"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
job=$ISW_SOURCE_DIR/jobs/demo.job
rc=0
$mpiexec --allow-run-as-root --oversubscribe -n 2 "$bin" run "$job" -o "$tmp/demo.h5" \
  --progress 2 2>"$tmp/err" || rc=$?
if grep -q "built without spectrum.h" "$tmp/err"; then
  echo "skip: this build has no spectrum/synth modules yet"; exit 77
fi
cat "$tmp/err"
[ "$rc" = 0 ] || { echo "run failed: $rc"; exit 1; }
grep -q "isosweep: run: .* analyses in .* on 2 ranks" "$tmp/err" || { echo "no summary"; exit 1; }
if grep -q $'\r' "$tmp/err"; then echo "carriage returns on a non-terminal"; exit 1; fi
n=$(grep -c "analyses (" "$tmp/err" || true)
secs=$($py -c "import h5py; print(h5py.File('$tmp/demo.h5')['run'].attrs['wall_s'])")
$py - "$n" "$secs" <<'PY'
import sys
n, s = int(sys.argv[1]), float(sys.argv[2])
assert n <= s / 2 + 2, f"{n} progress lines in {s:.1f} s: a flood"
PY
"$ISW_BIN" check "$job" > "$tmp/check"
$py - "$tmp/demo.h5" "$job" "$tmp/check" <<'PY'
import sys, re, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
check = open(sys.argv[3]).read()
ncases = int(re.search(r"^cases\s+(\d+)", check, re.M).group(1))
nrec = int(re.search(r"^records\s+(\d+)", check, re.M).group(1))
nlev = int(re.search(r"^levels\s+(\d+)", check, re.M).group(1))
assert f.attrs["complete"] == 1
assert f["counts"].shape == (ncases, nlev, 3, 4), f["counts"].shape
assert f["peaks"].shape == (ncases, nrec, nlev, 3)
assert f["run"].attrs["ranks"] == 2
assert f["run/job_text"][()].decode() == open(sys.argv[2]).read()
pk, ds = f["peaks"][...], f["damage_states"][...]
resp = np.stack([pk[..., 0], pk[..., 1], np.abs(pk[..., 2])], axis=-1)
ok = f["failed"][...] == 0
again = (resp[..., None] > ds).sum(axis=1)
assert (again[ok] == f["counts"][...][ok]).all()
assert not np.isnan(pk).any()
sc = f["records/scale"][:]
assert (sc > 0).all() and f["records/source"][0].decode().startswith("synth:")
print("demo cube ok:", f["counts"].shape, "wall", f["run"].attrs["wall_s"], "s")
PY
before=$(md5sum < "$tmp/demo.h5")
rc=0; "$bin" run "$job" -o "$tmp/demo.h5" --quiet 2>"$tmp/err2" || rc=$?
# The complete cube of the same job is recognised (exit 0, untouched); --no-journal runs
# keep the plain refusal of an existing output.
[ "$rc" = 0 ] && grep -q "already the complete cube" "$tmp/err2" || { echo "not recognised: $rc"; cat "$tmp/err2"; exit 1; }
rc=0; "$bin" run "$job" -o "$tmp/demo.h5" --quiet --no-journal 2>"$tmp/err2" || rc=$?
[ "$rc" = 1 ] && grep -q "exists (use --force" "$tmp/err2" || { echo "no refusal: $rc"; cat "$tmp/err2"; exit 1; }
[ "$before" = "$(md5sum < "$tmp/demo.h5")" ] || { echo "the cube changed"; exit 1; }
echo "demo_run: ok"

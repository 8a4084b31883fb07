#!/usr/bin/env bash
# engine_determinism.sh - the cube is bit-identical whatever ranks, threads and chunking
# computed it: 1 rank x 1 thread vs 2 ranks x 2 threads vs 4 oversubscribed ranks vs other
# chunkings (cases per item, items per task), on a built-in sweep (engine_drv) and through
# `isosweep run` on a tiny job. Compares /counts, /failed, /unsettled and /peaks byte for byte
# with h5py, and checks that an existing output is refused.
set -euo pipefail
drv=${ISW_ENGINE_DRV:?}
mpiexec=${ISW_MPIEXEC:-mpiexec}
py=/usr/bin/python3
if ! $py -c 'import h5py, numpy' 2>/dev/null; then
  echo "skip: /usr/bin/python3 lacks h5py or numpy"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mpi="$mpiexec --allow-run-as-root --oversubscribe"

"$drv" "$tmp/serial.h5" --threads 1
$mpi -n 2 "$drv" "$tmp/r2t2.h5" --threads 2
$mpi -n 4 "$drv" "$tmp/r4.h5"
$mpi -n 2 "$drv" "$tmp/r2c1.h5" --threads 1 --chunk 1 --cpi 3
"$drv" "$tmp/t2c5.h5" --threads 2 --cpi 5

# An existing output is refused (exit 3 = ISW_ERR_EXISTS) and left alone.
before=$(md5sum < "$tmp/serial.h5")
rc=0; "$drv" "$tmp/serial.h5" --threads 1 2>"$tmp/err" || rc=$?
[ "$rc" = 3 ] || { echo "expected refusal (3), got $rc"; cat "$tmp/err"; exit 1; }
grep -q "exists (use --force" "$tmp/err" || { echo "no 'exists' message"; cat "$tmp/err"; exit 1; }
[ "$before" = "$(md5sum < "$tmp/serial.h5")" ] || { echo "existing output changed"; exit 1; }
[ ! -e "$tmp/serial.h5.tmp" ] || { echo "left a .tmp behind"; exit 1; }
"$drv" "$tmp/serial.h5" --threads 1 --force

# The same through the command line on a tiny job (synthetic records, scaling, the job's
# cases_per_item): one rank x 1 thread with 4 cases per item vs 4 ranks with 1 case per item.
job() {
  cat <<JOB
[job]
name = tiny
[grid g]
C = 0, 50
K = 100, 300
h1h0 = 1.0/0.8
mu0 = 0.005
r = 0, 0.01, 0.04
[records]
source = synth
count = 3
seed = 1
[levels]
pga = 0.2:1.0:0.2
[output]
peaks = yes
cases_per_item = $1
JOB
}
job 4 > "$tmp/tiny4.job"
job 1 > "$tmp/tiny1.job"
"$ISW_BIN" run "$tmp/tiny4.job" -o "$tmp/job_serial.h5" --threads 1 --quiet
$mpi -n 4 "$ISW_BIN" run "$tmp/tiny1.job" -o "$tmp/job_r4.h5" --quiet
$mpi -n 2 "$ISW_BIN" run "$tmp/tiny4.job" -o "$tmp/job_r2t2.h5" --threads 2 --quiet

$py - "$tmp"/job_serial.h5 "$tmp"/job_r4.h5 "$tmp"/job_r2t2.h5 <<'PY'
import sys, h5py
ref = h5py.File(sys.argv[1], "r")
assert ref["counts"][...].sum() > 0
bad = 0
for path in sys.argv[2:]:
    f = h5py.File(path, "r")
    for n in ["counts", "failed", "unsettled", "peaks", "records/scale", "records/hash"]:
        if ref[n][...].tobytes() != f[n][...].tobytes():
            print(f"{path}: /{n} differs"); bad += 1
    print(f"{path}: ranks {f['run'].attrs['ranks']}, cases_per_item "
          f"{f['run'].attrs['cases_per_item']}: {'DIFFERENT' if bad else 'identical'}")
sys.exit(1 if bad else 0)
PY

$py - "$tmp"/serial.h5 "$tmp"/r2t2.h5 "$tmp"/r4.h5 "$tmp"/r2c1.h5 "$tmp"/t2c5.h5 <<'PY'
import sys, h5py, numpy as np
ref = h5py.File(sys.argv[1], "r")
assert ref.attrs["complete"] == 1
names = ["counts", "failed", "unsettled", "peaks"]
c = ref["counts"][...]
assert c.sum() > 0, "the reference cube counts nothing: the test would be vacuous"
assert c.max() <= ref["records/name"].shape[0]
assert not np.isnan(ref["peaks"][...]).any()
bad = 0
for path in sys.argv[2:]:
    f = h5py.File(path, "r")
    assert f.attrs["complete"] == 1, path
    for n in names:
        a, b = ref[n][...], f[n][...]
        if a.shape != b.shape or a.dtype != b.dtype or a.tobytes() != b.tobytes():
            print(f"{path}: /{n} differs from the 1 x 1 run")
            bad += 1
    print(f"{path}: ranks {f['run'].attrs['ranks']}, threads {f['run'].attrs['threads']}: "
          f"{'identical' if not bad else 'DIFFERENT'}")
sys.exit(1 if bad else 0)
PY

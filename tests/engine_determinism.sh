#!/usr/bin/env bash
# engine_determinism.sh - the cube is bit-identical whatever ranks, threads and chunking
# computed it: 1 rank x 1 thread vs 2 ranks x 2 threads vs 4 oversubscribed ranks vs other
# chunkings (cases per item, items per task). Compares /counts, /failed, /unsettled and /peaks
# byte for byte with h5py, and checks that an existing output is refused.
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

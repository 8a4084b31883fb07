#!/usr/bin/env bash
# cube_read.sh - a cube read by h5dump -H and by h5py: the contract names, shapes, types,
# labelled axes and units; /counts recomputed from /peaks and /damage_states (strictly greater,
# |residual|) equals the stored counts; `isosweep show` prints a table; and the README's
# five-line h5py snippet (tests/fragility_snippet.py) runs and writes a PNG.
set -euo pipefail
drv=${ISW_ENGINE_DRV:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy, matplotlib' 2>/dev/null || { echo "skip: no h5py/numpy/matplotlib"; exit 77; }
command -v h5dump >/dev/null || { echo "skip: no h5dump"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$drv" "$tmp/cube.h5" --threads 2 2>/dev/null

h5dump -H "$tmp/cube.h5" > "$tmp/header"
for name in levels cases records damage_states counts failed unsettled peaks run; do
  grep -Eq "(DATASET|GROUP) \"$name\"" "$tmp/header" || { echo "h5dump: no /$name"; exit 1; }
done
grep -q 'ATTRIBUTE "complete"' "$tmp/header" || { echo "h5dump: no complete attribute"; exit 1; }

$py - "$tmp/cube.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["complete"] == 1
nl, nc, nr = f["levels"].shape[0], f["cases/K"].shape[0], f["records/name"].shape[0]
for p, u in [("mass", "t"), ("C", "kN s/m"), ("K", "kN/m"), ("h1", "m"), ("h0", "m"),
             ("mu0", "1"), ("r", "1/m"), ("vd", "1/m")]:
    d = f["cases/" + p]
    assert d.shape == (nc,), p
    assert d.attrs["units"] == u, (p, d.attrs["units"])
law = f["cases/law"]                                  # an enumeration, CF style
keys = law.attrs["flag_meanings"].split()             # laws are appended, never reordered
assert keys[:2] == ["const", "variable"] and list(law.attrs["flag_values"]) == list(range(len(keys)))
assert set(np.unique(law[:])) <= set(range(len(keys)))
for p in ("mu0", "r", "vd"):                          # the laws each friction parameter enters
    assert set(f["cases/" + p].attrs["friction_laws"].split()) <= set(keys), p
assert "friction_laws" not in f["cases/K"].attrs
assert f["cases/grid"].shape == (nc,)
for p in ["name", "scale", "dt", "npts", "source", "hash"]:
    assert f["records/" + p].shape == (nr,), p
# levels in the job's g, as UDUNITS reads it; one unit per measure on the mixed-unit arrays
assert f["levels"].attrs["units"] == "%g m/s^2" % f["cases"].attrs["g_mps2"], f["levels"].attrs["units"]
for n in ("damage_states", "peaks"):
    assert "units" not in f[n].attrs and f[n].attrs["measure_units"] == "m/s^2, m, m", n
c = f["counts"]
assert c.shape == (nc, nl, 3, 4) and c.dtype == np.uint32
assert [d.label for d in c.dims] == ["case", "level", "measure", "damage_state"]
assert np.allclose(c.dims[1][0][:], f["levels"][:])           # the level axis is /levels
assert [s.decode() for s in c.dims[2][0][:]] == ["acceleration", "displacement", "residual"]
assert c.chunks is not None and c.compression == "gzip"
assert f["failed"].shape == (nc, nl) and f["unsettled"].shape == (nc, nl)
ds = f["damage_states"][...]
assert ds.shape == (3, 4) and np.all(np.diff(ds, axis=1) > 0)
pk = f["peaks"]
assert pk.shape == (nc, nr, nl, 3)
assert [d.label for d in pk.dims] == ["case", "record", "level", "measure"]
peaks = pk[...]
# The reduction, recomputed independently from the peaks.
resp = np.stack([peaks[..., 0], peaks[..., 1], np.abs(peaks[..., 2])], axis=-1)  # c r l m
exceed = resp[..., None] > ds[None, None, None, :, :]                          # c r l m k
ok = (f["failed"][...] == 0).all()
assert ok, "the fixture sweep should have no failed analyses"
again = exceed.sum(axis=1).astype(np.uint32)                                   # c l m k
counts = c[...]
assert (again == counts).all(), "counts differ from the peaks' exceedances"
assert counts.sum() > 0 and (counts <= nr).all()
assert (np.diff(counts.astype(int), axis=3) <= 0).all(), "DS counts must not grow with DS"
assert (peaks[..., 2] < 0).any() or (peaks[..., 2] > 0).any()
run = f["run"]
for a in ["isosweep_version", "git_revision", "start_time", "end_time", "ranks", "threads",
          "topology", "wall_s", "job_hash", "input_hash"]:
    assert a in run.attrs, a
assert "package" in run.attrs["topology"]
assert run["job_text"][()].decode().startswith("#")
assert b"rank 0:" in run["binding"][()]
print(f"h5py: {nc} cases x {nr} records x {nl} levels, counts match peaks")
PY

"$ISW_BIN" show "$tmp/cube.h5" --case 1 --pga 0.6 > "$tmp/show"
grep -q "complete cube" "$tmp/show" || { echo "show: no summary"; cat "$tmp/show"; exit 1; }
grep -Eq "^  displacement +[0-9.]+%" "$tmp/show" || { echo "show: no table"; cat "$tmp/show"; exit 1; }
"$ISW_BIN" show "$tmp/cube.h5" --where 'law=variable' --curves --max 1 > "$tmp/curves"
grep -q "variable increment" "$tmp/curves" || { echo "show --where law=variable"; exit 1; }
[ "$(grep -cE '^  [0-9.]+ +\|' "$tmp/curves")" = 6 ] || { echo "show --curves: not 6 levels"; cat "$tmp/curves"; exit 1; }
rc=0; "$ISW_BIN" show "$tmp/cube.h5" --where 'Q=1' 2>/dev/null || rc=$?
[ "$rc" = 2 ] || { echo "show --where with an unknown key: exit $rc, expected 2"; exit 1; }
rc=0; "$ISW_BIN" show "$tmp/header" 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "not an HDF5 file" "$tmp/err" || { echo "show on a text file"; exit 1; }
# a cube of another measure list (one measure more on its /measure axis) is refused by name
cp "$tmp/cube.h5" "$tmp/other.h5"
$py - "$tmp/other.h5" <<'PY'
import sys, h5py, numpy
with h5py.File(sys.argv[1], "r+") as f:
    names = list(f["measure"].asstr()[...]) + ["extra"]
    del f["measure"]
    f["measure"] = numpy.array(names, dtype=h5py.string_dtype())
PY
rc=0; "$ISW_BIN" show "$tmp/other.h5" 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "response measures, this isosweep" "$tmp/err" ||
    { echo "show on a cube of another measure list: exit $rc"; cat "$tmp/err"; exit 1; }

(cd "$tmp" && $py "$ISW_SOURCE_DIR/tests/fragility_snippet.py")
$py - "$tmp/fragility.png" <<'PY'
import sys
b = open(sys.argv[1], "rb").read()
assert b[:8] == b"\x89PNG\r\n\x1a\n" and len(b) > 5000, "not a plot"
PY
echo "cube_read: ok"

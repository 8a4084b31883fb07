#!/usr/bin/env bash
# cube_export.sh - `isosweep export` on a real cube (tests/data/xr_small.job, then `isosweep
# fragility`): each table's header is the documented one; the counts, parameters and peaks read
# back from the CSV equal what h5py reads (exactly); p_exceed is count / nrecords; the fits
# table carries every dataset of /fragility, including one added to the group afterwards; the
# ranking's ranks equal `isosweep optimize --csv`'s; a table the cube lacks is refused.
set -euo pipefail
bin=${ISW_BIN:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: needs python3-h5py and python3-numpy"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "cube_export: $*"; exit 1; }
"$bin" run "$ISW_SOURCE_DIR/tests/data/xr_small.job" -o "$tmp/c.h5" 2>"$tmp/err" ||
  { cat "$tmp/err"; exit 1; }
rc=0; "$bin" export "$tmp/c.h5" --what fits > /dev/null 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "no fitted curves (run 'isosweep fragility" "$tmp/err" ||
  { cat "$tmp/err"; fail "fits without /fragility: exit $rc"; }
"$bin" fragility "$tmp/c.h5" > /dev/null
# A per-fit field the exporter has never heard of appears as a column without code change.
$py - "$tmp/c.h5" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r+")
t = f["fragility/theta"]
d = f["fragility"].create_dataset("theta_probe", data=t[...] * 1.5)
d.attrs["units"] = t.attrs["units"]
PY
"$bin" export "$tmp/c.h5" -o "$tmp/out" 2>"$tmp/err" || { cat "$tmp/err"; fail "export -o DIR"; }
grep -q "counts: 300 rows -> $tmp/out/counts.csv" "$tmp/err" || { cat "$tmp/err"; fail "summary"; }
"$bin" export "$tmp/c.h5" --what counts > "$tmp/stdout.csv" 2>/dev/null
cmp -s "$tmp/stdout.csv" "$tmp/out/counts.csv" || fail "--what counts on stdout differs from the folder's"
"$bin" optimize "$tmp/c.h5" --pga 0.8 --csv "$tmp/opt.csv" > /dev/null || [ $? = 3 ]
$py - "$tmp/c.h5" "$tmp/out" "$tmp/opt.csv" <<'PY'
import sys, csv, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
out = sys.argv[2]
def table(name):
    with open(f"{out}/{name}.csv", newline="") as fp:
        rows = list(csv.reader(fp))
    return rows[0], rows[1:]
case = ["case", "mass_t", "C_kN_s_m", "K_kN_m", "h1_m", "h0_m", "mu0", "r_per_m", "vd_per_m",
        "law", "grid"]
params = ["mass", "C", "K", "h1", "h0", "mu0", "r", "vd"]
num = lambda s: float(s) if s != "" else float("nan")
nc, nl, nr = f["counts"].shape[0], f["levels"].shape[0], f["records/name"].shape[0]
lev = f["levels"][...]

h, rows = table("counts")
assert h == case + ["pga_g", "measure", "damage_state", "threshold", "threshold_unit", "count",
                    "nrecords", "p_exceed", "failed", "unsettled"], h
assert len(rows) == nc * nl * 12, len(rows)
meas = ["acceleration", "displacement", "residual"]
got = np.zeros(f["counts"].shape, dtype=np.int64)
for r in rows:
    c, l = int(r[0]), int(np.flatnonzero(lev == float(r[11]))[0])
    m, k = meas.index(r[12]), int(r[13][2:]) - 1
    got[c, l, m, k] = int(r[16])
    for i, p in enumerate(params):
        assert float(r[1 + i]) == f["cases/" + p][c], (p, r)
    assert r[9] == ("const", "variable")[f["cases/law"][c]] and r[10] == f["cases/grid"][c].decode()
    assert float(r[14]) == f["damage_states"][m, k] and int(r[17]) == nr
    assert float(r[18]) == int(r[16]) / nr
    assert int(r[19]) == f["failed"][c, l] and int(r[20]) == f["unsettled"][c, l]
assert (got == f["counts"][...]).all(), "counts differ from the cube's"
assert got.sum() > 0

h, rows = table("peaks")
assert h == case + ["record", "record_name", "pga_g", "acc_m_s2", "disp_m", "resid_m"], h
pk = f["peaks"][...]
assert len(rows) == pk.shape[0] * pk.shape[1] * pk.shape[2]
for r in rows:
    c, rec, l = int(r[0]), int(r[11]), int(np.flatnonzero(lev == float(r[13]))[0])
    assert r[12] == f["records/name"][rec].decode()
    assert [num(x) for x in r[14:17]] == list(pk[c, rec, l]), r

h, rows = table("fits")
g = f["fragility"]
names = sorted(g.keys())
assert "theta_probe" in names and "theta_hi" in names
cols, col_of = [], {}
for n in names:
    u = g[n].attrs.get("units")
    u = "g" if u == f["levels"].attrs["units"] else u
    col_of[n] = 13 + len(cols)
    cols.append(n if u in (None, "1") else f"{n}_{u}")
    if "flag_meanings" in g[n].attrs:
        cols.append(n + "_meanings")
assert h == case + ["measure", "damage_state"] + cols, h
assert len(rows) == nc * 12
for r in rows:
    c, m, k = int(r[0]), meas.index(r[11]), int(r[12][2:]) - 1
    for n in names:
        v, x = num(r[col_of[n]]), g[n][c, m, k]
        assert (np.isnan(v) and np.isnan(x)) or v == x, (n, r)
    fl = int(r[h.index("flag")])
    keys = g["flag"].attrs["flag_meanings"].split()
    masks = list(g["flag"].attrs["flag_masks"])
    assert r[h.index("flag_meanings")].split() == [kk for kk, mm in zip(keys, masks) if fl & mm]

h, rows = table("ranking")
assert h[:1] + h[1:12] == ["rank"] + case and h[12:15] == ["pga_g", "objective", "feasible"], h
assert h[15:] == [f"P_{m}_DS{k}" for m in ("acc", "disp", "resid") for k in range(1, 5)], h
assert len(rows) == nc and all(float(r[12]) == 0.8 for r in rows)
mine = {int(r[1]): r[0] for r in rows}
with open(sys.argv[3], newline="") as fp:
    opt = list(csv.DictReader(fp))
assert {int(o["case"]): o["rank"] for o in opt} == mine, (mine, opt)
try:
    import pandas as pd
    df = pd.read_csv(f"{out}/counts.csv")
    assert df["count"].sum() == f["counts"][...].sum() and "K_kN_m" in df.columns
except ImportError:
    print("pandas not installed: its read_csv check skipped")
print(f"export: {nc} cases, counts/peaks/fits/ranking read back equal to the cube")
PY
# Peaks the cube does not keep: refused with the reason.
$py - "$tmp/c.h5" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r+")
del f["peaks"]
PY
rc=0; "$bin" export "$tmp/c.h5" --what peaks > /dev/null 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "keeps no per-analysis peaks" "$tmp/err" || { cat "$tmp/err"; fail "peaks: exit $rc"; }
"$bin" export "$tmp/c.h5" -o "$tmp/out2" 2>/dev/null
[ ! -e "$tmp/out2/peaks.csv" ] && [ -s "$tmp/out2/counts.csv" ] || fail "a folder without peaks"
echo "cube_export: ok"

#!/usr/bin/env bash
# cube_xarray.sh - a real cube (tests/data/xr_small.job, then `isosweep fragility`) opened by
# xarray with both netCDF engines (h5netcdf and netCDF4): every dataset's axes are named
# dimensions (no phony_dim), the case parameters, the law, the grid and the record names are
# coordinates, the coordinates and one count equal what h5py reads, every group opens, and
# the pandas table of the counts carries the parameters as columns.
set -euo pipefail
bin=${ISW_BIN:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy, xarray, h5netcdf, netCDF4' 2>/dev/null ||
  { echo "skip: needs python3-xarray, python3-h5netcdf, python3-netcdf4 and python3-h5py"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" run "$ISW_SOURCE_DIR/tests/data/xr_small.job" -o "$tmp/c.h5" 2>"$tmp/err" ||
  { cat "$tmp/err"; exit 1; }
"$bin" fragility "$tmp/c.h5" > /dev/null
$py - "$tmp/c.h5" <<'PY'
import sys, warnings, h5py, numpy as np, xarray as xr
warnings.simplefilter("ignore")
path = sys.argv[1]
f = h5py.File(path, "r")
params = [k for k in f["cases"].keys()]                # every parameter, law and grid
assert {"mass", "K", "C", "law", "grid"} <= set(params), params
nc, nl, nr = f["counts"].shape[0], f["levels"].shape[0], f["records/name"].shape[0]
# the measures: the rows of schema.h's ISW_MEASURE_LIST (their names, in order)
import os, re
src = open(os.path.join(os.environ["ISW_SOURCE_DIR"], "include/isosweep/schema.h")).read()
rows = re.search(r"#define ISW_MEASURE_LIST\(X\)((?:.*\\\n)*.*\n)", src).group(1)
mnames = re.findall(r'X\(\w+, "[^"]*", "([^"]*)"', rows)
assert len(mnames) >= 1, rows
dims = {"counts": ("case", "levels", "measure", "damage_state"),
        "failed": ("case", "levels"), "unsettled": ("case", "levels"),
        "peaks": ("case", "record", "levels", "measure"),
        "damage_states": ("measure", "damage_state")}
for eng in ("h5netcdf", "netcdf4"):
    ds = xr.open_dataset(path, engine=eng)
    for v, d in dims.items():
        assert ds[v].dims == d, (eng, v, ds[v].dims)
    assert dict(ds.sizes) == {"case": nc, "levels": nl, "measure": len(mnames), "damage_state": 4,
                              "record": nr}, (eng, dict(ds.sizes))
    for p in params + ["record_name"]:
        assert p in ds.coords, (eng, p, list(ds.coords))
    for p in params:
        a, b = ds.coords[p].values, f["cases/" + p][...]
        if b.dtype.kind == "O":
            b = np.array([s.decode() for s in b], dtype=object)
        assert (a == b).all(), (eng, p)
    assert ds.coords["K"].attrs["units"] == "kN/m" and "long_name" in ds.coords["K"].attrs
    assert list(ds["record_name"].values) == [s.decode() for s in f["records/name"][...]]
    assert np.array_equal(ds["levels"].values, f["levels"][...])
    assert ds["levels"].attrs["units"].endswith(" m/s^2")
    assert list(ds["measure"].values) == mnames, (eng, list(ds["measure"].values), mnames)
    c, l = nc - 1, nl // 2
    m = len(mnames) - 1
    x = int(ds["counts"].isel(case=c, levels=l).sel(measure=mnames[m], damage_state="DS1"))
    assert x == int(f["counts"][c, l, m, 0]), (eng, x)
    assert np.array_equal(ds["peaks"].values, f["peaks"][...], equal_nan=True), eng
    for g in ("cases", "records", "fragility", "run"):
        gd = xr.open_dataset(path, engine=eng, group=g)
        bad = [d for d in gd.dims if str(d).startswith("phony_dim")]
        assert not bad, (eng, g, bad)
    fr = xr.open_dataset(path, engine=eng, group="fragility")
    assert fr["theta"].dims == ("case", "measure", "damage_state"), (eng, fr["theta"].dims)
    assert np.array_equal(fr["theta"].values, f["fragility/theta"][...], equal_nan=True)
    df = ds["counts"].to_dataframe()
    assert {"K", "C", "law"} <= set(df.columns) and len(df) == nc * nl * len(mnames) * 4, df.columns
    print(f"{eng}: dims {dict(ds.sizes)}, {len(params)} case coordinates, counts match h5py")
PY
echo "cube_xarray: ok"

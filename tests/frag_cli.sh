#!/usr/bin/env bash
# frag_cli.sh - isosweep fragility / optimize / report end to end on a synthetic cube written
# by frag_mkcube (the engine's cube writer): /fragility layout and attributes read by h5py,
# fitted values near the generating model, refusal of incomplete cubes, optimize's table,
# CSV and Pareto set (checked for non-domination independently in numpy), usage errors, and
# the report's PNGs (signature, size, dimensions) and index.html; the plot tool's
# hysteresis from `isosweep simulate --history`.
set -euo pipefail
bin=${ISW_BIN:?}
mk=${ISW_FRAG_MKCUBE:?}
src=${ISW_SOURCE_DIR:?}
py=/usr/bin/python3
if ! $py -c 'import h5py, numpy, matplotlib' 2>/dev/null; then
  echo "skip: /usr/bin/python3 lacks h5py, numpy or matplotlib"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$mk" "$tmp/c.h5" --records 40
"$mk" "$tmp/part.h5" --incomplete

# fragility: summary, then the group in the file. The intervals are frag_ci_cli's subject: here
# the fewest replicates their default level allows, so that they are computed, stored and
# replaced (and drawn by the report below) at a fraction of the default's cost.
"$bin" fragility "$tmp/c.h5" --replicates 39 > "$tmp/sum.txt"
grep -q "fits (72 cases x 3 measures x 4 DS, 20 levels, 40 records)" "$tmp/sum.txt" ||
  { cat "$tmp/sum.txt"; fail "summary"; }
grep -q "wrote /fragility" "$tmp/sum.txt" || fail "not written"
# a second run replaces the group (no 'exists' error)
"$bin" fragility "$tmp/c.h5" --replicates 39 > /dev/null
$py - "$tmp/c.h5" <<'EOF'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
g = f["fragility"]
for n in ("theta", "beta", "loglik", "flag"):
    assert g[n].shape == (72, 3, 4), (n, g[n].shape)
assert g["theta"].attrs["units"] == f["levels"].attrs["units"]  # theta is a level
assert list(g["flag"].attrs["flag_masks"]) == [1, 2, 4, 8, 16, 32, 64, 128, 256]
assert g["flag"].attrs["flag_meanings"].split()[0] == "never"
th, be, fl = g["theta"][...], g["beta"][...], g["flag"][...]
# NaN exactly where the flags say "not identifiable"
bad = (fl & (1 | 2 | 16 | 128)) != 0
assert np.all(np.isnan(th[bad])) and np.all(np.isnan(be[bad]))
assert np.all(np.isnan(be[(fl & 4) != 0]))
ok = fl == 0
assert np.all(np.isfinite(th[ok])) and np.all(be[ok] > 0)
# variable-law cases (the last 3) never exceed a residual state
assert np.all(fl[-3:, 2, :] & 1), fl[-3:, 2, :]
# The generating model of frag_mkcube: displacement beta = 0.5 / 1.25 = 0.4; acceleration
# 0.4 / 0.8 = 0.5. Regular in-range fits (40 records) must scatter around those.
for m, want in ((0, 0.5), (1, 0.4)):
    sel = (fl[:, m, :] == 0)
    med = np.median(be[:, m, :][sel])
    assert abs(med / want - 1) < 0.15, (m, med, want)
# the replaced group's datasets were detached from the cube's scales: every reference a scale
# keeps names a live dataset, once, and /fragility's datasets are each listed once
for sc in ("case", "measure", "damage_state"):
    names = [f[r].name for r, _ in f[sc].attrs["REFERENCE_LIST"]]
    assert all(names) and len(names) == len(set(names)), (sc, names)
    frag = sorted(n for n in names if n.startswith("/fragility/"))
    assert frag == sorted("/fragility/" + k for k in g), (sc, frag)
print("fragility group ok")
EOF
"$bin" fragility "$tmp/c.h5" --case 5 --measure disp --no-write > "$tmp/t.txt" 2>/dev/null
[ "$(grep -c displacement "$tmp/t.txt")" = 4 ] || { cat "$tmp/t.txt"; fail "table rows"; }
"$bin" fragility "$tmp/c.h5" --where 'K=100,C=0,h0=0.8' --json --no-write > "$tmp/j.json" 2>/dev/null
$py -c "import json,sys; d=json.load(open('$tmp/j.json')); assert len(d)>=2 and all(x['K']==100 for x in d); assert 'residual' in d[0]" ||
  fail "json"

rc=0; "$bin" fragility "$tmp/part.h5" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "not complete" "$tmp/err" || { cat "$tmp/err"; fail "incomplete cube accepted ($rc)"; }
rc=0; "$bin" fragility "$tmp/c.h5" --measure speed 2> "$tmp/err" || rc=$?
[ "$rc" = 2 ] && grep -q "'speed': not one of acc, disp, resid" "$tmp/err" || fail "bad --measure"

# optimize: ranked table, CSV, Pareto set
"$bin" optimize "$tmp/c.h5" --top 5 --csv "$tmp/all.csv" --pareto "$tmp/par.csv" > "$tmp/o.txt"
grep -q "objective (museum): minimise 1\*P(acc>DS1) + 0.1\*mean(acc); subject to P(disp>DS4)<=0.1, P(resid>DS2)<=0.2" "$tmp/o.txt" ||
  { cat "$tmp/o.txt"; fail "museum header"; }
grep -q "Pareto set of (P(acc>DS1), P(disp>DS4), P(resid>DS2))" "$tmp/o.txt" || fail "pareto header"
$py - "$tmp/all.csv" "$tmp/par.csv" <<'EOF'
import sys, csv, numpy as np
rows = list(csv.DictReader(open(sys.argv[1])))
par = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 72
feas = [r for r in rows if r["feasible"] == "1"]
assert feas and all(r["rank"] for r in feas)
J = [float(r["objective"]) for r in feas]
assert J == sorted(J)
for r in feas:
    assert float(r["P_disp_DS4"]) <= 0.1 + 1e-12 and float(r["P_resid_DS2"]) <= 0.2 + 1e-12
    assert abs(float(r["objective"]) - float(r["P_acc_DS1"]) - 0.1 * float(r["mean_acc"])) < 1e-9
for r in rows:
    if r["feasible"] == "0":
        assert float(r["P_disp_DS4"]) > 0.1 or float(r["P_resid_DS2"]) > 0.2
pts = np.array([[float(r[k]) for k in ("P_acc_DS1", "P_disp_DS4", "P_resid_DS2")] for r in feas])
front = {r["case"] for r in par}
for i, r in enumerate(feas):
    dom = np.any(np.all(pts <= pts[i], axis=1) & np.any(pts < pts[i], axis=1))
    assert (r["case"] in front) == (not dom), r["case"]
print("optimize csv ok: %d feasible, %d Pareto" % (len(feas), len(front)))
EOF
"$bin" optimize "$tmp/c.h5" --preset displacement --fitted --top 3 > "$tmp/o2.txt"
grep -q "probabilities fitted at PGA 0.8 g" "$tmp/o2.txt" || { cat "$tmp/o2.txt"; fail "fitted"; }
grep -q "mean(disp) + 1\*mean(resid); subject to P(acc>DS3)<=0.5" "$tmp/o2.txt" || fail "displacement preset"
"$bin" optimize "$tmp/c.h5" --hazard 0.2:1.0 --weights 'acc>DS1=1,disp=0.5' --constraint 'resid<=5%' \
  --no-preset-constraints --where law=const --top 2 > "$tmp/o3.txt"
grep -q "mean over the 17 levels in 0.2..1 g" "$tmp/o3.txt" || { cat "$tmp/o3.txt"; fail "hazard"; }
grep -q "(69 selected)" "$tmp/o3.txt" || fail "where"
for bad in "--constraint P(resid>DS9)<=0.1|no damage state 'DS9'" \
           "--constraint P(resid>DS1)<=2|not a probability" \
           "--weights acc=heavy|weight 'heavy' is not a number" \
           "--preset office|no preset 'office'" \
           "--hazard 1:0.5|not LO:HI"; do
  opt=${bad%%|*}; rest=${bad#*|}
  rc=0; "$bin" optimize "$tmp/c.h5" ${opt} 2> "$tmp/err" > /dev/null || rc=$?
  [ "$rc" = 2 ] && grep -qF "$rest" "$tmp/err" || { cat "$tmp/err"; fail "usage error for '$opt' ($rc)"; }
done
rc=0; "$bin" optimize "$tmp/part.h5" 2> "$tmp/err" > /dev/null || rc=$?
[ "$rc" = 1 ] || fail "optimize on an incomplete cube"

# report: PNGs and the page
"$bin" report "$tmp/c.h5" "$tmp/rep" > /dev/null
$py - "$tmp/rep" <<'EOF'
import os, sys, struct
d = sys.argv[1]
html = open(os.path.join(d, "index.html")).read()
pngs = ["fragility.png", "bars.png", "pareto-museum.png", "pareto-displacement.png", "forces.png"]
for p in pngs:
    b = open(os.path.join(d, p), "rb").read()
    assert b[:8] == b"\x89PNG\r\n\x1a\n", p
    w, h = struct.unpack(">II", b[16:24])
    assert w >= 500 and h >= 300, (p, w, h)
    assert len(b) > 8000, (p, len(b))
    assert 'src="%s"' % p in html, p
for t in ("Preset: museum", "Preset: displacement", "Pareto set of", "<table>", "fragility fits"):
    assert t in html, t
assert "http://" not in html and "https://" not in html  # offline
print("report ok")
EOF

# the plot tool alone: hysteresis from simulate's history of a decaying sine record
awk 'BEGIN{for(i=0;i<1500;i++){t=i*0.01; printf "%.2f %.6f\n", t, 0.3*sin(3.14159*t)*exp(-t/6)}}' > "$tmp/sine.txt"
"$bin" simulate --record "$tmp/sine.txt" --scale 1 --history "$tmp/h.csv" > /dev/null
$py "$src/tools/isw_plot.py" hysteresis "$tmp/h.csv" --out "$tmp/h.png"
$py -c "b=open('$tmp/h.png','rb').read(); assert b[:4]==b'\x89PNG' and len(b)>8000" || fail "hysteresis png"
rc=0; $py "$src/tools/isw_plot.py" bars "$tmp/c.h5" --K 999 --out "$tmp/x.png" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "no case of law const with K 999" "$tmp/err" || fail "plot tool error"

# report without a usable Python: a clear message, exit 1
rc=0; ISW_PYTHON=/nonexistent/python3 "$bin" report "$tmp/c.h5" "$tmp/rep2" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "cannot import matplotlib" "$tmp/err" || { cat "$tmp/err"; fail "no-python message"; }
echo "frag_cli: ok"

#!/usr/bin/env bash
# frag_ci_cli.sh - confidence intervals of the fits end to end on synthetic cubes written by
# frag_mkcube: `isosweep fragility` stores /fragility/theta_lo, theta_hi, beta_lo, beta_hi with
# their attributes (records bootstrap with peaks, parametric without), the bounds bracket the
# fits, are reproducible and independent of the thread count, are printed in the table and the
# JSON as stored; peaks that contradict the counts are refused; `optimize --rank upper` ranks
# exactly as --rank point when the bounds have zero width, and by the upper bound (computed
# here independently from the stored bounds) otherwise; usage errors.
set -euo pipefail
bin=${ISW_BIN:?}
mk=${ISW_FRAG_MKCUBE:?}
py=/usr/bin/python3
if ! $py -c 'import h5py, numpy' 2>/dev/null; then
  echo "skip: /usr/bin/python3 lacks h5py or numpy"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$mk" "$tmp/p.h5" --peaks
"$mk" "$tmp/n.h5"
cp "$tmp/p.h5" "$tmp/q.h5"
cp "$tmp/p.h5" "$tmp/bad.h5"

"$bin" fragility "$tmp/p.h5" --replicates 39 --threads 2 > "$tmp/sum.txt"
grep -q "90% intervals of theta and beta: records bootstrap, 39 replicates, seed 1" "$tmp/sum.txt" ||
  { cat "$tmp/sum.txt"; fail "records summary"; }
"$bin" fragility "$tmp/q.h5" --replicates 39 --threads 1 > /dev/null
"$bin" fragility "$tmp/n.h5" --replicates 39 --ci-level 0.8 --seed 7 > "$tmp/sumn.txt"
grep -q "80% intervals of theta and beta: parametric bootstrap, 39 replicates, seed 7" "$tmp/sumn.txt" ||
  { cat "$tmp/sumn.txt"; fail "parametric summary"; }

$py - "$tmp/p.h5" "$tmp/q.h5" "$tmp/n.h5" <<'EOF'
import sys, h5py, numpy as np
for path, method, level, seed in ((sys.argv[1], "records", 0.9, 1), (sys.argv[3], "parametric", 0.8, 7)):
    g = h5py.File(path, "r")["fragility"]
    th, be = g["theta"][...], g["beta"][...]
    b = {k: g[k][...] for k in ("theta_lo", "theta_hi", "beta_lo", "beta_hi")}
    for k, d in b.items():
        a = g[k].attrs
        assert d.shape == th.shape, (k, d.shape)
        assert a["method"] == method and abs(a["level"] - level) < 1e-12, (k, dict(a))
        assert a["replicates"] == 39 and a["seed"] == seed, (k, dict(a))
        assert a["units"] == (g["theta"].attrs["units"] if k.startswith("theta") else "1"), (k, a["units"])  # theta's, i.e. /levels'
    ok = np.isfinite(th) & np.isfinite(be)
    assert ok.sum() > 100, ok.sum()
    for k, d in b.items():  # an interval exactly where the fit has theta and beta
        assert np.all(np.isnan(d[~ok])), k
        assert not np.any(np.isnan(d[ok])), k
    assert np.all(b["theta_lo"][ok] <= th[ok]) and np.all(th[ok] <= b["theta_hi"][ok])
    assert np.all(b["beta_lo"][ok] <= be[ok]) and np.all(be[ok] <= b["beta_hi"][ok])
    fin = ok & np.isfinite(b["theta_hi"])
    w = np.log(b["theta_hi"][fin] / b["theta_lo"][fin])
    assert np.all(w > 0), "zero-width intervals"
    print("%s: %d intervals, median width of ln theta %.3f" % (method, ok.sum(), np.median(w)))
p, q = h5py.File(sys.argv[1], "r")["fragility"], h5py.File(sys.argv[2], "r")["fragility"]
for k in ("theta_lo", "theta_hi", "beta_lo", "beta_hi"):
    assert p[k][...].tobytes() == q[k][...].tobytes(), "threads changed " + k
print("bounds ok; 1 and 2 threads bit-identical")
EOF

# printing: the table and the JSON show the stored bounds (same seed, same replicates)
"$bin" fragility "$tmp/p.h5" --case 3 --replicates 39 > "$tmp/t.txt" 2>/dev/null
"$bin" fragility "$tmp/p.h5" --case 3 --replicates 39 --json > "$tmp/j.json" 2>/dev/null
"$bin" fragility "$tmp/p.h5" --case 3 --no-ci > "$tmp/t0.txt" 2>/dev/null
$py - "$tmp/p.h5" "$tmp/t.txt" "$tmp/j.json" "$tmp/t0.txt" <<'EOF'
import sys, json, math, h5py
g = h5py.File(sys.argv[1], "r")["fragility"]
ms = ["acceleration", "displacement", "residual"]
rows = [l.split() for l in open(sys.argv[2]) if l.split()[0] == "3"]
assert len(rows) == 12, rows
def num(s): return float("nan") if s == "nan" else float(s)
for r in rows:
    m, k = ms.index(r[1]), int(r[2][2]) - 1
    tlo, thi = map(num, r[6].split(".."))
    blo, bhi = map(num, r[7].split(".."))
    for v, key in ((tlo, "theta_lo"), (thi, "theta_hi"), (blo, "beta_lo"), (bhi, "beta_hi")):
        s = g[key][3, m, k]  # printed with 4 (theta) and 3 (beta) significant digits
        shown = float(("%.4g" if key.startswith("theta") else "%.3g") % s)
        assert (math.isnan(v) and math.isnan(s)) or v == shown, (key, v, s)
j = json.load(open(sys.argv[3]))[0]
for m, name in enumerate(ms):
    for k, f in enumerate(j[name]):
        for key in ("theta_lo", "theta_hi", "beta_lo", "beta_hi"):
            v, s = f[key + ("_g" if key.startswith("theta") else "")], g[key][3, m, k]
            if v is None: assert math.isnan(s), (key, s)
            elif v == "inf": assert math.isinf(s), (key, s)
            else: assert abs(v - s) <= 1e-5 * abs(s), (key, v, s)
t0 = [l.split() for l in open(sys.argv[4]) if l.split()[0] == "3"]
assert all(r[6] == "-" and r[7] == "-" for r in t0), t0
print("table and JSON bounds match the cube")
EOF

# peaks that do not give the counts: refused, naming the case
$py - "$tmp/bad.h5" <<'EOF'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f["peaks"][5, 0, :, 1] = 1e3  # record 0 of case 5 now exceeds every displacement DS
EOF
rc=0; "$bin" fragility "$tmp/bad.h5" --replicates 39 2> "$tmp/err" || rc=$?
[ "$rc" -ne 0 ] && grep -q "case 5: the kept peaks do not reproduce the counts" "$tmp/err" ||
  { cat "$tmp/err"; fail "tampered peaks (rc $rc)"; }
rc=0; "$bin" fragility "$tmp/p.h5" --replicates 10 --no-write 2> "$tmp/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "too few" "$tmp/err" || { cat "$tmp/err"; fail "too few replicates"; }
rc=0; "$bin" fragility "$tmp/p.h5" --ci-level 90 --no-write 2> "$tmp/err" || rc=$?
[ "$rc" -eq 2 ] || fail "--ci-level 90 accepted"

# optimize --rank upper: the term of a series fitted regularly in every case
term=$($py - "$tmp/p.h5" <<'EOF'
import sys, h5py, numpy as np
g = h5py.File(sys.argv[1], "r")["fragility"]
ok = np.isfinite(g["theta"][...]) & np.isfinite(g["beta"][...])
for m, k in zip(*np.nonzero(ok.all(axis=0))):
    print("%s>DS%d" % (["acc", "disp", "resid"][m], k + 1)); break
EOF
)
[ -n "$term" ] || fail "no series fitted in every case"
cp "$tmp/p.h5" "$tmp/z.h5"
$py - "$tmp/z.h5" <<'EOF'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:  # zero-width bounds: the point fits themselves
    g = f["fragility"]
    for k, src in (("theta_lo", "theta"), ("theta_hi", "theta"), ("beta_lo", "beta"), ("beta_hi", "beta")):
        g[k][...] = g[src][...]
EOF
"$bin" optimize "$tmp/z.h5" --fitted --weights "$term=1" --csv "$tmp/zp.csv" > /dev/null
"$bin" optimize "$tmp/z.h5" --fitted --weights "$term=1" --rank upper --csv "$tmp/zu.csv" > "$tmp/zu.txt"
grep -q "ranked on upper 90% confidence bounds" "$tmp/zu.txt" || { cat "$tmp/zu.txt"; fail "upper header"; }
"$bin" optimize "$tmp/p.h5" --fitted --weights "$term=1" --rank upper --csv "$tmp/u.csv" --json > "$tmp/u.json"
"$bin" optimize "$tmp/p.h5" --fitted --weights "$term=1" --rank point --csv "$tmp/pp.csv" > "$tmp/pp.txt"
grep -q "ranked on the point values" "$tmp/pp.txt" || { cat "$tmp/pp.txt"; fail "point header"; }
$py - "$tmp/p.h5" "$term" "$tmp/zp.csv" "$tmp/zu.csv" "$tmp/u.csv" "$tmp/pp.csv" "$tmp/u.json" <<'EOF'
import sys, csv, json, math, h5py, numpy as np
path, term = sys.argv[1], sys.argv[2]
rd = lambda p: list(csv.DictReader(open(p)))
zp, zu, u, pp = (rd(p) for p in sys.argv[3:7])
meas, ds = term.split(">")
col = "P_%s_%s" % (meas, ds)
key = lambda rows: [(r["rank"], r["case"]) for r in rows]
assert key(zp) == key(zu), "zero-width bounds changed the ranking"
for a, b in zip(zp, zu):
    assert abs(float(a[col]) - float(b[col])) <= 1e-12, (a[col], b[col])
g = h5py.File(path, "r")["fragility"]
m, k = ["acc", "disp", "resid"].index(meas), int(ds[2]) - 1
tlo, blo, bhi = g["theta_lo"][:, m, k], g["beta_lo"][:, m, k], g["beta_hi"][:, m, k]
def upper(c, x=0.8):  # the largest Phi(ln(x/theta)/beta) over the box
    z = math.log(x / tlo[c]); b = blo[c] if z >= 0 else bhi[c]
    if math.isinf(b): return 0.5
    if b == 0: return 1.0 if z > 0 else 0.0
    return 0.5 * math.erfc(-z / b / math.sqrt(2))
want = sorted(range(len(tlo)), key=lambda c: (upper(c), c))
got = [int(r["case"]) for r in sorted(u, key=lambda r: int(r["rank"]))]
assert got == want, (got[:5], want[:5])
for r in u:
    assert abs(float(r[col]) - upper(int(r["case"]))) <= 1e-9, (r["case"], r[col])
for a in pp:
    b = next(r for r in u if r["case"] == a["case"])
    assert float(b[col]) >= float(a[col]) - 1e-12, (a["case"], a[col], b[col])
pt = [int(r["case"]) for r in sorted(pp, key=lambda r: int(r["rank"]))]
j = json.load(open(sys.argv[7]))
assert j["probabilities"]["rank"] == "upper" and j["probabilities"]["upper_level"] == 0.9
print("optimize --rank upper ok on %s: order %s the point order's" % (term, "differs from" if got != pt else "equals"))
EOF
rc=0; "$bin" optimize "$tmp/p.h5" --rank best 2> "$tmp/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "not point or upper" "$tmp/err" || fail "--rank best"
"$bin" fragility "$tmp/z.h5" --no-ci > /dev/null
rc=0; "$bin" optimize "$tmp/z.h5" --fitted --rank upper 2> "$tmp/err" || rc=$?
[ "$rc" -ne 0 ] && grep -q "no confidence bounds" "$tmp/err" || { cat "$tmp/err"; fail "upper without bounds"; }
echo "frag_ci_cli: all checks passed"

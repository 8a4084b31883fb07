#!/usr/bin/env bash
# run_sa.sh - `isosweep run` with [scaling] method = sa: the levels are each record's Sa(T1).
# The records, scaled as the sweep scales them (the cube's /records/scale x level), have
# Sa(T1) equal to the level to 1e-6, computed afresh by `isosweep records spectrum` from the
# scaled samples; `records scale --method sa` gives the same factors; the cube's /levels says
# which intensity measure it holds, and show says it; factor limits refuse (naming the record,
# the factor and the limit) or drop records; bad keys give file:line messages; `forces
# --secant` (a design's T1) agrees with the force curve.
set -euo pipefail
bin=${ISW_BIN:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no h5py/numpy"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
die() { echo "FAIL: $*" >&2; exit 1; }

# Three records of different shapes (two columns: t in s, acc in g).
mkdir "$tmp/rec"
$py - "$tmp/rec" <<'PY'
import sys, numpy as np
d = sys.argv[1]
rng = np.random.default_rng(5)
dt, n = 0.01, 2000
t = np.arange(n) * dt
env = (t / 3) ** 2 * np.exp(-t / 3 + 2) / 4
for k in range(3):
    a = np.zeros(n)
    for f in rng.uniform(0.2, 8, 40):
        a += np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)) / (1 + f) * (k + 1)
    a *= env * 0.05 / max(1e-9, np.abs(a * env).max()) * (1 + k)
    np.savetxt(f"{d}/r{k}.txt", np.c_[t, a], fmt="%.17g")
PY

job() { # NAME SCALING_LINES LEVELS_LINE
  cat > "$tmp/$1.job" <<JOB
[job]
name = $1
[grid g]
C = 50
K = 200
h1h0 = 1.0/0.8
mu0 = 0.05
r = 0.01
[records]
source = files
path = rec
[scaling]
$2
[levels]
$3
JOB
}

# 1. Sa(T1) levels: each scaled record's Sa(T1) is the level.
job sa $'method = sa\nt1 = 1.5' 'sa = 0.1, 0.35, 1.2'
"$bin" run "$tmp/sa.job" -o "$tmp/sa.h5" --quiet --threads 1 || die "sa run failed"
$py - "$tmp" "$bin" <<'PY'
import sys, json, subprocess, h5py, numpy as np
d, b = sys.argv[1:]
f = h5py.File(f"{d}/sa.h5", "r")
lv = f["levels"]
assert lv.attrs["intensity_measure"] in ("sa", b"sa"), dict(lv.attrs)
assert abs(lv.attrs["period_s"] - 1.5) < 1e-15 and abs(lv.attrs["damping"] - 0.05) < 1e-15
units = lv.attrs["units"]
units = units.decode() if isinstance(units, bytes) else units
assert units.endswith(" m/s^2") and abs(float(units.split()[0]) - f["cases"].attrs["g_mps2"]) < 1e-9, units  # UDUNITS: the job's g
assert "Sa(T1), T1 = 1.5 s" in (lambda x: x.decode() if isinstance(x, bytes) else x)(lv.attrs["long_name"]), dict(lv.attrs)
names = [x.decode() if isinstance(x, bytes) else x for x in f["records/name"][:]]
scale = f["records/scale"][:]
worst = 0.0
for i, nm in enumerate(names):
    rec = np.loadtxt(f"{d}/rec/{nm}.txt")
    for p in lv[:]:
        out = f"{d}/scaled.txt"
        np.savetxt(out, np.c_[rec[:, 0], rec[:, 1] * (scale[i] * p)], fmt="%.17g")
        js = json.loads(subprocess.run([b, "records", "spectrum", "--record", out, "--periods",
                                        "1.5", "--json"], check=True, capture_output=True,
                                       text=True).stdout)
        sa = js["psa_g"][0]
        worst = max(worst, abs(sa / p - 1))
        assert abs(sa / p - 1) < 1e-6, (nm, p, sa)
print(f"Sa(1.5 s) of {len(names)} scaled records x {len(lv)} levels: worst |Sa/level - 1| = {worst:.2e}")
PY

# `records scale --method sa` gives the run's factors (9 digits).
"$bin" records scale --records "$tmp/rec" --method sa --t1 1.5 --json > "$tmp/scale.json" ||
  die "records scale --method sa"
$py - "$tmp" <<'PY'
import sys, json, h5py
d = sys.argv[1]
js = json.load(open(f"{d}/scale.json"))
assert js["method"] == "sa", js["method"]
f = h5py.File(f"{d}/sa.h5", "r")
cube = dict(zip([n.decode() for n in f["records/name"][:]], f["records/scale"][:]))
for r in js["records"]:
    assert abs(r["factor"] / cube[r["name"]] - 1) < 1e-8, (r, cube)
PY

# The same records fitted to the spectrum keep the target PGA as their measure.
job pg 'method = logls' 'pga = 0.1, 0.35'
"$bin" run "$tmp/pg.job" -o "$tmp/pg.h5" --quiet --threads 1 || die "logls run failed"
$py -c "
import h5py, sys; a = h5py.File('$tmp/pg.h5')['levels'].attrs
assert a['intensity_measure'] in ('target_pga', b'target_pga') and 'period_s' not in a, dict(a)"

# show names the measure of the levels.
"$bin" show "$tmp/sa.h5" --case 0 --curves --pga 1.2 > "$tmp/show.txt" || die "show"
grep -q '^  Sa(T1) 1.2 g, 3 records' "$tmp/show.txt" && grep -q '^  Sa(T1) (g) ' "$tmp/show.txt" ||
  die "show of an Sa(T1) cube: $(head -20 "$tmp/show.txt")"
"$bin" show "$tmp/pg.h5" --case 0 --curves --pga 0.35 > "$tmp/show2.txt" || die "show pg"
grep -q '^  PGA 0.35 g, 3 records' "$tmp/show2.txt" && grep -q '^  PGA (g) ' "$tmp/show2.txt" ||
  die "show of a PGA cube: $(head -20 "$tmp/show2.txt")"
# optimize says where its probabilities are in the cube's own measure (its exit status says
# whether a case is feasible, which these one-case cubes need not be)
"$bin" optimize "$tmp/sa.h5" --pga 1.2 > "$tmp/opt.txt" 2>&1 || true
grep -q 'empirical at Sa(T1) 1.2 g' "$tmp/opt.txt" || die "optimize of an Sa(T1) cube: $(head -5 "$tmp/opt.txt")"
"$bin" optimize "$tmp/pg.h5" --pga 0.35 > "$tmp/opt2.txt" 2>&1 || true
grep -q 'empirical at PGA 0.35 g' "$tmp/opt2.txt" || die "optimize of a PGA cube: $(head -5 "$tmp/opt2.txt")"

# 2. Factor limits. The factors at level 1 g from the first run.
read -r fmin fmax <<<"$($py -c "
import h5py; s = h5py.File('$tmp/sa.h5')['records/scale'][:]; print(s.min(), s.max())")"
mid=$($py -c "print($fmin + $fmax)") # at level 2 g: between the smallest and largest factor
job refuse "method = sa"$'\n'"t1 = 1.5"$'\n'"max_factor = $mid" 'sa = 1.5, 2'
if "$bin" run "$tmp/refuse.job" -o "$tmp/refuse.h5" --quiet --threads 1 2> "$tmp/refuse.err"; then
  die "a record above max_factor was not refused"
fi
grep -q "record r[0-9] is refused: factor [0-9.e+]* at level 2 g is above max_factor" \
  "$tmp/refuse.err" || die "refusal message: $(cat "$tmp/refuse.err")"
[ ! -e "$tmp/refuse.h5" ] || die "a refused run wrote a cube"
job drop "method = sa"$'\n'"t1 = 1.5"$'\n'"max_factor = $mid"$'\n'"outside = drop" 'sa = 1.5, 2'
"$bin" run "$tmp/drop.job" -o "$tmp/drop.h5" --quiet --threads 1 2> "$tmp/drop.err" ||
  die "drop run failed: $(cat "$tmp/drop.err")"
grep -q "drop.job: \[scaling\] record r[0-9] dropped: factor" "$tmp/drop.err" ||
  die "drop message: $(cat "$tmp/drop.err")"
$py - "$tmp" "$mid" <<'PY'
import sys, h5py
d, mid = sys.argv[1], float(sys.argv[2])
a, b = h5py.File(f"{d}/sa.h5"), h5py.File(f"{d}/drop.h5")
full = dict(zip(a["records/name"][:], a["records/scale"][:]))
kept = dict(zip(b["records/name"][:], b["records/scale"][:]))
assert 1 <= len(kept) < len(full), (kept, full)
for n, s in full.items():
    assert (n in kept) == (s * 2 <= mid), (n, s, mid)
    if n in kept: assert kept[n] == s
assert b["counts"].attrs["nrecords"] == len(kept)
print(f"max_factor {mid:.4g} at level 2 g: kept {len(kept)} of {len(full)} records")
PY

# 3. Bad keys: file:line.
job bad1 $'method = sa\nt1 = 1.5' 'pga = 0.1'
"$bin" check --no-estimate "$tmp/bad1.job" 2> "$tmp/e1" && die "pga levels with method = sa"
grep -q "bad1.job:16: \[levels\] key 'pga': only valid without \[scaling\] method = sa" "$tmp/e1" ||
  die "bad1: $(cat "$tmp/e1")"
job bad2 $'method = sa\nt1 = 1.5\noutside = drop' 'sa = 0.1'
"$bin" check --no-estimate "$tmp/bad2.job" 2> "$tmp/e2" && die "outside without limits"
grep -q "bad2.job:15: \[scaling\] key 'outside'" "$tmp/e2" || die "bad2: $(cat "$tmp/e2")"
job bad3 $'method = sa\nt1 = 1.5\nmin_factor = 1\nmax_factor = 3' 'sa = 0.1, 0.5'
"$bin" check --no-estimate "$tmp/bad3.job" 2> "$tmp/e3" && die "limits narrower than the levels"
grep -q "bad3.job:16: \[scaling\] key 'max_factor': no record can keep" "$tmp/e3" ||
  die "bad3: $(cat "$tmp/e3")"
# 4. The secant period that T1 is usually set to: `forces --secant D` against the force curve.
"$bin" forces --K 200 --mu0 0.05 --C 50 --secant 0.25 > "$tmp/sec.csv" || die "forces --secant"
"$bin" forces --K 200 --mu0 0.05 --C 50 --xmax 0.25 --n 3 > "$tmp/f.csv" 2> /dev/null
$py - "$tmp" <<'PY'
import sys, csv, math
d = sys.argv[1]
sec = next(csv.DictReader(open(f"{d}/sec.csv")))
row = list(csv.DictReader(open(f"{d}/f.csv")))[-1]  # x = +0.25 m
assert float(row["x_m"]) == 0.25
f = abs(float(row["fsh_kn"])) + float(row["ff_kn"])
t = 2 * math.pi * math.sqrt(300 / (f / 0.25))
assert abs(float(sec["f_kn"]) / f - 1) < 1e-8 and abs(float(sec["tsec_s"]) / t - 1) < 1e-8, (sec, f, t)
assert 1.0 < t < 6.0, t  # a friction isolator's period
print(f"secant at 0.25 m: {f:.4g} kN, T = {t:.4g} s")
PY
echo "ok"

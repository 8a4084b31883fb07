#!/usr/bin/env bash
# frag_outputs.sh - what report, optimize and fragility apply, print and write, on synthetic
# cubes from frag_mkcube: the report on a cube holding both friction laws (Section 7 design:
# the forces CSV of a variable-law case checked against eqs. 2, 3 and 8-9 recomputed here);
# the report from a binary outside the source tree (the plotting tool found through the
# build's configuration); optimize's applied objective and constraints in text and JSON
# (no hidden preset constraints) and the distinct exit status 3 when no case is feasible, in
# optimize and as "closest to feasible" (never "best") in the report; fragility's printing
# leaves the cube byte-identical; fitted medians out of DS order carry the crossing flag.
set -euo pipefail
bin=${ISW_BIN:?}
mk=${ISW_FRAG_MKCUBE:?}
py=/usr/bin/python3
if ! $py -c 'import h5py, numpy, matplotlib' 2>/dev/null; then
  echo "skip: /usr/bin/python3 lacks h5py, numpy or matplotlib"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# --- report on a cube with both laws: rc 0, index.html with the forces plot ---------------
"$mk" "$tmp/s7.h5" --section7 --records 20
rc=0; "$bin" report "$tmp/s7.h5" "$tmp/rep7" > "$tmp/out" 2> "$tmp/err" || rc=$?
[ "$rc" = 0 ] || { cat "$tmp/err"; fail "report on a cube with both laws: rc $rc"; }
$py - "$tmp/s7.h5" "$tmp/rep7" <<'EOF'
import os, re, sys, csv, h5py, numpy as np
cube, d = sys.argv[1], sys.argv[2]
html = open(os.path.join(d, "index.html")).read()
assert 'src="forces.png"' in html, "no forces plot on the page"
b = open(os.path.join(d, "forces.png"), "rb").read()
assert b[:8] == b"\x89PNG\r\n\x1a\n" and len(b) > 8000
f = h5py.File(cube, "r")
cs = {k: f["cases"][k][...] for k in ("mass", "K", "C", "h1", "h0", "mu0", "r", "vd", "law")}
plots = open(os.path.join(d, "plots.txt")).read()
drawn = [(p, int(c)) for p, c in re.findall(r"forces-(\w+)\.csv:\w+ [^(]*\(case (\d+)\)", plots)]
assert drawn, plots
nvar = 0
for preset, c in drawn:
    rows = list(csv.DictReader(open(os.path.join(d, "forces-%s.csv" % preset))))
    x = np.array([float(r["x_m"]) for r in rows])
    mu = np.array([float(r["mu"]) for r in rows])
    K, h1, h0, m, g = cs["K"][c], cs["h1"][c], cs["h0"][c], cs["mass"][c], 9.81
    L = np.sqrt(h1 * h1 + x * x)
    fsh = K * (L - h0) * np.abs(x) / L
    n = m * g + K * (L - h0) * h1 / L
    if cs["law"][c] == 1:  # variable law: mu = F_sh/N - Vd |x| (mu0 cancels), >= 0
        nvar += 1
        want = np.maximum(fsh / n - cs["vd"][c] * np.abs(x), 0.0)
    else:
        want = cs["mu0"][c] + cs["r"][c] * np.abs(x)
    assert np.allclose(mu, want, rtol=1e-6, atol=1e-9), (preset, c, np.max(np.abs(mu - want)))
assert nvar >= 1, ("no variable-law case drawn: the test does not exercise the fix", drawn)
print("report on both laws ok: forces of", drawn)
EOF

# --- report from a binary outside the source tree ------------------------------------------
mkdir -p "$tmp/elsewhere/bin"
cp "$bin" "$tmp/elsewhere/bin/isosweep"
rc=0; "$tmp/elsewhere/bin/isosweep" report "$tmp/s7.h5" "$tmp/rep8" > /dev/null 2> "$tmp/err" || rc=$?
[ "$rc" = 0 ] && [ -s "$tmp/rep8/index.html" ] ||
  { cat "$tmp/err"; fail "report from a binary outside the source tree: rc $rc"; }
rc=0; ISW_PLOT_TOOL=$tmp/none.py "$bin" report "$tmp/s7.h5" "$tmp/rep9" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -qF "$tmp/none.py" "$tmp/err" || { cat "$tmp/err"; fail "missing tool message"; }

# --- optimize: what is applied is what is shown; no hidden preset constraints --------------
"$mk" "$tmp/c.h5" --records 40
"$bin" optimize "$tmp/c.h5" --weights acc=1,disp=0.5 --json > "$tmp/o1.json"
"$bin" optimize "$tmp/c.h5" --weights acc=1,disp=0.5 --constraint 'P(resid>DS1)<=0.6' \
  --json --csv "$tmp/o2.csv" > "$tmp/o2.json"
"$bin" optimize "$tmp/c.h5" --weights acc=1,disp=0.5 --constraint 'P(resid>DS1)<=0.6' > "$tmp/o2.txt"
grep -q "objective (custom): minimise 1\*mean(acc) + 0.5\*mean(disp); subject to P(resid>DS1)<=0.6$" "$tmp/o2.txt" ||
  { cat "$tmp/o2.txt"; fail "custom header"; }
"$bin" optimize "$tmp/c.h5" --weights acc=1 > "$tmp/o1.txt"
grep -q "objective (custom): minimise 1\*mean(acc); no constraints$" "$tmp/o1.txt" ||
  { cat "$tmp/o1.txt"; fail "unconstrained header"; }
"$bin" optimize "$tmp/c.h5" --preset museum --constraint 'P(resid>DS1)<=0.6' --json > "$tmp/o3.json"
$py - "$tmp/o1.json" "$tmp/o2.json" "$tmp/o2.csv" "$tmp/o3.json" <<'EOF'
import sys, json, csv
o1, o2, o3 = (json.load(open(sys.argv[i])) for i in (1, 2, 4))
assert o1["objective"]["preset"] is None and o1["constraints"] == [], o1["constraints"]
assert [(t["term"], t["weight"]) for t in o1["objective"]["terms"]] == [("mean(acc)", 1), ("mean(disp)", 0.5)]
assert [c["text"] for c in o2["constraints"]] == ["P(resid>DS1)<=0.6"], o2["constraints"]
c = o2["constraints"][0]
assert (c["term"], c["op"], c["bound"]) == ("P(resid>DS1)", "<=", 0.6)
assert [c["text"] for c in o3["constraints"]] == ["P(disp>DS4)<=0.1", "P(resid>DS2)<=0.2", "P(resid>DS1)<=0.6"]
assert o3["objective"]["preset"] == "museum"
# the ranking obeys exactly the constraint set shown
rows = list(csv.DictReader(open(sys.argv[3])))
feas = {int(r["case"]) for r in rows if r["feasible"] == "1"}
assert feas == {int(r["case"]) for r in rows if float(r["P_resid_DS1"]) <= 0.6}
assert o2["feasible"] == len(feas) and len(o2["ranked"]) == min(10, len(feas))
for r in o2["ranked"]:
    assert r["case"] in feas and abs(r["objective"] - r["mean(acc)"] - 0.5 * r["mean(disp)"]) < 1e-9
assert o2["best"] == o2["ranked"][0]["case"]
print("optimize applied set ok:", len(feas), "feasible")
EOF

# --- no feasible case: exit 3, said as such ------------------------------------------------
rc=0; "$bin" optimize "$tmp/c.h5" --constraint 'P(acc>DS1)<0' > "$tmp/o4.txt" 2> "$tmp/err" || rc=$?
[ "$rc" = 3 ] || { cat "$tmp/o4.txt" "$tmp/err"; fail "0 feasible: rc $rc, not 3"; }
grep -q "no feasible case" "$tmp/o4.txt" && grep -q "closest to feasible" "$tmp/o4.txt" ||
  { cat "$tmp/o4.txt"; fail "0 feasible text"; }
rc=0; "$bin" optimize "$tmp/c.h5" --constraint 'P(acc>DS1)<0' --json > "$tmp/o4.json" || rc=$?
[ "$rc" = 3 ] || fail "0 feasible --json: rc $rc"
$py -c "
import json; d = json.load(open('$tmp/o4.json'))
assert d['feasible'] == 0 and d['best'] is None and d['ranked'] == [] and len(d['closest']) > 0, d
" || fail "0 feasible JSON"
# the report at a PGA where the museum preset has no feasible case
"$bin" report "$tmp/s7.h5" "$tmp/rep10" --pga 1.0 > /dev/null
$py - "$tmp/rep10" <<'EOF'
import os, sys, csv
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "museum.csv"))))
assert not any(r["feasible"] == "1" for r in rows), "test premise: museum must be infeasible at 1.0 g"
plots = open(os.path.join(d, "plots.txt")).read()
html = open(os.path.join(d, "index.html")).read()
assert "museum best" not in plots and "museum closest to feasible" in plots, plots
assert "no feasible case" in html, "page does not say so"
print("report with an infeasible preset ok")
EOF

# --- fragility: printing never writes the cube ---------------------------------------------
# With intervals (their values are frag_ci_cli's subject), at the fewest replicates allowed.
"$bin" fragility "$tmp/c.h5" --replicates 39 > /dev/null # the documented write
sum0=$(sha256sum < "$tmp/c.h5"); t0=$(stat -c %Y.%y "$tmp/c.h5")
sleep 1.1
"$bin" fragility "$tmp/c.h5" --case 0 --table --replicates 39 > /dev/null 2>&1
"$bin" fragility "$tmp/c.h5" --table --replicates 39 > /dev/null 2>&1
"$bin" fragility "$tmp/c.h5" --where K=100 --json --replicates 39 > /dev/null 2>&1
[ "$(sha256sum < "$tmp/c.h5")" = "$sum0" ] && [ "$(stat -c %Y.%y "$tmp/c.h5")" = "$t0" ] ||
  fail "fragility --table/--json/--where wrote the cube"
"$bin" fragility "$tmp/c.h5" --case 0 --table --write --replicates 39 > /dev/null 2> "$tmp/err"
grep -q "wrote /fragility" "$tmp/err" && [ "$(stat -c %Y.%y "$tmp/c.h5")" != "$t0" ] ||
  { cat "$tmp/err"; fail "--table --write did not write"; }

# --- crossing fitted medians are flagged ---------------------------------------------------
"$mk" "$tmp/x.h5" --crossing --records 40
"$bin" fragility "$tmp/x.h5" --no-ci > "$tmp/sum.txt" # the flags only
grep -q "crossing [0-9]" "$tmp/sum.txt" || { cat "$tmp/sum.txt"; fail "no crossing in the summary"; }
$py - "$tmp/x.h5" <<'EOF'
import sys, h5py, numpy as np
g = h5py.File(sys.argv[1], "r")["fragility"]
fl, th = g["flag"][...], g["theta"][...]
masks = list(g["flag"].attrs["flag_masks"])
keys = g["flag"].attrs["flag_meanings"].split()
X = masks[keys.index("crossing")]
# independently: a fit is out of order when a lower DS has a larger or a higher DS a
# smaller finite median of the same case and measure
want = np.zeros(fl.shape, bool)
for c in range(fl.shape[0]):
    for m in range(fl.shape[1]):
        t = th[c, m]
        for j in range(4):
            if not np.isfinite(t[j]):
                continue
            lo = [t[i] > t[j] for i in range(j) if np.isfinite(t[i])]
            hi = [t[k] < t[j] for k in range(j + 1, 4) if np.isfinite(t[k])]
            want[c, m, j] = any(lo) or any(hi)
got = (fl & X) != 0
assert np.array_equal(got, want), (np.argwhere(got != want)[:5])
assert got[0, 1, 3] and th[0, 1, 3] < th[0, 1, 2], (fl[0, 1], th[0, 1])
print("crossing flag ok: %d fits flagged" % got.sum())
EOF
"$bin" fragility "$tmp/x.h5" --case 0 --measure disp > "$tmp/t.txt" 2> /dev/null
grep -E "^ +0 displacement +DS4 .*crossing" "$tmp/t.txt" > /dev/null || { cat "$tmp/t.txt"; fail "table flag"; }
"$bin" show "$tmp/x.h5" --case 0 > "$tmp/show.txt"
grep -q "crossing" "$tmp/show.txt" || { cat "$tmp/show.txt"; fail "show does not print the crossing"; }
echo "frag_outputs: ok"

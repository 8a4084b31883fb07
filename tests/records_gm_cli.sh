#!/bin/bash
# records spectrum / scale / synth end to end: the matched 20-record suite meets its bands, the
# default (boore03) suite is byte-identical across runs and thread counts and names its model,
# the same seed gives the same samples, the JSON is what scripts rely on, errors exit right.
set -u
: "${ISW_BIN:?}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; fail=1; }
PY=/usr/bin/python3

# the matched suite (20 records, seed 1) and its summary
"$ISW_BIN" records synth --model matched --count 20 --seed 1 -o "$T/a.h5" 2> "$T/synth.err" || die "synth failed: $(cat "$T/synth.err")"
cat "$T/synth.err"
$PY - "$T/synth.err" <<'PYEOF' || fail=1
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r"0\.1-6 s: worst record ([\d.]+) %, suite mean max ([\d.]+) %", t)
if not m: sys.exit("FAIL: no band summary")
w, mm = float(m.group(1)), float(m.group(2))
if w > 10 or mm > 5: sys.exit("FAIL: bands not met: %g %% / %g %%" % (w, mm))
PYEOF
# same seed: same samples (HDF5 object timestamps differ, so compare the data)
"$ISW_BIN" records synth --model matched --count 4 --seed 1 -o "$T/b1.h5" 2>/dev/null || die "synth b1"
"$ISW_BIN" records synth --model matched --count 4 --seed 1 -o "$T/b.h5" 2>/dev/null || die "synth b"
for r in synth-01 synth-02 synth-03 synth-04; do
  h5diff -d 0 "$T/b1.h5" "$T/b.h5" "/records/$r" "/records/$r" >/dev/null || die "$r differs between runs"
done
# the default model (boore03): two runs and one and two threads give the same samples, and the
# library names the model, its parameters and each record's scenario
OMP_NUM_THREADS=1 "$ISW_BIN" records synth --count 20 --seed 1 -o "$T/d1.h5" 2>"$T/d.err" || die "boore03 synth: $(cat "$T/d.err")"
OMP_NUM_THREADS=2 "$ISW_BIN" records synth --count 20 --seed 1 -o "$T/d2.h5" 2>/dev/null || die "boore03 synth 2"
"$ISW_BIN" records synth --count 20 --seed 1 -o "$T/d3.h5" 2>/dev/null || die "boore03 synth 3"
grep -q "model boore03, seed 1" "$T/d.err" || die "no model in the summary: $(cat "$T/d.err")"
for f in d1 d2 d3; do "$ISW_BIN" records info --json "$T/$f.h5" > "$T/$f.json" || die "info $f"; done
$PY - "$T/d1.json" "$T/d2.json" "$T/d3.json" <<'PYEOF' || fail=1
import json, sys
d = [json.load(open(p)) for p in sys.argv[1:]]
h = [[r["hash"] for r in x["records"]] for x in d]
if len(h[0]) != 20 or h[0] != h[1] or h[0] != h[2]: sys.exit("FAIL: boore03 suites differ")
# the default suite's samples, pinned: every default-suite number (the quick start, the paper
# reproduction) depends on them, so a change to the generator must be deliberate (a new model name)
if (h[0][0], h[0][19]) != ("16c46ae28cb6e2bb", "74f9872d80418cc8"):
    sys.exit("FAIL: boore03 seed 1 changed: synth-01 %s, synth-20 %s" % (h[0][0], h[0][19]))
s = d[0]["suite"]
for k in ("pgv_pga_mps_per_g", "pgd_pga_m_per_g", "d5_95_s", "sd_15_s_over_sd_1_s", "sd_6_s_m"):
    v = s[k]
    if not (v["p16"] <= v["median"] <= v["p84"]): sys.exit("FAIL: suite %s %r" % (k, v))
if not 0 < s["misfit_log"] < 1: sys.exit("FAIL: misfit %r" % s["misfit_log"])
PYEOF
h5dump -a /model "$T/d1.h5" | grep -q boore03 || die "no model attribute"
h5dump -a /records/synth-12/source "$T/d1.h5" | grep -q '"synth:model=boore03,seed=1,count=20:11"' || die "record source"
h5dump -a /model_description "$T/d1.h5" | grep -q "synth-20 M" || die "no scenarios in the library"
"$ISW_BIN" records synth --model bogus -o "$T/x.h5" 2>/dev/null; [ $? -eq 2 ] || die "--model bogus not a usage error"
"$ISW_BIN" records synth --npts 8192 -o "$T/x.h5" 2>/dev/null; [ $? -eq 2 ] || die "--npts without matched not a usage error"
"$ISW_BIN" records synth --model matched --count 1 --seed 2 -o "$T/c.h5" 2>/dev/null || die "synth c"
h5diff -q "$T/a.h5" "$T/c.h5" /records/synth-01 /records/synth-01 >/dev/null && die "seed 2 equals seed 1"
# existing output refused (exit 1), --force overwrites
"$ISW_BIN" records synth --count 1 -o "$T/c.h5" 2>"$T/e" ; [ $? -eq 1 ] || die "overwrite not refused"
grep -q "exists" "$T/e" || die "no 'exists' message"
"$ISW_BIN" records synth --count 1 --seed 2 --force -o "$T/c.h5" 2>/dev/null || die "--force"
# usage errors exit 2
"$ISW_BIN" records synth --count 0 -o "$T/x.h5" 2>/dev/null; [ $? -eq 2 ] || die "--count 0 not a usage error"
"$ISW_BIN" records synth --model matched --site VI -o "$T/x.h5" 2>/dev/null; [ $? -eq 2 ] || die "--site VI not a usage error"
"$ISW_BIN" records spectrum 2>/dev/null; [ $? -eq 2 ] || die "spectrum without record not 2"
"$ISW_BIN" records spectrum --record "$T/a.h5:synth-01" --periods 1:2:x 2>/dev/null; [ $? -eq 2 ] || die "bad periods not 2"
"$ISW_BIN" records spectrum --record "$T/missing.txt" 2>"$T/e"; [ $? -eq 1 ] || die "missing file not 1"
grep -q "missing.txt" "$T/e" || die "missing file not named"
"$ISW_BIN" records spectrum --help | grep -q "usage" || die "--help"

# a two-column record: a 1 Hz sine; spectrum JSON in the spelling scripts use
$PY -c "
import math
with open('$T/sine.txt','w') as f:
    for i in range(2001): f.write('%.2f %.9f\n' % (i*0.01, 0.2*math.sin(2*math.pi*i*0.01)))
"
printf '0 0\n0.01 0.1\n0.02 0.2\n0.03 0.1\n0.05 0.2\n0.06 0.1\n0.07 0\n' > "$T/bad.txt"
"$ISW_BIN" records spectrum --record "$T/bad.txt" 2>"$T/e"; [ $? -eq 1 ] || die "uneven step not 1"
grep -Eq "bad.txt:[0-9]+: .*(step|uniform)" "$T/e" || die "uneven step message lacks file:line: $(cat "$T/e")"
"$ISW_BIN" records spectrum --record "$T/sine.txt" --periods 0.1:6:100log --damping 0.05 --json > "$T/s.json" || die "spectrum json"
"$ISW_BIN" records spectrum --record "$T/sine.txt" --periods 0,0.5,1,2 > "$T/s.csv" || die "spectrum csv"
"$ISW_BIN" records spectrum --record "$T/sine.txt" --periods 0.1:6:100log --peak in-step --json > "$T/s2.json" || die "spectrum in-step"
"$ISW_BIN" records spectrum --record "$T/sine.txt" --peak hermite 2>"$T/e"; [ $? -eq 2 ] || die "bad --peak not 2"
grep -q "sub-steps or in-step" "$T/e" || die "bad --peak message: $(cat "$T/e")"
$PY - "$T/s.json" "$T/s2.json" <<'PYEOF' || fail=1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
if a["peak"] != "sub-steps" or b["peak"] != "in-step": sys.exit("FAIL: peak %r %r" % (a.get("peak"), b.get("peak")))
# the in-step maximum is never below the sub-step one, and at most a few % above (10+ points
# per period here)
r = [y / x - 1 for x, y in zip(a["psa_g"], b["psa_g"])]
if min(r) < -1e-12 or max(r) > 0.06 or max(r) < 1e-4: sys.exit("FAIL: in-step / sub-steps - 1 in [%g, %g]" % (min(r), max(r)))
PYEOF
$PY - "$T/s.json" "$T/s.csv" <<'PYEOF' || fail=1
import csv, json, sys
d = json.load(open(sys.argv[1]))
p, a = d["periods"], d["psa_g"]
if len(p) != 100 or len(a) != 100 or abs(p[0] - 0.1) > 1e-12 or abs(p[-1] - 6) > 1e-12:
    sys.exit("FAIL: json grid")
rows = list(csv.reader(open(sys.argv[2])))
if rows[0] != ["period_s", "sine"] or len(rows) != 5: sys.exit("FAIL: csv layout %r" % rows[:2])
if abs(float(rows[1][1]) - 0.2) > 1e-6: sys.exit("FAIL: PSA(0) != PGA: %s" % rows[1][1])
# at resonance (T = 1 s) a 20 s steady sine builds up to nearly 1/(2 zeta) = 10 x
if not 7.0 < float(rows[3][1]) / 0.2 < 10.0: sys.exit("FAIL: resonance %s" % rows[3][1])
PYEOF
# scaling the suite: factors ~1, misfit small; a record times 2 gets half the factor
"$ISW_BIN" records scale --records "$T/a.h5" > "$T/scale.txt" || die "scale"
tail -3 "$T/scale.txt"
$PY -c "
import math
with open('$T/sine2.txt','w') as f:
    for i in range(2001): f.write('%.2f %.9f\n' % (i*0.01, 0.4*math.sin(2*math.pi*i*0.01)))
"
"$ISW_BIN" records scale --records "$T/sine.txt,$T/sine2.txt" --json > "$T/sc.json" || die "scale json"
$PY - "$T/sc.json" <<'PYEOF' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
f = [r["factor"] for r in d["records"]]
# 2e-8: the samples are written to 9 decimals and the factors printed to 9 digits
if abs(f[0] / f[1] - 2) > 2e-8: sys.exit("FAIL: factors %r" % f)
if d["peak"] != "sub-steps": sys.exit("FAIL: peak %r" % d.get("peak"))
PYEOF
"$ISW_BIN" records scale --records "$T/a.h5" --method sat1 --t1 2 --site II --group 2 > /dev/null || die "sat1"
printf '0.1 1\n10 0.1\n' > "$T/tgt.txt"
"$ISW_BIN" records scale --records "$T/a.h5" --target-file "$T/tgt.txt" > /dev/null || die "target file"
printf '0.1 1\n0.05 0.1\n' > "$T/tgt2.txt"
"$ISW_BIN" records scale --records "$T/a.h5" --target-file "$T/tgt2.txt" 2>"$T/e"; [ $? -eq 1 ] || die "bad target not 1"
grep -q "tgt2.txt:2:" "$T/e" || die "bad target message lacks file:line"
[ $fail -eq 0 ] && echo "records_gm_cli: ok"
exit $fail

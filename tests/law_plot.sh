#!/usr/bin/env bash
# law_plot.sh - the plotting tool takes the friction laws and the measures from the cube, not
# from its own lists: on a small two-law cube whose law keys, friction_laws attributes and
# measure names are then renamed, case labels name the renamed law and only the parameters
# that enter it, bars selects by the new keys, and --measure goes by the new names.
set -euo pipefail
bin=${ISW_BIN:?}
src=${ISW_SOURCE_DIR:?}
py=/usr/bin/python3
if ! $py -c 'import h5py, numpy, matplotlib' 2>/dev/null; then
  echo "skipped: /usr/bin/python3 lacks h5py, numpy or matplotlib"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cat > "$tmp/t.job" <<'JOB'
[job]
name = t
[grid a]
C = 0
K = 100
h1h0 = 1.0/0.4, 1.0/0.8
mu0 = 0.005
r = 0.01
[grid b]
law = variable
C = 0
K = 100
h1h0 = 1.0/0.4, 1.0/0.8
mu0 = 0.001
vd = 0.003
[records]
source = synth
count = 4
seed = 1
[levels]
pga = 0.4, 0.8
JOB
"$bin" run "$tmp/t.job" -o "$tmp/t.h5" > /dev/null 2>&1 || fail "run"
tool=$src/tools/isw_plot.py

# As written: the cube's own keys select the laws; the first is the default.
$py "$tool" bars "$tmp/t.h5" --law variable --C 0 --K 100 --h1 1 --vd 0.003 --out "$tmp/v.png" ||
  fail "bars of the second law"
$py "$tool" bars "$tmp/t.h5" --C 0 --K 100 --h1 1 --mu0 0.005 --r 0.01 --out "$tmp/c.png" ||
  fail "bars of the first law (the default)"

# Renamed: laws lawA, lawB (friction_laws follow), measures peakacc, drift, offset.
$py - "$tmp/t.h5" "$tool" <<'PY'
import importlib.util, sys
import h5py, numpy as np
path, tool = sys.argv[1], sys.argv[2]
def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)
with h5py.File(path, "r+") as f:
    law = f["cases/law"]
    keys = text(law.attrs["flag_meanings"]).split()
    new = {k: "law%s" % chr(ord("A") + i) for i, k in enumerate(keys)}
    law.attrs["flag_meanings"] = " ".join(new[k] for k in keys)
    for n in f["cases"]:
        fl = f["cases"][n].attrs.get("friction_laws")
        if fl is not None:
            f["cases"][n].attrs["friction_laws"] = " ".join(new[k] for k in text(fl).split())
    f["measure"][...] = np.array(["peakacc", "drift", "offset"], dtype=object)
spec = importlib.util.spec_from_file_location("isw_plot", tool)
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
f = h5py.File(path, "r")
g = f["cases"]
for c in range(len(g["law"])):
    lab = m.case_label(f, c)
    k = "law%s" % chr(ord("A") + int(g["law"][c]))
    assert lab.startswith("case %d (%s): " % (c, k)), lab
    ps = [p.split()[0] for p in lab.split(": ", 1)[1].split(", ")]
    want = [n for n, laws in m.case_params(f) if n != "mass" and (laws is None or k in laws)]
    assert ps == want, (lab, want)
    assert ("vd" in ps) != ("r" in ps), lab  # one law's own parameter, never both
print("labels ok: %s | %s" % (m.case_label(f, 0), m.case_label(f, len(g["law"]) - 1)))
PY
$py "$tool" bars "$tmp/t.h5" --law lawB --C 0 --K 100 --h1 1 --vd 0.003 --out "$tmp/v2.png" ||
  fail "bars by the renamed key"
rc=0; $py "$tool" bars "$tmp/t.h5" --law variable --out "$tmp/x.png" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "the cube's laws are lawA, lawB" "$tmp/err" || { cat "$tmp/err"; fail "old key accepted"; }
rc=0; $py "$tool" bars "$tmp/t.h5" --law lawA --vd 0.003 --out "$tmp/x.png" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q -- "--vd: law lawA does not use it" "$tmp/err" || { cat "$tmp/err"; fail "another law's parameter"; }
$py "$tool" fragility "$tmp/t.h5" --cases 0,3 --measure drift --out "$tmp/f.png" || fail "--measure by the cube's name"
rc=0; $py "$tool" fragility "$tmp/t.h5" --measure disp --out "$tmp/x.png" 2> "$tmp/err" || rc=$?
[ "$rc" = 1 ] && grep -q "not one of peakacc, drift, offset" "$tmp/err" || { cat "$tmp/err"; fail "--measure disp accepted"; }
for p in v c v2 f; do
  $py -c "b = open('$tmp/$p.png', 'rb').read(); assert b[:4] == b'\x89PNG' and len(b) > 8000" || fail "$p.png"
done
echo "law_plot: ok"

#!/bin/bash
# recsrc_cli.sh - record input end to end, the same for records info, simulate and a job:
#   1. units: a record in cm/s^2 read as g is refused, naming the file, its PGA and the unit
#      that would make it plausible; the one unit option (`unit =` in a job, --unit on records
#      and simulate) reads it; intensity levels of many g (percent written for g) are refused
#      with the job's file:line;
#   2. folders: a job whose path is a folder holding a MetaData.txt-like file reads the same
#      records as `records info` on that folder (and the FEMA P695 folder when present);
#   3. source strings: every /records/source a cube writes, fed back to `simulate --record`,
#      reproduces that record's /peaks to the last bit.
set -u
PY=/usr/bin/python3
if ! $PY -c 'import h5py, numpy' 2>/dev/null; then
    echo "skipped: $PY with h5py and numpy is not available"
    exit 77
fi
BIN=${ISW_BIN:?ISW_BIN not set}
T=$(mktemp -d /tmp/isw_recsrc_cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
# refused DESCRIPTION PATTERN... -- COMMAND...: the command must fail and its stderr hold
# every pattern (fixed strings)
refused() {
    local what=$1 pats=() out
    shift
    while [ "$1" != "--" ]; do pats+=("$1"); shift; done
    shift
    if out=$("$@" 2>&1 >/dev/null); then bad "$what: accepted"; return; fi
    for p in "${pats[@]}"; do
        case "$out" in *"$p"*) ;; *) bad "$what: message lacks '$p': $out" ;; esac
    done
}

# A 20 s decaying sine record with PGA 474 cm/s^2 (0.483 g), written in cm/s^2.
$PY - "$T/cms2.txt" "$T/recs" <<'PYEOF'
import sys, math, os
def rec(path, pga, f):
    a = [math.exp(-0.15 * 0.01 * i) * math.sin(2 * math.pi * f * 0.01 * i) for i in range(2001)]
    m = max(abs(x) for x in a)
    with open(path, "w") as fp:
        for i, x in enumerate(a):
            fp.write("%.2f %.9g\n" % (0.01 * i, pga * x / m))
rec(sys.argv[1], 474.0, 1.0)
os.makedirs(sys.argv[2])
rec(sys.argv[2] + "/quake_b.txt", 0.3, 1.3)
rec(sys.argv[2] + "/quake_a.txt", 0.2, 0.7)
# like PEER's MetaData.txt: a text table
with open(sys.argv[2] + "/MetaData.txt", "w") as fp:
    fp.write("Record  Event  Station\nquake_a  A  one\nquake_b  B  two\n")
PYEOF

# ---- 1. units ----
refused "records info reads cm/s^2 as g" "$T/cms2.txt" "PGA 474" "cm/s2" -- \
    "$BIN" records info "$T/cms2.txt"
refused "simulate reads cm/s^2 as g" "$T/cms2.txt" "PGA 474" "cm/s2" -- \
    "$BIN" simulate --record "$T/cms2.txt"
job() { # job NAME RECORDS-LINES LEVELS-LINES
    printf '[grid g]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n\n[records]\n%b\n\n[levels]\n%b\n\n[output]\npeaks = yes\n' \
        "$2" "$3" > "$T/$1.job"
}
job asg 'source = files\npath = cms2.txt' 'pga = 0.1, 0.2'
refused "a job reads cm/s^2 as g" "cms2.txt" "PGA 474" "cm/s2" -- "$BIN" check "$T/asg.job"
for u in cm/s2 gal; do
    pga=$("$BIN" records info --json --unit $u "$T/cms2.txt" |
        $PY -c 'import json,sys; print("%.3f" % json.load(sys.stdin)["records"][0]["pga_g"])') ||
        bad "records info --unit $u"
    [ "${pga:-}" = "0.483" ] || bad "records info --unit $u: PGA ${pga:-none}, want 0.483 g"
    "$BIN" simulate --record "$T/cms2.txt" --unit $u --json > /dev/null ||
        bad "simulate --unit $u"
    job unit 'source = files\npath = cms2.txt\nunit = '$u 'pga = 0.1, 0.2'
    "$BIN" check --no-estimate "$T/unit.job" > /dev/null && "$BIN" check "$T/unit.job" > /dev/null ||
        bad "a job with unit = $u"
done
"$BIN" records info --max-pga 1000 "$T/cms2.txt" > /dev/null || bad "records info --max-pga 1000"
job maxpga 'source = files\npath = cms2.txt\nmax_pga = 1000' 'pga = 0.1'
"$BIN" check "$T/maxpga.job" > /dev/null || bad "a job with max_pga = 1000"
job pct 'source = synth\ncount = 2' 'pga = 10:100:10'
refused "levels in percent of g" "pct.job:13:" "100 g" "percent" -- "$BIN" check --no-estimate "$T/pct.job"
job pctok 'source = synth\ncount = 2' 'pga = 10:100:10\nmax_level = 100'
"$BIN" check --no-estimate "$T/pctok.job" > /dev/null || bad "levels of many g with max_level"

# ---- 2. one way to read a folder ----
names_info=$("$BIN" records info --json "$T/recs" |
    $PY -c 'import json,sys; print(" ".join(r["name"] for r in json.load(sys.stdin)["records"]))')
[ "$names_info" = "quake_a quake_b" ] || bad "records info on the folder: '$names_info'"
job folder 'source = files\npath = recs' 'pga = 0.2, 0.4'
n=$("$BIN" check --json --no-estimate "$T/folder.job" |
    $PY -c 'import json,sys; print(json.load(sys.stdin)["records"])') ||
    bad "check on a folder holding MetaData.txt"
[ "${n:-}" = 2 ] || bad "check on the folder: ${n:-no} records, want 2"
"$BIN" check --verbose --no-estimate "$T/folder.job" 2>&1 >/dev/null | grep -q "skipped $T/recs/MetaData.txt: not a ground-motion record" ||
    bad "check --verbose does not tell the skipped MetaData.txt"
"$BIN" records info --verbose "$T/recs" 2>&1 >/dev/null | grep -q "skipped $T/recs/MetaData.txt" ||
    bad "records info --verbose does not tell the skipped MetaData.txt"
job folder2 'source = files\npath = recs\nformat = txt2' 'pga = 0.2'
n=$("$BIN" check --json --no-estimate "$T/folder2.job" |
    $PY -c 'import json,sys; print(json.load(sys.stdin)["records"])') ||
    bad "check on a folder holding MetaData.txt, format = txt2"
[ "${n:-}" = 2 ] || bad "check on the folder with format = txt2: ${n:-no} records, want 2"
"$BIN" run "$T/folder.job" -o "$T/folder.h5" --quiet > /dev/null 2>&1 || bad "run on the folder"
names_run=$($PY -c 'import h5py,sys; print(" ".join(x.decode() for x in h5py.File(sys.argv[1])["records/name"][:]))' \
    "$T/folder.h5" 2>/dev/null)
[ "$names_run" = "$names_info" ] || bad "the job read '$names_run', records info '$names_info'"
FEMA=${ISW_SHARED_DIR:-/work/shared}/ground-motions/fema-p695-far-field
if [ -d "$FEMA" ]; then
    job fema "source = files\npath = $FEMA\nformat = txt2" 'pga = 0.2'
    n=$("$BIN" check --json --no-estimate "$T/fema.job" |
        $PY -c 'import json,sys; print(json.load(sys.stdin)["records"])') ||
        bad "check on the FEMA folder"
    m=$("$BIN" records info --json "$FEMA" |
        $PY -c 'import json,sys; print(len(json.load(sys.stdin)["records"]))')
    [ "${n:-}" = 44 ] && [ "${m:-}" = 44 ] || bad "FEMA folder: check ${n:-?}, records info ${m:-?}, want 44"
else
    echo "skipped: the FEMA P695 folder $FEMA is absent (its part of the folder test)"
fi

# ---- 3. the cube's source strings reproduce its peaks ----
roundtrip() { # roundtrip CUBE NRECORDS [simulate options...]
    $PY - "$BIN" "$@" <<'PYEOF'
import sys, json, subprocess, h5py
binary, cube, nmax, extra = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
f = h5py.File(cube)
src = [x.decode() for x in f["records/source"][:]]
scale, levels, peaks = f["records/scale"][:], f["levels"][:], f["peaks"][:]
case = {k: float(f["cases/" + k][0]) for k in ("mass", "C", "K", "h1", "h0", "mu0", "r")}
bad = 0
for r, s in enumerate(src[:nmax]):
    for l, p in enumerate(levels):
        cmd = [binary, "simulate", "--record", s, "--scale", repr(float(scale[r]) * float(p)),
               "--json"] + extra
        for k, v in case.items():
            cmd += ["--" + k, repr(v)]
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            print("FAIL: simulate --record %s: %s" % (s, out.stderr.strip()))
            bad = 1
            break
        j = json.loads(out.stdout)
        got = (j["peak_acc"], j["peak_disp"], j["residual"])
        want = tuple(float(x) for x in peaks[0, r, l, :])
        if got != want:
            print("FAIL: %s level %g: simulate %r, cube %r" % (s, p, got, want))
            bad = 1
print("round trip of %d source strings: %s" % (min(nmax, len(src)), "FAIL" if bad else "ok"))
sys.exit(bad)
PYEOF
}
roundtrip "$T/folder.h5" 2 || fail=1
job synth 'source = synth\ncount = 20\nseed = 3' 'pga = 0.3'
sed -i 's/^\[levels\]/[target]\nsite_class = II\n\n[levels]/' "$T/synth.job"
if "$BIN" run "$T/synth.job" -o "$T/synth.h5" --quiet > /dev/null 2>&1; then
    # three records of the suite are enough: each source string regenerates the whole suite
    $PY -c 'import h5py,sys; print(h5py.File(sys.argv[1])["records/source"][0].decode())' "$T/synth.h5"
    roundtrip "$T/synth.h5" 3 || fail=1
else
    bad "run on the synthetic suite"
fi

[ $fail = 0 ] && echo "recsrc_cli: all passed"
exit $fail

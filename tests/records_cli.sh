#!/bin/bash
# records_cli.sh - `isosweep records info` and `records export` end to end: a library written
# independently with h5py (Debian python3-h5py) following reclib.h's layout is read, exported
# as txt2 and at2, and the exported files must hold exactly the library's samples.
set -u
PY=/usr/bin/python3
if ! $PY -c 'import h5py, numpy' 2>/dev/null; then
    echo "skipped: $PY with h5py and numpy is not available"
    exit 77
fi
BIN=${ISW_BIN:?ISW_BIN not set}
T=$(mktemp -d /tmp/isw_records_cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
check() { # check DESCRIPTION COMMAND...: the command must succeed
    if ! "${@:2}"; then echo "FAIL: $1"; fail=1; fi
}

$PY - "$T/lib.h5" <<'PYEOF' || { echo "FAIL: h5py could not write the library"; exit 1; }
import sys, h5py, numpy as np
names = ["quake_b", "quake_a"]
rng = np.random.default_rng(7)
with h5py.File(sys.argv[1], "w") as f:
    f.attrs["format"] = np.bytes_("isosweep-reclib")
    f.attrs["format_version"] = np.int64(1)
    f.attrs["count"] = np.int64(len(names))
    f.attrs["seed"] = np.int64(7)
    f.create_dataset("names", data=np.array(names, dtype="S8"))
    for k, n in enumerate(names):
        g = f.create_group("records/" + n)
        acc = rng.normal(0, 0.1, 1000 + 37 * k)
        g.create_dataset("acc_g", data=acc, chunks=(256,), compression="gzip")
        g.attrs["dt_s"] = 0.005 * (k + 1)
        g.attrs["npts"] = np.int64(acc.size)
        g.attrs["source"] = np.bytes_("h5py")
PYEOF

out=$("$BIN" records info --json "$T/lib.h5") || { echo "FAIL: info on the library"; exit 1; }
check "info lists the records in the written order" \
    $PY -c 'import json,sys; r=json.loads(sys.argv[1])["records"]; assert [x["name"] for x in r]==["quake_b","quake_a"], r' "$out"
"$BIN" records info "$T/lib.h5:quake_a" | grep -q '^quake_a ' || { echo "FAIL: LIB.h5:NAME"; fail=1; }

for fmt in txt2 at2; do
    check "export $fmt" "$BIN" records export "$T/lib.h5" --format $fmt --out-dir "$T/$fmt"
    # the exported files read back to the very same samples and step
    check "export $fmt round trip" $PY - "$T/lib.h5" "$T/$fmt" "$fmt" "$BIN" <<'PYEOF'
import sys, json, subprocess, h5py, numpy as np
lib, d, fmt, binary = sys.argv[1:5]
ext = "txt" if fmt == "txt2" else "AT2"
info = json.loads(subprocess.check_output([binary, "records", "info", "--json", d]))
got = {r["name"]: r for r in info["records"]}
with h5py.File(lib) as f:
    for n in ["quake_a", "quake_b"]:
        acc = f["records/" + n + "/acc_g"][:]
        dt = float(f["records/" + n].attrs["dt_s"])
        r = got[n]
        assert r["npts"] == acc.size, (n, r["npts"])
        assert abs(r["dt_s"] - dt) <= 1e-12 * dt, (n, r["dt_s"], dt)
        assert r["pga_g"] == float(np.abs(acc).max()), (n, r["pga_g"])
        path = d + "/" + n + "." + ext
        if fmt == "txt2":
            x = np.loadtxt(path)[:, 1]
        else:
            x = np.array(" ".join(open(path).read().splitlines()[4:]).split(), float)
        assert np.array_equal(x, acc), n
PYEOF
done
# AT2 keeps dt and samples bit for bit, so the record hash is the library's
h1=$("$BIN" records info --json "$T/lib.h5:quake_a" | $PY -c 'import json,sys; print(json.load(sys.stdin)["records"][0]["hash"])')
h2=$("$BIN" records info --json "$T/at2/quake_a.AT2" | $PY -c 'import json,sys; print(json.load(sys.stdin)["records"][0]["hash"])')
[ -n "$h1" ] && [ "$h1" = "$h2" ] || { echo "FAIL: AT2 export changed the record hash ($h1 vs $h2)"; fail=1; }

# no overwrite without --force, and nothing written then
before=$(stat -c %Y "$T/txt2/quake_a.txt")
"$BIN" records export "$T/lib.h5" --format txt2 --out-dir "$T/txt2" 2>"$T/err"
[ $? -eq 1 ] && grep -q "exists" "$T/err" || { echo "FAIL: export overwrote without --force"; fail=1; }
check "export --force" "$BIN" records export "$T/lib.h5" --format txt2 --out-dir "$T/txt2" --force

# usage errors exit 2, bad data exits 1 with file:line
"$BIN" records export "$T/lib.h5" --out-dir "$T/x" 2>/dev/null
[ $? -eq 2 ] || { echo "FAIL: export without --format is not a usage error"; fail=1; }
"$BIN" records info 2>/dev/null
[ $? -eq 2 ] || { echo "FAIL: info without SPEC is not a usage error"; fail=1; }
"$BIN" records info --help | grep -q "Arias" || { echo "FAIL: info --help"; fail=1; }
printf 'a\nb\nc\nNPTS=3, DT=0.01\n1 x 3\n' >"$T/bad.AT2"
"$BIN" records info "$T/bad.AT2" 2>"$T/err"
[ $? -eq 1 ] && grep -q "bad.AT2:5: non-numeric token 'x'" "$T/err" || {
    echo "FAIL: malformed record message: $(cat "$T/err")"; fail=1; }
# pack: text records into a library keep their content (same hashes, same order)
D="$ISW_SOURCE_DIR/tests/data/records"
check "pack" "$BIN" records pack "$D/dir" "$D/oldstyle.AT2" -o "$T/packed.h5"
hashes() { "$BIN" records info --json "$@" | $PY -c 'import json,sys; print(" ".join(r["name"]+"="+r["hash"] for r in json.load(sys.stdin)["records"]))'; }
a=$(hashes "$D/dir" "$D/oldstyle.AT2"); b=$(hashes "$T/packed.h5")
[ -n "$a" ] && [ "$a" = "$b" ] || { echo "FAIL: pack changed records: '$a' vs '$b'"; fail=1; }
"$BIN" records pack "$D/dir" -o "$T/packed.h5" 2>/dev/null
[ $? -eq 1 ] || { echo "FAIL: pack overwrote without --force"; fail=1; }
[ $fail -eq 0 ] && echo "records_cli: ok"
exit $fail

#!/bin/bash
# accuracy_cli.sh - `isosweep accuracy` on a tiny sample of the built-in synthetic suite: the
# JSON has every key and every default candidate row with finite numbers, the paper's scheme
# is measurably worse than the event method and takes SUBSTEPS times the steps, the text table
# has all rows and worst-analysis lines, the errors are the same on a second run, --law variable
# and --start-large change the sample as they say, and usage errors exit 2.
set -u
PY=/usr/bin/python3
BIN=${ISW_BIN:?ISW_BIN not set}
T=$(mktemp -d /tmp/isw_accuracy_cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
TINY=(--synthetic --count 2 --cases 4 --levels 2)

"$BIN" accuracy "${TINY[@]}" --json >"$T/a.json" 2>"$T/err" ||
    { echo "FAIL: accuracy --json exited $?"; cat "$T/err"; exit 1; }
$PY - "$T/a.json" <<'PYEOF' || fail=1
import math, os, sys
sys.path.insert(0, os.path.join(os.environ["ISW_SOURCE_DIR"], "tests"))
import accuracy_json
d, bad, need = accuracy_json.load(sys.argv[1])
need(d.get("synthetic") is True and d.get("records") == 2, "2 synthetic records")
need(d.get("analyses") == 2 * 4 * 2, "analyses = records x cases x levels")
need(d["reference"]["method"] == "event" and d["reference"]["substeps"] == 64, "reference event:64")
names = [c["name"] for c in d["candidates"]]
need(names == ["event:1", "event:2", "event:4", "event32:1", "paper:1", "paper:4", "paper:16",
              "paper:64"], "default rows, got %s" % names)
keys = ["method", "substeps", "path", "ns_per_step", "s_per_analysis", "steps_per_analysis",
        "compared", "failed_ref", "failed_new", "unsettled", "acc_rel_max", "acc_rel_p99",
        "disp_rel_max", "disp_rel_p99", "resid_abs_max_m", "resid_abs_p99_m", "ds_diff_frac",
        "meets_model", "worst"]
by = {}
for c in d["candidates"]:
    by[c["name"]] = c
    for k in keys:
        need(k in c, "%s: key %s" % (c["name"], k))
    for k in ["ns_per_step", "s_per_analysis", "acc_rel_max", "acc_rel_p99", "disp_rel_max",
              "disp_rel_p99", "resid_abs_max_m", "resid_abs_p99_m"]:
        v = c.get(k)
        need(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0, "%s: %s = %r" % (c["name"], k, v))
    need(c.get("ns_per_step", 0) > 0, c["name"] + ": ns_per_step > 0")
    need(c["acc_rel_p99"] <= c["acc_rel_max"] and c["resid_abs_p99_m"] <= c["resid_abs_max_m"],
         c["name"] + ": p99 <= max")
    need({"acc", "disp", "resid", "any"} <= set(c["ds_diff_frac"]), c["name"] + ": ds keys")
    need(isinstance(c["meets_model"], bool), c["name"] + ": meets_model is a boolean")
    for w in ["acc", "disp", "resid"]:
        ww = c["worst"].get(w, {})
        for k in ["err", "record", "C", "K", "h1", "h0", "mu0", "r", "level_g"]:
            need(k in ww, "%s: worst %s key %s" % (c["name"], w, k))
        need(0.05 <= ww.get("level_g", 0) <= 1.0, c["name"] + ": worst level in 0.05-1.0 g")
e1, p1 = by["event:1"], by["paper:1"]
need(p1["disp_rel_max"] > 10 * e1["disp_rel_max"], "paper:1 clearly worse than event:1 (disp)")
need(p1["resid_abs_max_m"] > 10 * e1["resid_abs_max_m"], "paper:1 clearly worse (residual)")
need(not p1["meets_model"], "paper:1 does not meet MODEL.md")
f1 = by["event32:1"]  # the single-precision common step: event:1's accuracy, its own bits
need(f1["meets_model"] and f1["steps_per_analysis"] == e1["steps_per_analysis"],
     "event32:1 meets MODEL.md in event:1's steps")
r = by["paper:4"]["steps_per_analysis"] / p1["steps_per_analysis"]
need(3.5 < r < 4.5, "paper:4 takes about 4x paper:1's steps (%.3f)" % r)
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PYEOF

# the sample and the errors are deterministic (only the cost columns may change); another seed
# draws another sample
"$BIN" accuracy "${TINY[@]}" --json >"$T/b.json" 2>/dev/null || { echo "FAIL: second run"; fail=1; }
"$BIN" accuracy "${TINY[@]}" --seed 2 --json >"$T/c.json" 2>/dev/null || { echo "FAIL: --seed 2"; fail=1; }
$PY - "$T/a.json" "$T/b.json" "$T/c.json" <<'PYEOF' || { echo "FAIL: determinism"; fail=1; }
import json, sys
def errors(path):
    d = json.load(open(path))
    cost = {"ns_per_step", "s_per_analysis"}
    return [{k: v for k, v in c.items() if k not in cost} for c in d["candidates"]]
a, b, c = (errors(p) for p in sys.argv[1:])
assert a == b, "two runs of one sample differ in their errors"
assert a != c, "--seed 2 gave the same sample"
PYEOF

out=$("$BIN" accuracy "${TINY[@]}" --candidates event:1,paper:2:scalar) ||
    { echo "FAIL: --candidates run"; fail=1; }
for want in "reference event:64" "event:1 " "paper:2:scalar" "worst analyses:" "peak acc" \
    "peak disp" "residual" "MODEL"; do
    grep -qF -- "$want" <<<"$out" || { echo "FAIL: text output lacks '$want'"; fail=1; }
done
[ "$(grep -c '^paper:2:scalar\|^event:1 ' <<<"$out")" -ge 2 ] ||
    { echo "FAIL: the table has not both rows"; fail=1; }

# --law variable: the cases carry the variable law (eqs. 8-9) with Vd over Section 7's range,
# and event:1 still meets MODEL.md against event:64 on them
"$BIN" accuracy "${TINY[@]}" --law variable --candidates event:1,paper:1 --json >"$T/v.json" \
    2>"$T/err" || { echo "FAIL: --law variable exited $?"; cat "$T/err"; fail=1; }
$PY - "$T/v.json" "$T/a.json" <<'PYEOF' || { echo "FAIL: --law variable"; fail=1; }
import json, sys
v, a = (json.load(open(p)) for p in sys.argv[1:])
assert v["law"] == "variable" and a["law"] == "const", (v["law"], a["law"])
e1 = [c for c in v["candidates"] if c["name"] == "event:1"][0]
assert e1["meets_model"], "event:1 on the variable law"
for w in ("acc", "disp", "resid"):
    vd = e1["worst"][w]["vd"]
    assert 0.001 <= vd <= 0.003, "worst %s: Vd %r outside 0.001-0.003" % (w, vd)
assert all(c["worst"]["acc"]["vd"] == 0 for c in a["candidates"]), "const law: vd 0"
PYEOF
"$BIN" accuracy --help | grep -q -- "--law" || { echo "FAIL: --help lacks --law"; fail=1; }

# --start-large: every record with its @peak, +step and @peak-2s variants (which start large),
# and event:1 still meets MODEL.md against event:64 on them
"$BIN" accuracy "${TINY[@]}" --start-large --candidates event:1 --json >"$T/s.json" \
    2>"$T/err" || { echo "FAIL: --start-large exited $?"; cat "$T/err"; fail=1; }
$PY - "$T/s.json" "$T/a.json" <<'PYEOF' || { echo "FAIL: --start-large"; fail=1; }
import json, sys
s, a = (json.load(open(p)) for p in sys.argv[1:])
assert s["start_large"] is True and a["start_large"] is False, (s["start_large"], a["start_large"])
assert s["records"] == 4 * a["records"] and s["analyses"] == 4 * a["analyses"], (s["records"], s["analyses"])
e1 = s["candidates"][0]
assert e1["name"] == "event:1" and e1["meets_model"], "event:1 on the start-large records"
PYEOF
"$BIN" accuracy --help | grep -q -- "--start-large" || { echo "FAIL: --help lacks --start-large"; fail=1; }

"$BIN" accuracy --help | grep -q -- "--ref-substeps" || { echo "FAIL: --help"; fail=1; }
for args in "--candidates nope:1" "--candidates event:0" "--candidates event:1:avx9" \
    "--cases 0" "--levels x" "--bogus" "--synthetic --records x" "extra" "--law x"; do
    # shellcheck disable=SC2086
    "$BIN" accuracy $args >/dev/null 2>"$T/err"
    rc=$?
    [ $rc -eq 2 ] || { echo "FAIL: 'accuracy $args' exited $rc, want 2"; fail=1; }
    grep -q "^isosweep: accuracy: \|^usage:" "$T/err" || { echo "FAIL: '$args': no diagnostic"; fail=1; }
done
exit $fail

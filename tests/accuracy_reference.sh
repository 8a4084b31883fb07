#!/bin/bash
# accuracy_reference.sh - `isosweep accuracy --reference independent` on a tiny sample of the
# built-in synthetic suite: the JSON keeps accuracy's keys, names the independent reference and
# MODEL.md's tolerances for it (0.5 %, 2 mm); the kernel at 64 sub-steps agrees with it far
# inside them (two integrators that share no code), the default method meets them and the
# paper's scheme is clearly worse; the text says which reference it used; a bad --reference is
# a usage error.
set -u
PY=/usr/bin/python3
BIN=${ISW_BIN:?ISW_BIN not set}
T=$(mktemp -d /tmp/isw_accuracy_ref.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
TINY=(--synthetic --count 2 --cases 4 --levels 2 --reference independent)

"$BIN" accuracy "${TINY[@]}" --candidates event:1,event:64,paper:1 --json >"$T/a.json" 2>"$T/err" ||
    { echo "FAIL: accuracy --reference independent --json exited $?"; cat "$T/err"; exit 1; }
$PY - "$T/a.json" <<'PYEOF' || fail=1
import math, os, sys
sys.path.insert(0, os.path.join(os.environ["ISW_SOURCE_DIR"], "tests"))
import accuracy_json
d, bad, need = accuracy_json.load(sys.argv[1])
r = d["reference"]
for k in ["name", "method", "substeps", "path", "ns_per_step", "s_per_analysis",
          "steps_per_analysis"]:
    need(k in r, "reference key " + k)
need(r.get("independent") is True and r.get("method") == "independent" and
     r.get("path") == "gsl-rk8pd" and r.get("name") == "independent", "independent reference: %s" % r)
need(r.get("steps_per_analysis", 0) > 0 and r.get("s_per_analysis", 0) > 0, "reference cost")
need(d["tolerances"] == {"peak_rel": 0.005, "resid_m": 0.002}, "tolerances %s" % d["tolerances"])
by = {c["name"]: c for c in d["candidates"]}
need(sorted(by) == ["event:1", "event:64", "paper:1"], "rows %s" % sorted(by))
for c in by.values():
    need(c["compared"] == d["analyses"] and c["failed_ref"] == 0, c["name"] + ": all compared")
    for k in ["acc_rel_max", "disp_rel_max", "resid_abs_max_m"]:
        need(isinstance(c[k], (int, float)) and math.isfinite(c[k]), "%s: %s finite" % (c["name"], k))
e64, e1, p1 = by["event:64"], by["event:1"], by["paper:1"]
need(e64["acc_rel_max"] < 1e-6 and e64["disp_rel_max"] < 1e-6 and e64["resid_abs_max_m"] < 1e-6,
     "event:64 agrees with the independent reference to 1e-6: %s" %
     [e64["acc_rel_max"], e64["disp_rel_max"], e64["resid_abs_max_m"]])
need(e1["meets_model"] is True, "event:1 meets 0.5 % / 2 mm")
need(p1["disp_rel_max"] > 10 * e1["disp_rel_max"] and p1["meets_model"] is False,
     "paper:1 clearly worse than event:1")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PYEOF

out=$("$BIN" accuracy "${TINY[@]}" --candidates event:1) || { echo "FAIL: text run"; fail=1; }
for want in "reference independent" "shares no code with the kernel" "within 0.5 % (peaks) and 2 mm"; do
    grep -qF -- "$want" <<<"$out" || { echo "FAIL: text output lacks '$want'"; fail=1; }
done
"$BIN" accuracy --help | grep -q -- "--reference KIND" || { echo "FAIL: --help"; fail=1; }
"$BIN" accuracy --synthetic --reference nope >/dev/null 2>"$T/err"
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: --reference nope exited $rc, want 2"; fail=1; }
grep -q "^isosweep: accuracy: --reference: 'nope'" "$T/err" || { echo "FAIL: no diagnostic"; cat "$T/err"; fail=1; }
exit $fail

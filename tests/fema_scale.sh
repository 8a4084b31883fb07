#!/bin/bash
# Slow: scale factors and the suite's mean-spectrum misfit for the 44 FEMA P695 far-field
# records (two-column files in ../shared) against GB 50011 III/1 at PGA 1 g, log-spaced
# 0.1-6 s (the default) and, for comparison, uniform. Prints the numbers.
set -u
: "${ISW_BIN:?}"
D="${ISW_SHARED_DIR:-}/ground-motions/fema-p695-far-field"
[ -d "$D" ] || { echo "skip: $D is absent"; exit 77; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$ISW_BIN" records scale --records "$D" --json > "$T/log.json" 2>/dev/null || { echo "FAIL: scale"; exit 1; }
"$ISW_BIN" records scale --records "$D" --grid uniform --json > "$T/uni.json" 2>/dev/null || { echo "FAIL: scale uniform"; exit 1; }
"$ISW_BIN" records scale --records "$D" 2>/dev/null
/usr/bin/python3 - "$T/log.json" "$T/uni.json" <<'PYEOF'
import json, statistics, sys
bad = 0
for path, grid in zip(sys.argv[1:], ("log-spaced", "uniform")):
    d = json.load(open(path))
    r = d["records"]
    f = [x["factor"] for x in r]
    p = [x["scaled_pga_g"] for x in r]
    print("fema_scale: %s grid: %d records, mean factor %.3f, scaled PGA %.3f-%.3f g "
          "(mean %.3f, median %.3f), mean-spectrum misfit max %.1f %% at %.3g s, mean %.1f %%"
          % (grid, len(r), statistics.mean(f), min(p), max(p), statistics.mean(p),
             statistics.median(p), d["misfit_max_pct"], d["worst_period_s"],
             d["misfit_mean_pct"]))
    if len(r) != 44:
        print("FAIL: expected 44 records"); bad = 1
sys.exit(bad)
PYEOF

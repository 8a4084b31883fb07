#!/usr/bin/env bash
# bench_smoke.sh - `isosweep bench --count 1 --cases 2 --json` (40 analyses, well under a second):
# the object parses, has ns_per_step, paper_table3_projected_s, ..._1t_s, runs[] with precision
# "double" (event32's "single", on every SIMD path, its best in single_ns_per_step) and scaling[] from 1 thread (speedup 1) up to --threads, all finite and > 0. Then the
# --path/--method filters and the text output, --history (two runs: two lines with utc, host,
# loadavg, each the run's object), usage errors.
set -u
bin=${ISW_BIN:?}
py=/usr/bin/python3
[ -x "$py" ] || { echo "skip: $py missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

"$bin" bench --count 1 --cases 2 --threads 2 --json --history "$tmp/h.jsonl" >"$tmp/all.json" ||
  { echo "FAIL: bench exit $?"; fail=1; }
# text output, filtered to one row; its JSON object is the history's second line
"$bin" bench --count 1 --cases 2 --threads 1 --path scalar --method paper \
  --history "$tmp/h.jsonl" >"$tmp/paper.txt" || { echo "FAIL: filtered bench exit $?"; fail=1; }
grep -Eq "^paper +scalar +double" "$tmp/paper.txt" || { echo "FAIL: no paper row"; fail=1; }
grep -q "^event" "$tmp/paper.txt" && { echo "FAIL: event row with --method paper"; fail=1; }
grep -q "at the measured 1-thread rate" "$tmp/paper.txt" ||
  { echo "FAIL: projection basis not stated"; fail=1; }
sed -n 2p "$tmp/h.jsonl" >"$tmp/one.json"

"$py" - "$tmp" <<'PY' || fail=1
import json, math, sys
d = sys.argv[1]
bad = []
def pos(o, k, where):
    v = o.get(k)
    if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
        bad.append(f"{where}: {k} = {v!r}, want a finite number > 0")
for name, threads, nruns in (("all", 2, None), ("one", 1, 1)):
    o = json.load(open(f"{d}/{name}.json"))
    for k in ("ns_per_step", "paper_table3_projected_s", "paper_table3_projected_1t_s",
              "analyses_per_s_all_threads", "cores", "mean_npts", "cpu_ns_per_step"):
        pos(o, k, name)
    if o.get("analyses") != 40: bad.append(f"{name}: analyses {o.get('analyses')}, want 40")
    runs, sc = o.get("runs", []), o.get("scaling", [])
    if not runs or (nruns and len(runs) != nruns): bad.append(f"{name}: {len(runs)} runs")
    for r in runs:
        want = "single" if r.get("method") == "event32" else "double"
        if r.get("precision") != want: bad.append(f"{name}: run {r} not {want}")
        for k in ("ns_per_step", "steps_per_s", "analyses_per_s", "cpu_ns_per_step"):
            pos(r, k, f"{name} run")
    if name == "one" and runs and (runs[0]["path"], runs[0]["method"]) != ("scalar", "paper"):
        bad.append(f"one: filtered run is {runs[0]}")
    if name == "all":
        paths = {r["path"] for r in runs if r["method"] == "event" and r["path"] != "scalar"}
        paths32 = {r["path"] for r in runs if r["method"] == "event32"}
        if not paths or paths32 != paths: bad.append(f"all: event32 on {paths32}, event on {paths}")
        s32 = [r["ns_per_step"] for r in runs if r["method"] == "event32"]
        if s32 and o.get("single_ns_per_step") != min(s32):
            bad.append(f"all: single_ns_per_step {o.get('single_ns_per_step')}, runs {s32}")
    if [s.get("threads") for s in sc] != list(range(1, threads + 1)):
        bad.append(f"{name}: scaling threads {[s.get('threads') for s in sc]}")
    for s in sc: pos(s, "analyses_per_s", f"{name} scaling"); pos(s, "speedup", f"{name} scaling")
    for s in runs + sc:
        pos(s, "cpu_share", name)
        if s.get("cpu_share", 0) > 1.05: bad.append(f"{name}: cpu_share {s['cpu_share']} > 1")
    if sc and sc[0]["speedup"] != 1: bad.append(f"{name}: 1-thread speedup {sc[0]['speedup']}")
    if o.get("scaling_passes") != 3: bad.append(f"{name}: scaling_passes {o.get('scaling_passes')}, want 3")
    # the projection is the paper's 15.84e6 analyses at the most-threads rate (3 digits printed)
    if sc and abs(o["paper_table3_projected_s"] * sc[-1]["analyses_per_s"] / 15.84e6 - 1) > 2e-3:
        bad.append(f"{name}: projection {o['paper_table3_projected_s']} vs {sc[-1]}")
lines = open(f"{d}/h.jsonl").read().splitlines()
if len(lines) != 2: bad.append(f"history: {len(lines)} lines, want 2")
for i, l in enumerate(lines):
    h = json.loads(l)
    if not (h.get("utc", "").endswith("Z") and h.get("host") and len(h.get("loadavg", [])) == 3
            and "git" in h and "ns_per_step" in h and "scaling" in h):
        bad.append(f"history line {i}: {l[:200]}")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY

# --passes: that many interleaved scaling passes, recorded in the JSON
"$bin" bench --count 1 --cases 2 --threads 2 --passes 5 --json >"$tmp/p5.json" ||
  { echo "FAIL: bench --passes 5 exit $?"; fail=1; }
"$py" -c 'import json,sys; o=json.load(open(sys.argv[1])); sys.exit(0 if o["scaling_passes"] == 5 and len(o["scaling"]) == 2 else 1)' \
  "$tmp/p5.json" || { echo "FAIL: --passes 5 not in the JSON"; fail=1; }
for args in "--path nosuch" "--method rk9" "--method event32 --path scalar" "--threads 0" "--cases 0" "extra" "--passes 0" "--passes x"; do
  "$bin" bench $args >/dev/null 2>"$tmp/err"
  rc=$?
  [ $rc = 2 ] || { echo "FAIL: bench $args: exit $rc, want 2"; fail=1; }
  grep -q "^isosweep: bench: " "$tmp/err" || { echo "FAIL: bench $args: message"; fail=1; }
done
"$bin" bench --count 1 --cases 1 --history /nonexistent/dir/h.jsonl >/dev/null 2>"$tmp/err"
[ $? = 1 ] || { echo "FAIL: unwritable history: want exit 1"; fail=1; }
exit $fail

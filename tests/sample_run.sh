#!/usr/bin/env bash
# sample_run.sh - tools/sample-run on a tiny job with records on a relative path: the sample job
# differs only by case_stride/case_offset and absolute paths, the run does the sample's analyses,
# the JSON figures are consistent (extrapolation = job analyses / sample rate), peak RSS per rank
# and CPU share are reported, also for --memory's whole-structure run; a job that is already sampled is refused.
set -u
src=${ISW_SOURCE_DIR:?}
export ISW_BIN=${ISW_BIN:?}
py=/usr/bin/python3
[ -x "$py" ] || { echo "skip: $py missing"; exit 77; }
[ -x /usr/bin/time ] || { echo "skip: /usr/bin/time missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
mkdir -p "$tmp/jobs" "$tmp/recs"
for i in 1 2; do
  "$py" -c "import math
for k in range(200): print(f'{k*0.01:.2f} {0.3*math.sin(0.2*k*$i):.6f}')" >"$tmp/recs/r$i.txt"
done
cat >"$tmp/jobs/t.job" <<'JOB'
; 2 C x 6 K x 2 r = 24 cases, 2 records, 2 levels
[job]
name = tiny
[grid g]
C = 0, 50
K = 100:600:100
h1h0 = 1.0/0.8
mu0 = 0.005
r = 0.01, 0.02
[records]
source = files
path = ../recs   ; relative to this file
format = txt2
[levels]
pga = 0.2, 0.4
[integration]
tail = 1
JOB
"$src/tools/sample-run" "$tmp/jobs/t.job" --stride 5 --offset 2 --memory --json --keep "$tmp/k" \
  >"$tmp/out" 2>"$tmp/err" || { echo "FAIL: sample-run exit $?"; cat "$tmp/err"; fail=1; }
grep -q "^EXTRAPOLATED full job (96 analyses" "$tmp/out" ||
  { echo "FAIL: no extrapolation line"; cat "$tmp/out"; fail=1; }
grep -q "^MEASURED whole-job structure (96 analyses" "$tmp/out" ||
  { echo "FAIL: no whole-structure line"; cat "$tmp/out"; fail=1; }
grep -q "^tail = 0" "$tmp/k/t-memory.job" && ! grep -q "^case_stride" "$tmp/k/t-memory.job" ||
  { echo "FAIL: memory job"; cat "$tmp/k/t-memory.job"; fail=1; }
grep -q "^case_stride = 5 " "$tmp/k/t-sample.job" && grep -q "^case_offset = 2" "$tmp/k/t-sample.job" &&
  grep -q "^path = $tmp/recs ; relative" "$tmp/k/t-sample.job" ||
  { echo "FAIL: sample job"; cat "$tmp/k/t-sample.job"; fail=1; }
tail -n 1 "$tmp/out" | "$py" -c '
import json, sys
o = json.load(sys.stdin)
bad = []
want = {"sample_cases": 5, "cases": 24, "sample_analyses": 20, "analyses": 96, "stride": 5,
        "offset": 2, "ranks": 2}
for k, v in want.items():
    if o.get(k) != v: bad.append(f"{k} = {o.get(k)}, want {v}")
aps = o["analyses_per_s"]
if not (aps > 0 and abs(o["extrapolated_sweep_s"] - 96 / aps) <= 0.051 + 1e-3 * 96 / aps):
    bad.append(f"extrapolated_sweep_s {o['"'"'extrapolated_sweep_s'"'"']} vs 96 / {aps}")
cpu = o.get("cpu_share") or []
if len(cpu) != 2 or not all(c and 0 < c < 1.5 * o["threads_per_rank"] for c in cpu):
    bad.append(f"cpu_share {o.get('"'"'cpu_share'"'"')}")
for k in ("peak_rss_mib", "full_structure_peak_rss_mib"):
    if len(o.get(k) or []) != 2 or not all(x and x > 1 for x in o[k]):
        bad.append(f"{k} {o.get(k)}")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)' || fail=1
# a sampled job is not sampled again
"$src/tools/sample-run" "$tmp/k/t-sample.job" >/dev/null 2>"$tmp/err2"
[ $? = 1 ] && grep -q "already sampled" "$tmp/err2" || { echo "FAIL: resampling not refused"; fail=1; }
exit $fail

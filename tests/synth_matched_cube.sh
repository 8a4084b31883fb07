#!/usr/bin/env bash
# synth_matched_cube.sh - the matched generator's choices are recorded with its suites: a run
# on the built-in suite writes the target's tail, the low-cut and the check grid into each
# record's /records/source in the cube, and `records synth` writes them as attributes of the
# library; the former suite's options are accepted by both and recorded as given.
set -euo pipefail
bin=${ISW_BIN:?}
command -v h5dump >/dev/null || { echo "skip: no h5dump"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
job() { # name, extra [records] lines, [target] lines
  cat > "$tmp/$1.job" <<JOB
[job]
name = $1
[grid g]
C = 50
K = 200
h1h0 = 1.0/0.8
mu0 = 0.1
r = 0.01
[records]
source = synth
model = matched
count = 3
seed = 2
$2
[target]
$3
[levels]
pga = 0.2
JOB
  "$bin" run "$tmp/$1.job" -o "$tmp/$1.h5" --quiet --threads 1 || { echo "FAIL: $1: run"; exit 1; }
  h5dump -d /records/source "$tmp/$1.h5" > "$tmp/$1.src"
}
job new "" ""
grep -q 'synth:model=matched,seed=2,count=3,beyond_6s=constant_sd,peak=sub-steps,lowcut=0.05,check_periods=391:0' "$tmp/new.src" ||
  { echo "FAIL: default choices not in /records/source:"; cat "$tmp/new.src"; exit 1; }
job old $'lowcut = 0\ncheck_periods = 0' "beyond_6s = extend"
grep -q 'synth:model=matched,seed=2,count=3,beyond_6s=extend,peak=sub-steps,lowcut=0,check_periods=0:2' "$tmp/old.src" ||
  { echo "FAIL: the former suite's choices not in /records/source:"; cat "$tmp/old.src"; exit 1; }

"$bin" records synth --model matched --count 3 --seed 2 -o "$tmp/lib.h5" 2>/dev/null || { echo "FAIL: synth"; exit 1; }
for a in target_tail lowcut_hz check_periods; do
  h5dump -a "/$a" "$tmp/lib.h5" > "$tmp/$a.txt" || { echo "FAIL: no attribute $a"; exit 1; }
done
grep -q '"constant_sd"' "$tmp/target_tail.txt" || { echo "FAIL: target_tail"; cat "$tmp/target_tail.txt"; exit 1; }
grep -q '0.05' "$tmp/lowcut_hz.txt" || { echo "FAIL: lowcut_hz"; exit 1; }
grep -q '391' "$tmp/check_periods.txt" || { echo "FAIL: check_periods"; exit 1; }
# bad values are refused with the option named
"$bin" records synth --model matched --count 3 --lowcut 0.5 -o "$tmp/x.h5" 2>"$tmp/err" && { echo "FAIL: --lowcut 0.5 accepted"; exit 1; }
grep -q -- "--lowcut 0.5" "$tmp/err" || { echo "FAIL: message"; cat "$tmp/err"; exit 1; }
"$bin" records synth --model matched --count 3 --check-periods 1 -o "$tmp/x.h5" 2>"$tmp/err" && { echo "FAIL: --check-periods 1 accepted"; exit 1; }
grep -q -- "--check-periods 1" "$tmp/err" || { echo "FAIL: message"; cat "$tmp/err"; exit 1; }
echo "synth_matched_cube: the tail, low-cut and check grid are recorded in the cube and the library"

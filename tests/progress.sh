#!/usr/bin/env bash
# progress.sh - the progress of long commands on stderr: `records synth` (matched) and `check`
# print throttled lines with an ETA on a terminal (rewritten in place), a final line per task
# off a terminal when --progress asks, and nothing off a terminal by default or with
# --no-progress.
set -euo pipefail
bin=${ISW_BIN:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Off a terminal, asked: the end line of each task, with the time it took.
"$bin" --progress records synth --model matched --count 2 -o "$tmp/a.h5" 2> "$tmp/e1" ||
  fail "synth: $(cat "$tmp/e1")"
grep -Eq '^isosweep: matching records to the target: 2/2 \(100 %\), [0-9]+s$' "$tmp/e1" ||
  fail "no progress line with --progress: $(cat "$tmp/e1")"
# Off a terminal by default, and with --no-progress: none.
"$bin" records synth --model matched --count 2 -o "$tmp/b.h5" 2> "$tmp/e2"
"$bin" --no-progress records synth --model matched --count 2 -o "$tmp/c.h5" 2> "$tmp/e3"
! grep -q 'matching records' "$tmp/e2" "$tmp/e3" || fail "progress off a terminal unasked"

cat > "$tmp/j.job" <<'JOB'
[grid g]
C = 0, 50
K = 100
h1h0 = 1.0/0.8
mu0 = 0.02
r = 0.01
[records]
source = synth
count = 3
[levels]
pga = 0.2, 0.5
JOB
"$bin" --progress check "$tmp/j.job" > /dev/null 2> "$tmp/e4" || fail "check: $(cat "$tmp/e4")"
grep -Eq '^isosweep: timing a sample of the work items: ([0-9]+)/\1 \(100 %\)' "$tmp/e4" ||
  fail "check: no progress line: $(cat "$tmp/e4")"

# On a terminal (script(1) gives the command one): lines rewritten in place, with an ETA, and
# the end line; only when the task lasted past the first interval (0.5 s).
if ! command -v script > /dev/null; then echo "terminal case skipped: no script(1)"; echo ok; exit 0; fi
t0=$(date +%s.%N)
script -qec "'$bin' records synth --model matched --count 4 -o '$tmp/d.h5'" /dev/null > "$tmp/tty" ||
  fail "synth on a terminal: $(cat "$tmp/tty")"
wall=$(echo "$(date +%s.%N) - $t0" | bc)
if grep -q 'matching records to the target: 4/4 (100 %)' "$tmp/tty"; then
  grep -q $'\risosweep: matching records to the target: [0-3]/4 ([0-9]* %), [0-9]*s, ETA ' "$tmp/tty" ||
    fail "terminal: no in-place line with an ETA: $(od -c "$tmp/tty" | head)"
  echo "terminal: $(grep -o $'\r' "$tmp/tty" | wc -l) in-place lines in ${wall} s"
elif [ "$(echo "$wall > 2" | bc)" = 1 ]; then
  fail "terminal: no progress in a ${wall} s synth: $(cat "$tmp/tty")"
else
  echo "terminal case skipped: the synth took ${wall} s, under the first interval"
fi
echo ok

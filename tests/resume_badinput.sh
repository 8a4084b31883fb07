#!/usr/bin/env bash
# resume_badinput.sh - bad input everywhere: a table of malformed job files and
# records run through `isosweep run`, each asserting the exit code, the message (file:line and
# what) and that nothing at all appears at the output path (no OUT.h5, journal or .tmp).
set -uo pipefail
bin=${ISW_BIN:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
mkdir recs
fails=0 n=0
base='[job]
name = bad
[grid g]
C = 0
K = 100
h1h0 = 0.5/0.4
mu0 = 0.01
r = 0
[records]
source = synth
count = 2
seed = 1
[levels]
pga = 0.1, 0.2'
files='[job]
name = bad
[grid g]
C = 0
K = 100
h1h0 = 0.5/0.4
mu0 = 0.01
r = 0
[records]
source = files
path = recs
[levels]
pga = 0.1, 0.2'
hdr='PEER NGA STRONG MOTION DATABASE RECORD
test
ACCELERATION TIME SERIES IN UNITS OF G'
check() { # NAME RC PATTERN JOBFILE
  n=$((n + 1))
  local rc=0
  "$bin" run "$4" -o out.h5 --quiet 2>err || rc=$?
  if [ "$rc" != "$2" ] || ! grep -qF -- "$3" err; then
    echo "FAIL $1: exit $rc (want $2), message: $(cat err) (want: $3)"; fails=$((fails + 1))
  fi
  if ls out.h5* >/dev/null 2>&1; then
    echo "FAIL $1: wrote $(ls out.h5*)"; fails=$((fails + 1)); rm -f out.h5*
  fi
}
job() { # NAME RC PATTERN TEXT
  printf '%s\n' "$4" >b.job
  check "$1" "$2" "$3" b.job
}
rec() { # NAME RC PATTERN FILE TEXT
  rm -f recs/*
  printf '%s\n' "$5" >"recs/$4"
  printf '%s\n' "$files" >f.job
  check "$1" "$2" "$3" f.job
}

# Job files: every class of parser error.
job unknown-key 1 "b.job:13: [records] key 'colour': unknown key" "${base/seed = 1/seed = 1
colour = red}"
job unknown-section 1 "b.job:15: unknown section [extra]" "$base
[extra]
a = 1"
job duplicate-key 1 "b.job:6: [grid g] key 'K': duplicate key (first at line 5)" "${base/K = 100/K = 100
K = 200}"
job mass-zero 1 "b.job:3: [job] key 'mass': 0 is outside (0, 1e+09]" "${base/name = bad/name = bad
mass = 0}"
job K-negative 1 "b.job:5: [grid g] key 'K': K = -1 must be >= 0" "${base/K = 100/K = -1}"
job C-negative 1 "b.job:4: [grid g] key 'C': C = -5 must be >= 0" "${base/C = 0/C = -5}"
job h1-zero 1 "b.job:6: [grid g] key 'h1h0': pair '0/0.4': h1 must be > 0" "${base/h1h0 = 0.5\/0.4/h1h0 = 0\/0.4}"
job mu-negative 1 "b.job:7: [grid g] key 'mu0': mu0 = -0.01 must be >= 0" "${base/mu0 = 0.01/mu0 = -0.01}"
job empty-grid 1 "b.job:4: [grid g] key 'C': empty list" "${base/C = 0/C =}"
job not-a-number 1 "b.job:5: [grid g] key 'K': 'abc' is not a number" "${base/K = 100/K = abc}"
job levels-decrease 1 "b.job:14: [levels] key 'pga': levels must increase" "${base/pga = 0.1, 0.2/pga = 0.2, 0.1}"
job level-negative 1 "b.job:14: [levels] key 'pga': level = -0.1 must be > 0" "${base/pga = 0.1, 0.2/pga = -0.1}"
job bad-range 1 "b.job:14: [levels] key 'pga': range '0.1:0.05:0.01': stop is below start" "${base/pga = 0.1, 0.2/pga = 0.1:0.05:0.01}"
job no-records 1 "b.job:1: missing section [records]" "${base/\[records\]*seed = 1/}"
job bad-source 1 "b.job:10: [records] key 'source': 'magic' is not one of" "${base/source = synth/source = magic}"
job count-zero 1 "b.job:11: [records] key 'count': 0 is outside [1, 100000]" "${base/count = 2/count = 0}"
job checkpoint-negative 1 "b.job:16: [output] key 'checkpoint_interval': -1 is outside" "$base
[output]
checkpoint_interval = -1"
job checkpoint-zero 1 "[output] key 'checkpoint_interval': 0 is outside" "$base
[output]
checkpoint_interval = 0"
job bad-bool 1 "b.job:16: [output] key 'peaks': 'maybe' is not one of" "$base
[output]
peaks = maybe"
job syntax 1 "b.job:5: syntax error: expected '[section]' or 'key = value', got 'K 100'" "${base/K = 100/K 100}"
job key-outside-grid 1 "b.job:4: [job] key 'C': unknown key" "${base//\[grid g\]/}"
job empty-file 1 "b.job" ""
check missing-job 1 "nonexist.job: No such file or directory" nonexist.job

# Records: every class of reader error, through a files source.
rec at2-dt-zero 1 "recs/a.AT2:4: DT 0 must be > 0" a.AT2 "$hdr
NPTS=    3, DT=   .0000 SEC
 0.1 0.2 0.3"
rec at2-non-numeric 1 "recs/a.AT2:5: non-numeric token 'abc'" a.AT2 "$hdr
NPTS=    3, DT=   .0100 SEC
 0.1 abc 0.3"
rec at2-too-few 1 "recs/a.AT2:5: only 3 values, NPTS=5" a.AT2 "$hdr
NPTS=    5, DT=   .0100 SEC
 0.1 0.2 0.3"
rec at2-too-many 1 "recs/a.AT2:5: more values than NPTS=2" a.AT2 "$hdr
NPTS=    2, DT=   .0100 SEC
 0.1 0.2 0.3"
rec at2-no-header 1 "recs/a.AT2:1: not a ground-motion record" a.AT2 "$hdr"
rec at2-nan 1 "recs/a.AT2:5: non-finite value 'nan'" a.AT2 "$hdr
NPTS=    3, DT=   .0100 SEC
 0.1 nan 0.3"
rec empty-record 1 "recs/a.AT2:1: empty file: no samples" a.AT2 ""
rec binary 1 "recs/a.txt:1: not a ground-motion record" a.txt "$(printf '\001\002\003\377')"
rm -f recs/*
printf '%s\n' "$files" >f.job
check empty-dir 1 "f.job: [records]: recs: no record files" f.job
rmdir recs
check missing-dir 1 "f.job: [records]: recs: No such file or directory" f.job

# The output side: a missing output directory is refused before any work.
printf '%s\n' "$base" >b.job
rc=0; "$bin" run b.job -o "$tmp/nodir/out.h5" --quiet 2>err || rc=$?
n=$((n + 1))
{ [ "$rc" = 1 ] && [ ! -e "$tmp/nodir" ]; } || { echo "FAIL missing output dir: $rc $(cat err)"; fails=$((fails + 1)); }

echo "resume_badinput: $n cases, $fails failed"
[ "$fails" = 0 ]

#!/usr/bin/env bash
# check_cli.sh - `isosweep check`: the shipped jobs validate with the expected sizes, a broken job
# fails with exit 1 and "file:line: [section] key", usage errors exit 2. The FEMA job is checked
# against the real records when ../shared has them (it is relative to the repository's jobs/).
set -u
bin=${ISW_BIN:?}
src=${ISW_SOURCE_DIR:?}
shared=${ISW_SHARED_DIR:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # expect NAME WANT GOT
  if [ "$2" != "$3" ]; then echo "FAIL: $1: want '$2', got '$3'"; fail=1; fi
}
field() { # field JSONFILE KEY -> the number after "KEY":
  sed -n "s/.*\"$2\": \([0-9a-z]*\).*/\1/p" "$1"
}

for j in paper-table3:7920:100:15840000 paper-figures:136:100:272000 \
         paper-section7:6:100:12000 demo:292:40:233600; do
  IFS=: read -r name cases levels analyses <<<"$j"
  opt=--no-estimate
  [ "$name" = demo ] && opt=  # one job with the calibration (it generates the records)
  "$bin" check --json $opt "$src/jobs/$name.job" >"$tmp/out.json" 2>"$tmp/err"
  expect "$name exit" 0 $?
  if [ "$name" = demo ]; then
    est=$(sed -n 's/.*"estimated_s": \([0-9.]*\).*/\1/p' "$tmp/out.json")
    awk -v e="$est" 'BEGIN { exit !(e > 0.5 && e < 3600) }' || {
      echo "FAIL: demo estimate '$est' s is not a plausible run time"; fail=1; }
  fi
  expect "$name cases" "$cases" "$(field "$tmp/out.json" cases)"
  expect "$name levels" "$levels" "$(field "$tmp/out.json" levels)"
  expect "$name analyses" "$analyses" "$(field "$tmp/out.json" analyses)"
done

# The FEMA job in the real layout: the repository next to shared/.
if [ -n "$shared" ] && [ -d "$shared/ground-motions/fema-p695-far-field" ]; then
  mkdir -p "$tmp/root/repo"
  cp -r "$src/jobs" "$tmp/root/repo/jobs"
  ln -s "$(cd "$shared" && pwd)" "$tmp/root/shared"
  "$bin" check --json "$tmp/root/repo/jobs/fema-p695.job" >"$tmp/out.json" 2>"$tmp/err"
  expect "fema exit" 0 $?
  expect "fema records" 44 "$(field "$tmp/out.json" records)"
  expect "fema cases" 7920 "$(field "$tmp/out.json" cases)"
else
  echo "note: no FEMA records under '$shared': fema-p695.job not checked"
fi

printf '[grid a]\nC = 0\nK = 100\nkk = 1\n' >"$tmp/bad.job"
"$bin" check "$tmp/bad.job" >"$tmp/out" 2>"$tmp/err"
expect "bad job exit" 1 $?
grep -q "isosweep: check: $tmp/bad.job:4: \[grid a\] key 'kk': unknown key" "$tmp/err" ||
  { echo "FAIL: bad job message: $(cat "$tmp/err")"; fail=1; }
[ -s "$tmp/out" ] && { echo "FAIL: output on stdout for a bad job"; fail=1; }

# a sampled job says so (text and JSON)
{ printf '[job]\nname = sampled\ncase_stride = 7\ncase_offset = 3\n'
  printf '[grid g]\nC = 0, 50\nK = 100, 200\nh1h0 = 1.0/0.8\nmu0 = 0.02\nr = 0, 0.01, 0.02, 0.04, 0.1\n'
  printf '[records]\nsource = synth\ncount = 2\n[levels]\npga = 0.5\n'; } >"$tmp/sampled.job"
"$bin" check --no-estimate "$tmp/sampled.job" >"$tmp/out" 2>"$tmp/err"
expect "sampled job exit" 0 $?
grep -q "^cases     3 (a sample: 1 case in 7 of the 20, from position 3)" "$tmp/out" ||
  { echo "FAIL: sampled job text: $(cat "$tmp/out")"; fail=1; }
"$bin" check --no-estimate --json "$tmp/sampled.job" >"$tmp/out" 2>"$tmp/err"
/usr/bin/python3 -c 'import json, sys; d = json.load(open(sys.argv[1]))
assert (d["cases"], d["case_stride"], d["case_offset"], d["cases_full"]) == (3, 7, 3, 20), d' \
  "$tmp/out" || { echo "FAIL: sampled job JSON"; fail=1; }

"$bin" check /nonexistent.job >/dev/null 2>&1
expect "missing job exit" 1 $?
"$bin" check >/dev/null 2>&1
expect "no job exit" 2 $?
"$bin" check --bogus x >/dev/null 2>&1
expect "bad option exit" 2 $?
"$bin" check --help >"$tmp/out"
expect "help exit" 0 $?
grep -q "usage: isosweep check" "$tmp/out" || { echo "FAIL: help text"; fail=1; }
exit $fail

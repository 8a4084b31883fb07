#!/usr/bin/env bash
# slurm_submit.sh - slurm/submit without a Slurm: --dry-run prints a complete script (every
# placeholder filled, valid bash, the sizes and signal asked for) and writes nothing; usage
# errors exit 2 with a message naming the problem; a real submit (through a stand-in sbatch)
# writes the script, runs sbatch in the output directory and prints the job ID.
set -euo pipefail
src=${ISW_SOURCE_DIR:?}
bin=${ISW_BIN:?}
sub=$src/slurm/submit
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
job=$src/jobs/demo.job

"$sub" "$job" -o "$tmp/a.h5" --isosweep "$bin" -N 2 -n 8 -c 4 -t 2:30:00 -p big -g 300 \
  --self-requeue --sbatch-arg=--account=abc --dry-run > "$tmp/s" || fail "dry run failed"
! grep -nE '@[A-Z_]+@' "$tmp/s" || fail "unfilled placeholders"
bash -n "$tmp/s" || fail "the script is not valid bash"
for want in '#SBATCH --nodes=2' '#SBATCH --ntasks=8' '#SBATCH --cpus-per-task=4' \
            '#SBATCH --time=2:30:00' '#SBATCH --signal=B:USR1@300' '#SBATCH --requeue' \
            '#SBATCH --partition=big' '#SBATCH --account=abc' "#SBATCH --output=$tmp/a.log" \
            "out='$tmp/a.h5'" "job='$job'" 'self_requeue=1' 'launcher=auto'; do
  grep -qxF -- "$want" <(sed 's/ *$//' "$tmp/s") || fail "no line '$want'"
done
# Every #SBATCH line comes before the first command (sbatch stops reading them there).
awk '/^#SBATCH/ { if (cmd) bad = 1 } /^[^#]/ && NF { cmd = 1 } END { exit bad }' "$tmp/s" ||
  fail "an #SBATCH line after a command"
[ -z "$(ls "$tmp" | grep -v '^s$')" ] || fail "--dry-run wrote files: $(ls "$tmp")"
# Defaults: 1 node, 1 task, 1 thread, 1 h, grace 120, no partition line.
"$sub" "$job" -o "$tmp/b.h5" --isosweep "$bin" --dry-run > "$tmp/d"
grep -q '^#SBATCH --ntasks=1$' "$tmp/d" && grep -q '^#SBATCH --signal=B:USR1@120$' "$tmp/d" &&
  ! grep -q -- '--partition' "$tmp/d" || fail "defaults"
"$sub" --help | grep -q "usage: slurm/submit JOB -o OUT.h5" || fail "--help"

bad() { # EXPECTED-TEXT ARGS...: exit 2 and the text on stderr
  local want=$1 rc=0
  shift
  "$sub" "$@" --dry-run > /dev/null 2> "$tmp/err" || rc=$?
  [ $rc = 2 ] && grep -qF -- "$want" "$tmp/err" || { cat "$tmp/err"; fail "'$*': exit $rc"; }
}
bad "missing the job file"
bad "missing -o OUT.h5" "$job"
bad "does not exist" "$tmp/nope.job" -o "$tmp/x.h5"
bad "--tasks '0'" "$job" -o "$tmp/x.h5" -n 0
bad "--threads 'x'" "$job" -o "$tmp/x.h5" -c x
bad "fewer than --nodes" "$job" -o "$tmp/x.h5" -N 3 -n 2
bad "not a Slurm time" "$job" -o "$tmp/x.h5" -t 1h
bad "under a minute" "$job" -o "$tmp/x.h5" -t 0:30
bad "not shorter than the time limit" "$job" -o "$tmp/x.h5" -t 2 -g 120
bad "--grace '5'" "$job" -o "$tmp/x.h5" -g 5
bad "--launcher 'foo'" "$job" -o "$tmp/x.h5" --launcher foo
bad "--partition 'a b'" "$job" -o "$tmp/x.h5" -p "a b"
bad "end in .h5" "$job" -o "$tmp/x.cube"
bad "not writable" "$job" -o "$tmp/no/dir/x.h5"
bad "unknown option '--bogus'" "$job" -o "$tmp/x.h5" --bogus
bad "no isosweep binary" "$job" -o "$tmp/x.h5" --isosweep "$tmp/nothing"
bad "one option starting with -" "$job" -o "$tmp/x.h5" --sbatch-arg=account
# A real submit through a stand-in sbatch: the script is written, submitted from the output
# directory, and the job ID printed; a failing sbatch exits 1.
mkdir "$tmp/bin"
cat > "$tmp/bin/sbatch" <<'SB'
#!/bin/sh
[ "$1" = --parsable ] && [ -x "$2" ] || exit 9
pwd > "$ISW_FAKE_SBATCH_LOG"; cp "$2" "$ISW_FAKE_SBATCH_LOG.script"
[ -n "${ISW_FAKE_SBATCH_FAIL:-}" ] && { echo "sbatch: error: no" >&2; exit 1; }
echo "4242;cluster"
SB
chmod +x "$tmp/bin/sbatch"
export ISW_FAKE_SBATCH_LOG=$tmp/sbatch.log
mkdir "$tmp/out"
id=$(cd / && PATH=$tmp/bin:$PATH "$sub" "$job" -o "$tmp/out/c.h5" --isosweep "$bin" -n 2 2>/dev/null) ||
  fail "submit through the stand-in sbatch"
[ "$id" = 4242 ] || fail "printed '$id', not the job ID"
[ "$(cat "$tmp/sbatch.log")" = "$tmp/out" ] || fail "sbatch ran in $(cat "$tmp/sbatch.log")"
cmp -s "$tmp/out/c.sbatch" "$tmp/sbatch.log.script" || fail "submitted another script"
grep -q '^#SBATCH --ntasks=2$' "$tmp/out/c.sbatch" || fail "the written script"
rc=0
ISW_FAKE_SBATCH_FAIL=1 PATH=$tmp/bin:$PATH "$sub" "$job" -o "$tmp/out/d.h5" --isosweep "$bin" \
  > /dev/null 2> "$tmp/err" || rc=$?
[ $rc = 1 ] && grep -q "sbatch .* failed" "$tmp/err" || { cat "$tmp/err"; fail "failing sbatch: exit $rc"; }
echo "slurm_submit: ok"

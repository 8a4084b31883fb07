#!/usr/bin/env bash
# install.sh BUILD_DIR - `cmake --install` into a temporary prefix puts the binary, the man page,
# the docs, the example jobs and the plotting tools, and no headers or libraries; `man -l`
# renders the page without warnings and it covers every command; the installed binary runs a
# small job and its `report`, which finds the installed plotting tool (from a folder with no
# source tree in sight, with no ISW_PLOT_TOOL), writes the plots and the page.
set -euo pipefail
build=${1:?build dir}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
p=$tmp/prefix
cmake --install "$build" --prefix "$p" > "$tmp/install.log" || fail "cmake --install: $(cat "$tmp/install.log")"

for f in bin/isosweep share/man/man1/isosweep.1 share/doc/isosweep/README.md \
         share/doc/isosweep/docs/job-format.md share/doc/isosweep/docs/cube-format.md \
         share/isosweep/jobs/demo.job share/isosweep/isw_plot.py share/isosweep/plot_spectra.py; do
  [ -e "$p/$f" ] || fail "not installed: $f"
done
[ -x "$p/share/isosweep/isw_plot.py" ] || fail "isw_plot.py is not executable"
[ ! -e "$p/include" ] && [ ! -e "$p/lib" ] || fail "headers or libraries installed: $(ls "$p")"
echo "installed: $(cd "$p" && find . -type f | wc -l) files"

# The man page: renders, no roff warnings, one section per command of `isosweep help`.
if command -v man > /dev/null && command -v groff > /dev/null; then
  warn=$(groff -man -ww -z -Tutf8 "$p/share/man/man1/isosweep.1" 2>&1) || fail "groff: $warn"
  [ -z "$warn" ] || fail "roff warnings: $warn"
  MANWIDTH=100 man -l "$p/share/man/man1/isosweep.1" > "$tmp/man.txt" 2> "$tmp/man.err" ||
    fail "man -l: $(cat "$tmp/man.err")"
  [ ! -s "$tmp/man.err" ] || fail "man -l warns: $(cat "$tmp/man.err")"
  for c in $("$p/bin/isosweep" help | awk '/^commands:/ {on=1; next} on && /^  [a-z]/ {print $1}'); do
    [ "$c" = help ] && continue
    grep -q "^   $c\$" "$tmp/man.txt" || fail "man page: no section for $c"
  done
  grep -q "^   records synth\$" "$tmp/man.txt" || fail "man page: no records synth"
  grep -q -- "--threads N" "$tmp/man.txt" || fail "man page: run's options missing"
  echo "man page: $(wc -l < "$tmp/man.txt") lines rendered"
else
  echo "man page: skipped (no man or groff)"
fi

# The installed binary: a small job, then its report.
if ! $py -c 'import h5py, numpy, matplotlib' 2>/dev/null; then
  echo "skip: /usr/bin/python3 lacks h5py, numpy or matplotlib (the report)"; exit 77
fi
mkdir "$tmp/work"
cd "$tmp/work"
cat > small.job <<'JOB'
[grid g]
C = 0, 50
K = 100, 200
h1h0 = 1.0/0.8
mu0 = 0.02
r = 0.01
[records]
source = synth
count = 4
[levels]
pga = 0.2, 0.5, 0.8
JOB
env -u ISW_PLOT_TOOL "$p/bin/isosweep" run small.job -o small.h5 --quiet --threads 1 ||
  fail "installed run"
env -u ISW_PLOT_TOOL "$p/bin/isosweep" fragility small.h5 > /dev/null || fail "installed fragility"
env -u ISW_PLOT_TOOL "$p/bin/isosweep" report small.h5 rep > report.out 2> report.err ||
  fail "installed report: $(cat report.err)"
used=$(awk 'NR == 2 {print $3}' rep/plots.txt)
[ "$(realpath "$used")" = "$(realpath "$p/share/isosweep/isw_plot.py")" ] ||
  fail "report did not use the installed tool: $(head -2 rep/plots.txt)"
n=0
for f in rep/*.png; do
  head -c 8 "$f" | od -An -c | grep -q 'P   N   G' || fail "$f is not a PNG"
  n=$((n + 1))
done
[ "$n" -ge 3 ] && [ -s rep/index.html ] || fail "report wrote $n plots"
echo "installed report: $n plots and index.html"

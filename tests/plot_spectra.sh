#!/bin/bash
# tools/plot_spectra.py renders headless (Agg) a valid PNG of sensible size from isosweep's JSON.
set -u
: "${ISW_BIN:?}" "${ISW_SOURCE_DIR:?}"
PY=/usr/bin/python3
$PY -c "import matplotlib" 2>/dev/null || { echo "skip: python3-matplotlib is not installed"; exit 77; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$ISW_BIN" records synth --count 4 --seed 3 -o "$T/lib.h5" 2>/dev/null || { echo "FAIL: synth"; exit 1; }
"$ISW_BIN" records scale --records "$T/lib.h5" --json --plot-periods 0.05:10:120log > "$T/s.json" || { echo "FAIL: scale"; exit 1; }
"$ISW_BIN" records scale --records "$T/lib.h5" --tail linear --json --plot-periods 0.05:15:60log > "$T/l.json" || { echo "FAIL: scale (linear tail)"; exit 1; }
P="$ISW_SOURCE_DIR/tools/plot_spectra.py"
env -u DISPLAY MPLBACKEND=Agg $PY "$P" "$T/s.json" -o "$T/fig.png" || { echo "FAIL: plot"; exit 1; }
# the README's form: the PNG as the second positional argument
env -u DISPLAY MPLBACKEND=Agg $PY "$P" "$T/s.json" "$T/pos.png" || { echo "FAIL: plot, positional PNG"; exit 1; }
cmp -s "$T/fig.png" "$T/pos.png" || { echo "FAIL: positional and -o PNGs differ"; exit 1; }
# two suites' median Sd(T) side by side
env -u DISPLAY MPLBACKEND=Agg $PY "$P" "$T/s.json" --compare "$T/l.json" --label a --label b "$T/sd.png" || { echo "FAIL: plot --compare"; exit 1; }
$PY "$P" "$T/s.json" 2>/dev/null && { echo "FAIL: no PNG given, yet accepted"; exit 1; }
$PY "$P" "$T/s.json" "$T/x.png" -o "$T/y.png" 2>/dev/null && { echo "FAIL: two PNGs accepted"; exit 1; }
for png in "$T/fig.png" "$T/sd.png"; do
$PY - "$png" <<'PYEOF'
import os, struct, sys
p = sys.argv[1]
b = open(p, "rb").read()
if b[:8] != b"\x89PNG\r\n\x1a\n": sys.exit("FAIL: not a PNG")
if b[12:16] != b"IHDR": sys.exit("FAIL: no IHDR")
w, h = struct.unpack(">II", b[16:24])
size = os.path.getsize(p)
print("plot_spectra: %d x %d px, %d bytes" % (w, h, size))
if not (800 <= w <= 4000 and 500 <= h <= 4000): sys.exit("FAIL: dimensions %dx%d" % (w, h))
if size < 10000: sys.exit("FAIL: %d bytes is too small for a figure" % size)
PYEOF
[ $? -eq 0 ] || exit 1
done

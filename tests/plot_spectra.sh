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
env -u DISPLAY MPLBACKEND=Agg $PY "$ISW_SOURCE_DIR/tools/plot_spectra.py" "$T/s.json" -o "$T/fig.png" || { echo "FAIL: plot"; exit 1; }
$PY - "$T/fig.png" <<'PYEOF'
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

#!/usr/bin/env bash
# kernel_new_measure.sh CC - a response measure added to schema.h's ISW_MEASURE_LIST (and its
# isw_result field) must not compile in the kernel or the reference until they compute it:
# their measures are tracked by hand, and a new row left out of the SIMD commits would be
# silently wrong. The headers as they are compile (the control); with a row "vel" added,
# kernel.c fails at every place its KERNEL_MEASURES comment names and reference.c at its own.
set -u
cc=${1:?compiler}
src=${ISW_SOURCE_DIR:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
flags=(-std=c11 -fsyntax-only -fopenmp-simd -I"$tmp/inc" -I"$src/include")
mkdir -p "$tmp/inc/isosweep"
for f in kernel reference; do
  "$cc" "${flags[@]}" "$src/src/core/$f.c" 2>"$tmp/$f.ctl" ||
    { echo "FAIL: $f.c does not compile as it is:"; cat "$tmp/$f.ctl"; fail=1; }
done
cp "$src/include/isosweep/schema.h" "$src/include/isosweep/kernel.h" "$tmp/inc/isosweep/"
# (a copy of the RESID row under another id, key and field: right for any number of columns)
sed -i 's|^\(    \)X(RESID, "resid", "residual", "m", residual_m\(.*\))$|&                    \\\n\1X(VEL, "vel", "velocity", "m/s", peak_vel_mps\2)|' \
  "$tmp/inc/isosweep/schema.h"
sed -i 's|^\(    double residual_m;.*\)$|\1\n    double peak_vel_mps;|' "$tmp/inc/isosweep/kernel.h"
grep -q 'X(VEL' "$tmp/inc/isosweep/schema.h" && grep -q peak_vel_mps "$tmp/inc/isosweep/kernel.h" ||
  { echo "FAIL: could not add the row (schema.h's RESID row or kernel.h's residual_m moved?)"; exit 1; }
for f in kernel reference; do
  if "$cc" "${flags[@]}" "$src/src/core/$f.c" 2>"$tmp/$f.err"; then
    echo "FAIL: $f.c compiles with a measure it does not compute"
    fail=1
  fi
done
# each place the kernel's comment names, and the reference's check
for place in lane vbatch vgroup vgroup_to_lane vgroup_from_lane vgroup_set \
  lanes_to_double lanes_to_float step_event_from at_rest_event step_paper slip_chunk kink_commit \
  break_lanes retire_at_rest "the batch" span_step rigid_result; do
  grep -q "kernel does not compute: extend ${place}" "$tmp/kernel.err" ||
    { echo "FAIL: kernel.c: no failure at ${place}"; fail=1; }
done
grep -q "the reference does not compute" "$tmp/reference.err" ||
  { echo "FAIL: reference.c: no failure at its check"; fail=1; }
[ $fail = 0 ] && echo "ok: a new measure fails to compile at $(grep -c 'static assertion failed' "$tmp/kernel.err") places in kernel.c and in reference.c"
exit $fail

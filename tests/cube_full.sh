#!/usr/bin/env bash
# cube_full.sh - a cube that cannot be written because the disk is full (the final flush fails)
# gives the error and exit status 1, no crash at exit, and leaves neither the cube nor its .tmp.
# Needs a small tmpfs (root); skipped otherwise.
set -uo pipefail
drv=${ISW_ENGINE_DRV:?}
tmp=$(mktemp -d)
mnt=$tmp/mnt
mkdir -p "$mnt"
if ! mount -t tmpfs -o size=16k tmpfs "$mnt" 2>/dev/null; then
    rm -rf "$tmp"
    echo "skip: cannot mount a tmpfs here (needs root)"
    exit 77
fi
trap 'umount "$mnt" 2>/dev/null; rm -rf "$tmp"' EXIT
rc=0
"$drv" "$mnt/cube.h5" --threads 2 >/dev/null 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] || { cat "$tmp/err"; echo "disk full at the cube: exit $rc, expected 1"; exit 1; }
grep -q "writing the cube failed" "$tmp/err" || { cat "$tmp/err"; echo "no message"; exit 1; }
[ -z "$(ls -A "$mnt")" ] || { ls -la "$mnt"; echo "disk full left files behind"; exit 1; }
echo "cube_full: ok"

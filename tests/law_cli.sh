#!/usr/bin/env bash
# law_cli.sh - simulate and forces select the friction law by --law NAME for every row of the
# law table (read from the program's own help, which is built from it): each runs, and agrees
# exactly with the form that infers the law from its parameter when that parameter selects
# it; an unknown law, and a parameter the chosen law does not use, are usage errors naming
# the option.
set -euo pipefail
bin=${ISW_BIN:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A decaying sine record (t s, acc g) strong enough to slide.
awk 'BEGIN{for(i=0;i<1500;i++){t=i*0.01; printf "%.2f %.6f\n", t, 0.3*sin(3.14159*t)*exp(-t/6)}}' > "$tmp/sine.txt"

# The law rows: "KEY PARAM" from the --law lines of the help ("KEY  NAME; takes [mu0, ]PARAM").
"$bin" forces --help | awk '/--law NAME/ {on = 1; next}
  on && /; takes / {key = $1; n = split($0, w, ", |takes "); print key, w[n]; next} on {exit}' > "$tmp/laws"
nlaws=$(wc -l < "$tmp/laws")
[ "$nlaws" -ge 2 ] || { cat "$tmp/laws"; fail "fewer than two laws in the help"; }

first_with() { awk -v p="$1" '$2 == p {print $1; exit}' "$tmp/laws"; }
val() { case $1 in vd) echo 0.003 ;; *) echo 0.02 ;; esac; }

while read -r key param; do
  v=$(val "$param")
  for cmd in simulate forces; do
    if [ $cmd = simulate ]; then args=(--record "$tmp/sine.txt" --scale 3 --json); else args=(--xmax 0.5 --n 11); fi
    "$bin" $cmd "${args[@]}" --law "$key" --$param "$v" > "$tmp/$cmd-$key.law" 2> "$tmp/err" ||
      { cat "$tmp/err"; fail "$cmd --law $key --$param $v"; }
    [ -s "$tmp/$cmd-$key.law" ] || fail "$cmd --law $key: no output"
    if [ "$(first_with "$param")" = "$key" ]; then
      "$bin" $cmd "${args[@]}" --$param "$v" > "$tmp/$cmd-$key.inf" 2> /dev/null
      cmp -s "$tmp/$cmd-$key.law" "$tmp/$cmd-$key.inf" ||
        { diff "$tmp/$cmd-$key.law" "$tmp/$cmd-$key.inf" | head; fail "$cmd --law $key differs from --$param alone"; }
    fi
  done
  # The law's name is case-insensitive.
  "$bin" forces --law "$(echo "$key" | tr a-z A-Z)" --$param "$v" --xmax 0.5 --n 11 > "$tmp/upper" 2> /dev/null ||
    fail "forces --law in capitals"
  cmp -s "$tmp/upper" "$tmp/forces-$key.law" || fail "--law $key in capitals differs"
  echo "law $key (--$param $v): simulate and forces agree"
done < "$tmp/laws"

# The laws' own friction laws differ: the forces of the first two laws are not the same curve.
set -- $(awk 'NR <= 2 {print $1}' "$tmp/laws")
! cmp -s "$tmp/forces-$1.law" "$tmp/forces-$2.law" || fail "laws $1 and $2 print the same forces"

usage() { # usage EXPECTED-MESSAGE ARGS...: exit 2 and the message on stderr
  local want=$1 rc=0; shift
  "$bin" "$@" > /dev/null 2> "$tmp/err" || rc=$?
  [ "$rc" = 2 ] && grep -qF -- "$want" "$tmp/err" || { cat "$tmp/err"; fail "'$*': exit $rc, want '$want'"; }
}
keys=$(awk '{print $1}' "$tmp/laws" | paste -sd, | sed 's/,/, /g')
usage "--law: 'coulomb' is not one of $keys" forces --law coulomb
usage "--law: 'coulomb' is not one of $keys" simulate --record "$tmp/sine.txt" --law coulomb
# A parameter owned by the second law given to the first, and the two laws' parameters together.
read -r k1 p1 < <(sed -n 1p "$tmp/laws")
read -r k2 p2 < <(sed -n 2p "$tmp/laws")
if [ "$p1" != "$p2" ]; then
  usage "--$p2: the friction law $k1 does not use it" forces --law "$k1" --$p2 0.003
  usage "--$p1: the friction law $k2 does not use it" simulate --record "$tmp/sine.txt" --law "$k2" --$p1 0.01
  usage "--$p1 and --$p2 belong to different friction laws" forces --$p2 0.003 --$p1 0.01
fi
echo "law_cli: ok ($nlaws laws)"

#!/usr/bin/env bash
# tests/fidelity/same_world.sh — flexode-fidelity runs the world flexode-tow
# runs (issue 9, item 4: both build the tow's scene with the scene builder).
# Oracle: for each tether model, fidelity's runs/<model>.csv columns t,
# tension (at the tug), length, tip1, tip2 and its runs/<model>_events.csv are
# byte for byte flexode-tow's timeseries.csv columns of the same names and
# its events.csv, same case, segments and modes (case 2 over 70 s: the
# panels break at 48 and 58 s, so the tips' nan after the breaks and the
# break events are compared too). Negative control: a tow with tether.ct
# 0.1 % stiffer (1559.558 N/m against case 2's 1558) gives a different
# tension column.
# Usage: same_world.sh FLEXODE-FIDELITY FLEXODE-TOW
set -u
FID="$1"; TOW="$2"; DUR=70
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
col() { awk -F, -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next } { print $c }' "$1"; }
"$FID" --case 2 --duration $DUR --lumped 10 --modal 3 --quiet --out "$T/fid" || { echo "FAIL flexode-fidelity"; exit 1; }
# not vacuous: both panels broke within the run, so the comparison covers the breaks
[ "$(grep -c panel_break "$T/fid/runs/spring_events.csv")" = 2 ] && col "$T/fid/runs/spring.csv" tip1 | grep -q nan \
  && { pass=$((pass+1)); echo "ok   both panels break within $DUR s (events and nan tips compared)"; } \
  || { fail=$((fail+1)); echo "FAIL the panels did not both break within $DUR s"; }
for m in spring:spring lumped_10:lumped modal_3:modal; do
  f=${m%%:*}; t=${m##*:}
  "$TOW" --case 2 --tether $t --set tether.segments=10 --set tether.modes=3 --duration $DUR --quiet --out "$T/$t" \
    || { fail=$((fail+1)); echo "FAIL flexode-tow $t"; continue; }
  ok=1
  for c in t tension length tip1 tip2; do
    [ -n "$(col "$T/fid/runs/$f.csv" $c)" ] && cmp -s <(col "$T/fid/runs/$f.csv" $c) <(col "$T/$t/timeseries.csv" $c) \
      || { ok=0; echo "  $f: column $c differs"; }
  done
  cmp -s "$T/fid/runs/${f}_events.csv" "$T/$t/events.csv" || { ok=0; echo "  $f: events differ"; }
  [ $ok = 1 ] && { pass=$((pass+1)); echo "ok   $f: t, tension, length, tip1, tip2 and events = flexode-tow --tether $t"; } \
              || { fail=$((fail+1)); echo "FAIL $f"; }
done
"$TOW" --case 2 --tether spring --set tether.ct=1559.558 --duration $DUR --quiet --out "$T/ctl"
cmp -s <(col "$T/fid/runs/spring.csv" tension) <(col "$T/ctl/timeseries.csv" tension) \
  && { fail=$((fail+1)); echo "FAIL negative control: ct + 0.1 % gave the same tension"; } \
  || { pass=$((pass+1)); echo "ok   negative control: ct + 0.1 % changes the tension column"; }
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

#!/usr/bin/env bash
# tests/scenes/roundtrip.sh — the scene file round trip (issue 9): read ->
# write -> read -> write gives the same bytes, and run.cfg reproduces the run
# byte for byte (timeseries.csv, events.csv). The first run changes keys with
# --set, among them numbers that 6 digits would not carry (run.cfg must hold
# 17 significant digits); a negative control checks that those changes show.
# Usage: roundtrip.sh FLEXODE-RUN [SCENE SET=VALUE 'LINE IN run.cfg']...
# (SET: a key with 16 significant digits; LINE: how run.cfg must write it)
set -u
RUN="$1"; shift
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0; k=0
check() { if eval "$2"; then pass=$((pass+1)); echo "ok   $1"; else fail=$((fail+1)); echo "FAIL $1"; fi; }
while [ $# -ge 3 ]; do
  s="$1"; set1="$2"; line="$3"; shift 3
  k=$((k+1)); a="$T/a$k"; b="$T/b$k"; c="$T/c$k"
  "$RUN" "$s" --quiet --duration 3 --set run.sample_dt=0.1234567891234567 --set "$set1" --out "$a"
  "$RUN" "$a/run.cfg" --quiet --out "$b"
  "$RUN" "$b/run.cfg" --quiet --out "$c"
  n=$(basename "$s")
  check "$n: run.cfg read -> write -> read -> write: same bytes" "cmp -s '$b/run.cfg' '$c/run.cfg' && cmp -s '$a/run.cfg' '$b/run.cfg'"
  check "$n: run.cfg reproduces timeseries.csv and events.csv" "cmp -s '$a/timeseries.csv' '$b/timeseries.csv' && cmp -s '$a/events.csv' '$b/events.csv'"
  check "$n: run.cfg keeps 17 digits of the --set values" "grep -qF '$line' '$a/run.cfg' && grep -q 'sample_dt = 0.1234567891234567' '$a/run.cfg'"
  "$RUN" "$s" --quiet --duration 3 --set run.sample_dt=0.1234567891234567 --out "$T/ctl$k"
  check "$n: negative control: without the ${set1%%=*} change the bytes differ" "! cmp -s '$a/timeseries.csv' '$T/ctl$k/timeseries.csv'"
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

#!/usr/bin/env bash
# tests/scenes/identity.sh — a shipped scene through flexode-run writes the
# bytes its scenario front-end writes (issue 9, item 4): for tow cases 1-3
# and each tether model, scenarios/scenes/tow_caseN.cfg run by flexode-run
# against flexode-tow --case N, same build. timeseries.csv and events.csv must
# be identical; summary.json identical except the parameters block (flat keys
# against the scene), "case" (a flat key) and the wall-clock figures.
# Usage: identity.sh FLEXODE-RUN FLEXODE-TOW SCENES_DIR [DURATION]
set -u
RUN="$1"; TOW="$2"; SCENES="$3"; DUR="${4:-20}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
strip() { jq -S 'del(.parameters, .case, .wall_s, .real_time_factor)' "$1"; }
for c in 1 2 3; do
  for m in spring lumped modal; do
    a="$T/run-$c-$m"; b="$T/tow-$c-$m"
    "$RUN" "$SCENES/tow_case$c.cfg" --quiet --duration "$DUR" --set tethers.main.model=$m --out "$a" || { fail=$((fail+1)); echo "FAIL flexode-run case $c $m"; continue; }
    "$TOW" --quiet --case $c --tether $m --duration "$DUR" --out "$b" || { fail=$((fail+1)); echo "FAIL flexode-tow case $c $m"; continue; }
    ok=1
    for f in timeseries.csv events.csv; do cmp -s "$a/$f" "$b/$f" || { ok=0; echo "  $f differs: $(cmp "$a/$f" "$b/$f" 2>&1)"; }; done
    strip "$a/summary.json" > "$T/s1"; strip "$b/summary.json" > "$T/s2"
    cmp -s "$T/s1" "$T/s2" || { ok=0; echo "  summary differs:"; diff "$T/s1" "$T/s2" | head -10; }
    # negative control: the comparison sees a change of one key
    if [ $c = 2 ] && [ $m = spring ]; then
      "$RUN" "$SCENES/tow_case$c.cfg" --quiet --duration "$DUR" --set tethers.main.ct=1559 --out "$T/ctl"
      cmp -s "$T/ctl/timeseries.csv" "$b/timeseries.csv" && { ok=0; echo "  negative control: ct 1559 gave the same bytes"; }
    fi
    [ $ok = 1 ] && { pass=$((pass+1)); echo "ok   case $c $m: timeseries.csv, events.csv, summary results identical"; } \
                || { fail=$((fail+1)); echo "FAIL case $c $m"; }
  done
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

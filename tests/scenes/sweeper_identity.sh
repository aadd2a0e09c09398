#!/usr/bin/env bash
# tests/scenes/sweeper_identity.sh — the shipped sweeper scenes through
# flexode-run write the bytes flexode-sweeper writes (issue 9, item 4):
# scenarios/scenes/sweeper.cfg against flexode-sweeper (3-d) and
# sweeper_2d.cfg against flexode-sweeper --model 2d, same build.
# timeseries.csv and events.csv must be identical, and summary.json too
# (parameters included: the controller turns the scene back into the flat
# keys) except the wall-clock figures wall_s and real_time_factor.
# The first DURATION seconds cover the approach, the contact, the capture
# and the start of the burn (fuel use, the stack's mass update).
# Negative controls: a scene key changed by --set, and a module's fuel
# changed in flexode-sweeper, must change the bytes.
# (Against binaries built from the commit before the sweeper became a scene,
# 4192a10, the same files were byte-identical for the full default runs:
# see the note of issue 9.)
# Usage: sweeper_identity.sh FLEXODE-RUN FLEXODE-SWEEPER SCENES_DIR [DURATION]
set -u
RUN="$1"; SW="$2"; SCENES="$3"; DUR="${4:-40}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
strip() { jq -S 'del(.wall_s, .real_time_factor)' "$1"; }
same() { # same DIR1 DIR2: 0 when the three files agree
  local ok=0
  for f in timeseries.csv events.csv; do cmp -s "$1/$f" "$2/$f" || { ok=1; echo "  $f differs: $(cmp "$1/$f" "$2/$f" 2>&1)"; }; done
  strip "$1/summary.json" > "$T/s1"; strip "$2/summary.json" > "$T/s2"
  cmp -s "$T/s1" "$T/s2" || { ok=1; echo "  summary.json differs:"; diff "$T/s1" "$T/s2" | head -10; }
  return $ok
}
check() { if eval "$2"; then pass=$((pass+1)); echo "ok   $1"; else fail=$((fail+1)); echo "FAIL $1"; fi; }
for m in 3d 2d; do
  cfg="$SCENES/sweeper.cfg"; [ $m = 2d ] && cfg="$SCENES/sweeper_2d.cfg"
  "$RUN" "$cfg" --quiet --duration "$DUR" --out "$T/run-$m" || { fail=$((fail+1)); echo "FAIL flexode-run $cfg"; continue; }
  "$SW" --quiet --model $m --duration "$DUR" --out "$T/sw-$m" || { fail=$((fail+1)); echo "FAIL flexode-sweeper --model $m"; continue; }
  check "$m: $(basename "$cfg") through flexode-run = flexode-sweeper --model $m (timeseries.csv, events.csv, summary.json)" \
        "same '$T/run-$m' '$T/sw-$m'"
  # not vacuous: the capture happened within the window, and rows were written
  check "$m: the window holds the contact and the capture" \
        "grep -q ',captured,' '$T/run-$m/events.csv' && [ \$(wc -l < '$T/run-$m/timeseries.csv') -gt $((DUR * 9)) ]"
done
"$RUN" "$SCENES/sweeper.cfg" --quiet --duration "$DUR" --set controllers.control.kd_n=1.01 --out "$T/ctl1"
check "negative control: controllers.control.kd_n = 1.01 changes the bytes" "! same '$T/ctl1' '$T/sw-3d' > /dev/null"
"$SW" --quiet --duration "$DUR" --set module.fuel=49 --out "$T/ctl2"
check "negative control: flexode-sweeper module.fuel = 49 changes the bytes" "! same '$T/run-3d' '$T/ctl2' > /dev/null"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

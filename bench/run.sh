#!/usr/bin/env bash
# bench/run.sh BUILD — every benchmark, one after the other (never pass/fail).
# bench-tow steps 9000 floor steps and 18000 flexode steps at 2 s simulated.
# Timings on a shared machine are noisy: each program reports ratios measured
# within one run. The tow's instruction counts (callgrind) are repeatable.
set -u
B="${1:-build}"
echo "== tow: flexode vs the bare-ODE floor (wall clock, best of 3)"
"$B/bin/bench-tow" 200
if command -v valgrind > /dev/null; then
  echo "== tow: instructions per step (callgrind, 2 s simulated)"
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" "$B/bin/bench-tow" 2 > /dev/null 2>&1
  callgrind_annotate --inclusive=yes "$out" 2>/dev/null | awk '
    /bench_tow.c:floor_run.*\[/ {gsub(",","",$1); fl=$1}
    /engine\/world.c:fx_world_step \[/ {gsub(",","",$1); fx=$1}
    END { if (fl && fx) printf "floor %.0f instructions/step, flexode %.0f instructions/step, ratio %.2f\n", fl/9000, fx/18000, (fx/18000)/(fl/9000) }'
  rm -f "$out"
fi
for s in bench/*/*.sh; do
  [ -f "$s" ] || continue
  echo "== $s"
  bash "$s" "$B"
done

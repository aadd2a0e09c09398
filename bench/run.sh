#!/usr/bin/env bash
# bench/run.sh BUILD — every benchmark, one after the other (never pass/fail).
# Timings on a shared machine are noisy: each program reports ratios measured
# within one run (interleaved rounds). The tow's instruction counts
# (callgrind, bench-tow 2 --once: 1000 floor steps, 1000 flexode steps at
# 2 ms) are repeatable.
set -u
B="${1:-build}"
echo "== tow: flexode vs the bare-ODE floor, with and without recording (wall clock, interleaved)"
uptime
"$B/bin/bench-tow" 200
if command -v valgrind > /dev/null; then
  echo "== tow: instructions per step (callgrind, 2 s simulated at 2 ms)"
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" "$B/bin/bench-tow" 2 --once > /dev/null 2>&1
  callgrind_annotate --inclusive=yes "$out" 2>/dev/null | awk '
    /bench_tow.c:floor_run.*\[/ {gsub(",","",$1); fl=$1}
    /engine\/world.c:fx_world_step \[/ {gsub(",","",$1); fx=$1}
    /flex\/modal.c:modal_apply \[/ {gsub(",","",$1); md=$1}
    END { if (fl && fx) printf "floor %.0f instructions/step, flexode %.0f instructions/step (modal solve %.0f), ratio %.2f\n", fl/1000, fx/1000, md/1000, fx/fl }'
  rm -f "$out"
fi
echo "== tether: the lumped chain vs the plain-C floor and the ODE-body chain (CPU, one run)"
"$B/bin/bench-tether" 50 200
for s in bench/*/*.sh; do
  [ -f "$s" ] || continue
  echo "== $s"
  bash "$s" "$B"
done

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
  # one run of each under callgrind (bench-tow T --once; about 2 minutes at
  # T = 200): the inclusive instructions of floor_two, floor_same, floor_one, tow_bare
  # and tow_all_in are those of the floor, floor+, flexode without and with
  # recording (floor_one: floor+ in one ODE island, as flexode links its
  # bodies); per step over the same T, the recording's per sample. (The
  # modal solve alone: bench-tow T --once --phase bare under callgrind, the
  # inclusive cost of modal_apply; docs/performance.md.) At T = 40 no panel
  # has broken off: every floor is the same two bodies, a like-for-like ratio.
  for T in 200 40; do
    [ $T = 40 ] && echo "   (the first 40 s: no panel has broken off, floor+ is the floor, floor+ 1i the same two bodies in one island as flexode steps them)"
    echo "== tow: instructions (callgrind, case 2, $T s simulated at 2 ms)"
    out=$(mktemp)
    line=$(valgrind --tool=callgrind --callgrind-out-file="$out" "$B/bin/bench-tow" $T --once 2> /dev/null)
    echo "$line"
    ns=$(echo "$line" | sed -n 's/.*, \([0-9]*\) samples all in.*/\1/p')
    callgrind_annotate --inclusive=yes "$out" 2>/dev/null | awk -v n=$((T * 500)) -v ns="$ns" '
      /bench_tow.c:floor_two \[/ {gsub(",","",$1); fl=$1}
      /bench_tow.c:floor_same \[/ {gsub(",","",$1); fp=$1}
      /bench_tow.c:floor_one \[/ {gsub(",","",$1); f1=$1}
      /bench_tow.c:tow_bare \[/ {gsub(",","",$1); fx=$1}
      /bench_tow.c:tow_all_in \[/ {gsub(",","",$1); fa=$1}
      END { if (fl && fp && f1 && fx && fa) {
        printf "per step: floor %.0f, floor+ %.0f, floor+ in one island %.0f, flexode %.0f, all in %.0f instructions\n", fl/n, fp/n, f1/n, fx/n, fa/n
        printf "ratios: flexode %.2f / %.2f / %.2f, all in %.2f / %.2f / %.2f (to floor / floor+ / floor+ in one island); per sample %.0f instructions\n", fx/fl, fx/fp, fx/f1, fa/fl, fa/fp, fa/f1, (fa-fx)/ns } }'
    rm -f "$out"
  done
fi
echo "== numfmt: the CSV formatter, old (tests/numfmt_ref.h), prev (bench/numfmt/numfmt_prev.h) and new vs %.17g (CPU ns per value, interleaved)"
"$B/bin/bench-numfmt"
echo "== tether: the lumped chain vs the plain-C floor and the ODE-body chain (CPU, one run)"
"$B/bin/bench-tether" 50 200
for s in bench/*/*.sh; do
  [ -f "$s" ] || continue
  echo "== $s"
  bash "$s" "$B"
done

#!/usr/bin/env bash
# bench/sweep/bench_sweep.sh [BUILD_DIR] — flexode-sweep's throughput and overhead
# (issue 6). Not a test: it prints figures and never fails on them.
#  1. points per minute on a slice of the tow safety map (the shipped spec's
#     settings: case 2, unbreakable panels, 100 s simulated) with --jobs 1 and
#     --jobs 2, and the speed-up;
#  2. the per-point overhead of the sweep machinery against running the same
#     scenario commands alone, one after the other: both on 60 points of a
#     short tow run (--duration 0.01, so start-up dominates and the difference
#     is the machinery), --jobs 1. Reported with and without the up-front check
#     (2 extra scenario runs) and always including collect + plots.
# Goal (issue 6): overhead < 20 ms per point, speed-up close to the core count.
set -euo pipefail
B=$(realpath "${1:-build}")
SWEEP=$B/bin/flexode-sweep
TOW=$B/bin/flexode-tow
W=$(mktemp -d /tmp/bench-sweep.XXXXXX)
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
since() { awk -v a=$1 -v b=$(now) 'BEGIN { printf "%.3f", b - a }'; }

cat > $W/map.cfg <<CFG
scenario = "$TOW";
duration = 100.0;
set = ["case=2", "panel.break_q=inf"];
grid = ( { key = "tether.ct"; scale = "log"; from = 300.0; to = 10000.0; n = 12; },
         { key = "panel.ej"; values = [1000.0, 2000.0]; } );
collect = ["max_abs_q"];
CFG
n=24
for j in 1 2; do
  t=$(now); "$SWEEP" $W/map.cfg --out $W/map$j --jobs $j --quiet; s=$(since $t)
  eval "t$j=$s"
  echo "tow map, $n points, --jobs $j: $s s, $(awk -v n=$n -v s=$s 'BEGIN { printf "%.1f", 60 * n / s }') points/min"
done
echo "speed-up jobs 2 / jobs 1: $(awk -v a=$t1 -v b=$t2 'BEGIN { printf "%.2f", a / b }') (on $(nproc) cores)"

N=60
cat > $W/short.cfg <<CFG
scenario = "$TOW";
duration = 0.01;
grid = ( { key = "tether.ct"; scale = "log"; from = 1000.0; to = 2000.0; n = $N; } );
collect = ["max_abs_q"];
CFG
t=$(now); "$SWEEP" $W/short.cfg --out $W/short --jobs 1 --quiet --no-check; sweep_nc=$(since $t)
t=$(now); "$SWEEP" $W/short.cfg --out $W/short2 --jobs 1 --quiet; sweep_c=$(since $t)
# the same commands alone (each point's cmd.sh holds its exact command line)
t=$(now); for d in $W/short/points/*/; do sh $d/cmd.sh > /dev/null 2>&1; done; alone=$(since $t)
per() { awk -v a=$1 -v b=$alone -v n=$N 'BEGIN { printf "%.1f", 1000 * (a - b) / n }'; }
echo "short tow runs, $N points, --jobs 1: alone $alone s ($(awk -v a=$alone -v n=$N 'BEGIN { printf "%.1f", 1000 * a / n }') ms each)"
echo "  sweep --no-check $sweep_nc s: overhead $(per $sweep_nc) ms/point (goal < 20)"
echo "  sweep with check $sweep_c s: overhead $(per $sweep_c) ms/point (incl. 2 check runs)"

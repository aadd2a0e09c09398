#!/usr/bin/env bash
# bench/sweep/bench_sweep.sh [BUILD_DIR] — flexode-sweep's throughput and overhead
# (issue 6). Not a test: it prints figures and never fails on them.
#  1. points per minute on a slice of the tow safety map (the shipped spec's
#     settings: case 2, unbreakable panels, 100 s simulated) with --jobs 1 and
#     --jobs 2, and the speed-up;
#  2. the per-point overhead of the sweep machinery (--jobs 1, --no-check,
#     including collect and plots) against a bash loop that runs the same
#     scenario commands directly: on the fake scenario fixture (about 1 ms a
#     run, so the difference is the machinery) and on short tow runs.
#     Best of $REPS (default 3) repeats: the machine may be shared.
# Goal (issue 6): overhead < 20 ms per point, speed-up close to the core count.
set -euo pipefail
B=$(realpath "${1:-build}")
SWEEP=$B/bin/flexode-sweep
TOW=$B/bin/flexode-tow
FAKE=$B/tests/sweep/sweep_fake_scenario
REPS=${REPS:-3}
PARTS=${PARTS:-map,overhead} # which parts to run
W=$(mktemp -d /tmp/bench-sweep.XXXXXX)
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
since() { awk -v a=$1 -v b=$(now) 'BEGIN { printf "%.3f", b - a }'; }
min() { printf '%s\n' "$@" | sort -g | head -1; }
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) (other work on the machine inflates every figure; best of $REPS)"

cat > $W/map.cfg <<CFG
scenario = "$TOW";
duration = 100.0;
set = ["case=2", "panel.break_q=inf"];
grid = ( { key = "tether.ct"; scale = "log"; from = 300.0; to = 10000.0; n = 12; },
         { key = "panel.ej"; values = [1000.0, 2000.0]; } );
collect = ["max_abs_q"];
CFG
# the machine's own ceiling now: one CPU-bound loop vs two at once (1.0 = no gain)
spin() { awk 'BEGIN { for (i = 0; i < 3e7; i++) s += i; print s > "/dev/null" }'; }
calibrate() {
  local t a b
  t=$(now); spin; a=$(since $t)
  t=$(now); spin & spin; wait; b=$(since $t)
  awk -v a=$a -v b=$b 'BEGIN { printf "%.2f", 2 * a / b }'
}
n=24
for j in $(case $PARTS in *map*) echo 1 2;; esac); do
  ts=()
  for r in $(seq $REPS); do
    t=$(now); "$SWEEP" $W/map.cfg --out $W/map$j.$r --jobs $j --quiet; ts+=($(since $t))
  done
  s=$(min "${ts[@]}")
  eval "t$j=$s"
  # slot occupancy: the points' own wall time over jobs x the sweep's (1 = never idle)
  busy=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i; next } { t += $w } END { print t }' \
    $W/map$j.1/points.csv)
  echo "tow map, $n points, --jobs $j: $s s, $(awk -v n=$n -v s=$s 'BEGIN { printf "%.1f", 60 * n / s }') points/min," \
       "slots busy $(awk -v b=$busy -v j=$j -v s=${ts[0]} 'BEGIN { printf "%.0f", 100 * b / (j * s) }') %"
done
if [ -n "${t2:-}" ]; then
  echo "speed-up jobs 2 / jobs 1: $(awk -v a=$t1 -v b=$t2 'BEGIN { printf "%.2f", a / b }') (on $(nproc) cores;" \
       "two CPU-bound loops get $(calibrate) on this machine now)"
fi

# overhead: SCENARIO NPOINTS DURATION NAME KEY OUTPUT ID — the sweep (--jobs 1, --no-check, incl.
# collect + plots) against a bash loop running the same commands directly
overhead() {
  local exe=$1 np=$2 dur=$3 name=$4 id=$7 sw=() al=()
  cat > $W/o.cfg <<CFG
scenario = "$exe";
duration = $dur;
grid = ( { key = "$5"; scale = "linear"; from = 1.0; to = 2.0; n = $np; } );
collect = ["$6"];
CFG
  for r in $(seq $REPS); do
    t=$(now); "$SWEEP" $W/o.cfg --out $W/o$id$r --jobs 1 --quiet --no-check; sw+=($(since $t))
    mkdir -p $W/a$id$r
    t=$(now)
    for v in $(awk -F, 'NR > 1 { print $2 }' $W/o${id}1/points.csv); do
      "$exe" --duration $dur --set $5=$v --out $W/a$id$r --quiet > /dev/null 2>&1
    done
    al+=($(since $t))
  done
  local s a
  s=$(min "${sw[@]}"); a=$(min "${al[@]}")
  # time outside the scenario processes, by the sweep's own clocks: (wall - sum of point wall_s) / n
  local inside
  inside=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i; next } { t += $w } END { print t }' \
    $W/o${id}1/points.csv)
  echo "$name, $np points: alone $a s ($(awk -v a=$a -v n=$np 'BEGIN { printf "%.1f", 1000 * a / n }') ms each), sweep $s s:" \
       "vs alone $(awk -v s=$s -v a=$a -v n=$np 'BEGIN { printf "%+.1f", 1000 * (s - a) / n }') ms/point;" \
       "outside the scenario $(awk -v s=${sw[0]} -v i=$inside -v n=$np 'BEGIN { printf "%.1f", 1000 * (s - i) / n }') ms/point (goal < 20)"
}
case $PARTS in *overhead*) ;; *) exit 0;; esac
[ -x "$FAKE" ] && overhead "$FAKE" 200 1.0 "fake scenario (machinery only)" x f fake
overhead "$TOW" 40 0.01 "tow, 0.01 s simulated" tether.ct max_abs_q tow

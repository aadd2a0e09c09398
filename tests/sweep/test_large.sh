#!/usr/bin/env bash
# A 10^7-point grid (issue 12): the plan is streamed — point i's values come
# from its index, plan.tsv holds the axes only — so the sweep starts its first
# point at once in bounded memory, and is interrupted cleanly; --collect
# streams too (its bound at the end).
# Before (the whole plan materialized): 3 GB resident and a 513 MB plan.tsv,
# no point started after 60 s. Oracles: the sweep's own peak RSS (VmHWM from
# /proc, read while its first points run) under a generous 64 MB bound
# (measured: 8 MB); plan.tsv under 1 MB (the two axes: 11 000 values, 206 kB);
# SIGTERM: exit 143, no process of the sweep's group left, every marker a point
# the fixture's log saw end; a rerun resumes without rerunning a done point.
# Speed is not asserted: the 120 s wait only guards against a hang.
source "$(dirname "$0")/lib.sh" "$@"
cat > big.cfg <<CFG
scenario = "$FAKE";
set = ["sleep=0.5"];
grid = ( { key = "x"; scale = "linear"; from = 1.0; to = 2.0; n = 10000; },
         { key = "y"; scale = "linear"; from = 1.0; to = 2.0; n = 1000; } );
collect = ["f"];
CFG
# wait_log PATTERN COUNT: until the fixture's log has COUNT lines matching (at most 120 s)
wait_log() {
  for _ in $(seq 1200); do
    [ "$(grep -c "$1" log 2> /dev/null || true)" -ge "$2" ] 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}
hwm_kb() { awk '/^VmHWM/ { print $2 }' "/proc/$1/status" 2> /dev/null; }

setsid env FLEXODE_FAKE_LOG=$PWD/log "$SWEEP" big.cfg --out big --jobs 1 2> err1 &
pid=$!
check "the first point starts (fixture log: start 0)" wait_log '^start 0$' 1
wait_log '^end [0-9]' 3
hwm=$(hwm_kb $pid)
echo "peak RSS of flexode-sweep with 3 points done: ${hwm:-?} kB"
check "peak RSS ${hwm:-?} kB < 64 MB for 10^7 points" [ "${hwm:-999999999}" -lt 65536 ]
size=$(stat -c %s big/plan.tsv 2> /dev/null || echo 999999999)
check "plan.tsv is $size bytes (< 1 MB: the axes, not the points)" [ "$size" -lt 1000000 ]
check "plan.tsv says 10000000 points" grep -q "^points	10000000	2	1$" big/plan.tsv
kill -TERM $pid
wait $pid
rc=$?
check "exit 143 after SIGTERM (got $rc)" [ $rc -eq 143 ]
# live (not zombie) members of a process group; a zombie runs nothing, and an
# orphan's zombie waits on whatever reaps orphans on the machine (CI once saw
# one). Polled for 0.25 s: a helper task of a point's runtime (LeakSanitizer's
# tracer in the sanitizer build) may outlive the point by a few ms, while a
# point the sweep failed to stop would sleep on for about 0.5 s.
group_live() { ps -e -o pgid=,stat=,pid=,args= | awk -v g="$1" '$1 == g && $2 !~ /^Z/'; }
for _ in 1 2 3 4 5; do left=$(group_live $pid); [ -z "$left" ] && break; sleep 0.05; done
[ -n "$left" ] && echo "left in group $pid: $left"
check "no process of the sweep's group left" [ -z "$left" ]
check "no temporary files left" bash -c "[ -z \"\$(find big -name '*.tmp*')\" ]"
ls big/points/*/result.json 2> /dev/null | sed 's|.*/0*\([0-9][0-9]*\)/result.json|\1|' | sort > done1
awk '$1 == "end" && $2 != "check" { print $2 }' log | sort > ended1
check "interrupted after a few points ($(wc -l < done1) done)" [ "$(wc -l < done1)" -ge 3 -a "$(wc -l < done1)" -lt 10000000 ]
check "every marker is a point that ran to its end" [ -z "$(comm -23 done1 ended1)" ]
# resume: the rerun starts at the first point not done and runs no done point again
lines=$(wc -l < log)
setsid env FLEXODE_FAKE_LOG=$PWD/log "$SWEEP" big.cfg --out big --jobs 1 --no-check 2> err2 &
pid=$!
wait_log '^end [0-9]' $(($(grep -c '^end [0-9]' log) + 2))
kill -TERM $pid
wait $pid
rc=$?
check "the rerun exits 143 after SIGTERM (got $rc)" [ $rc -eq 143 ]
tail -n +$((lines + 1)) log | awk '$1 == "start" { print $2 }' | sort > rerun
check "the rerun ran no done point again" [ -z "$(comm -12 done1 rerun)" ]
first_new=$(tail -n +$((lines + 1)) log | awk '$1 == "start" { print $2; exit }')
check "the rerun started at the first point not done (${first_new:-none})" \
  [ "${first_new:-x}" = "$(seq 0 $(wc -l < done1) | sort | comm -23 - done1 | sort -n | head -1)" ]
# the values passed to point 0 (its cmd.sh): both axes' first values
check "cmd.sh of point 0 sets x=1 and y=1" grep -q "'x=1' '--set' 'y=1'" big/points/000000/cmd.sh

# --collect streams (tools/sweep/collect.c): each point's row goes to
# points.csv as it is read, the outcome's statistics and the plots' cells
# (at most 512 x 512, tools/sweep/plots.c) are running sums, and a point
# leaves one bit (it has a directory). Before, it held every point's outcome,
# fail flag, status and swept numbers and a 10^7-cell map: peak RSS 640 MB for
# this grid, 65 MB for the 10^6-point grid below. Measured after: 31 MB and
# 25 MB (libraries, the 8 MB of map cells, the axes' values; the 10^7 grid's
# bitmap is 1.25 MB). Bounds: 64 MB as for the sweep above, and the 10^7 grid
# within 16 MB of the 10^6 one (before: 575 MB apart). Under ASan (make
# test-asan) its shadow memory and quarantine add a constant: measured 81 MB
# and 76 MB there, so the absolute bound is 192 MB in that build (the relative
# one stays). Peak RSS from getrusage(RUSAGE_CHILDREN).ru_maxrss, in kB; -1 if
# the collect failed.
peak_kb() {
  python3 -c 'import resource, subprocess, sys
r = subprocess.run(sys.argv[1:]).returncode
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss if r == 0 else -1)' "$@"
}
limit_kb=65536
case "$(ldd "$SWEEP" 2> /dev/null)" in *libasan*) limit_kb=196608 ;; esac
ls big/points/*/result.json | sed 's|.*/0*\([0-9][0-9]*\)/result.json|\1|' | sort -n > done2
big_kb=$(peak_kb "$SWEEP" big --collect --quiet)
echo "peak RSS of flexode-sweep --collect, 10^7 points, $(wc -l < done2) done: $big_kb kB"
check "--collect of 10^7 points: peak RSS $big_kb kB < $((limit_kb / 1024)) MB" [ "$big_kb" -gt 0 -a "$big_kb" -lt $limit_kb ]
check "points.csv: a header and 10^7 rows" [ "$(wc -l < big/points.csv)" -eq 10000001 ]
awk -F, 'NR > 1 && $6 == "ok" { print $1 }' big/points.csv > ok_rows
check "the rows with status ok are the points with a marker ($(wc -l < ok_rows))" cmp -s ok_rows done2
check "summary.json: ok = markers, pending = the rest" \
  [ "$(jq -r '"\(.ok) \(.pending) \(.points)"' big/summary.json)" = "$(wc -l < done2) $((10000000 - $(wc -l < done2))) 10000000" ]
check "the map is drawn (plots/safety_map.png)" [ -s big/plots/safety_map.png ]
rm -f big/points.csv
cat > mid.cfg <<CFG
scenario = "$FAKE";
grid = ( { key = "x"; scale = "linear"; from = 1.0; to = 2.0; n = 1000; },
         { key = "y"; scale = "linear"; from = 1.0; to = 2.0; n = 1000; } );
collect = ["f"];
CFG
setsid env FLEXODE_FAKE_LOG=$PWD/log_mid "$SWEEP" mid.cfg --out mid --jobs 1 --no-check 2> err3 &
pid=$!
for _ in $(seq 1200); do [ "$(grep -c '^end [0-9]' log_mid 2> /dev/null || true)" -ge 3 ] 2> /dev/null && break; sleep 0.1; done
kill -TERM $pid
wait $pid
mid_kb=$(peak_kb "$SWEEP" mid --collect --quiet)
echo "peak RSS of flexode-sweep --collect, 10^6 points: $mid_kb kB"
check "--collect: 10^7 points within 16 MB of 10^6 ($big_kb vs $mid_kb kB)" \
  [ "$mid_kb" -gt 0 -a $((big_kb - mid_kb)) -lt 16384 ]
check "points.csv of the 10^6 grid: a header and 10^6 rows" [ "$(wc -l < mid/points.csv)" -eq 1000001 ]
rm -f mid/points.csv
report

#!/usr/bin/env bash
# Resumability (issue 6): kill a sweep half-way, rerun: every point is in
# points.csv once, every point ran to its end exactly once, no finished point
# ran again. Oracle: the fixture's log ($FLEXODE_FAKE_LOG), one "start P" and
# one "end P" line per run of point P, written by the scenario process itself.
# Two ways to be killed: SIGTERM to the sweep (it stops its children and keeps
# what is done) and SIGKILL to its whole process group (nothing gets to clean up).
source "$(dirname "$0")/lib.sh" "$@"
N=16
cat > slow.cfg <<CFG
scenario = "$FAKE";
set = ["sleep=0.25"];
grid = ( { key = "x"; scale = "linear"; from = 1.0; to = 16.0; n = $N; } );
collect = ["f"];
CFG

# wait_ends LOG K: until the log shows K finished points (at most 20 s)
wait_ends() {
  for _ in $(seq 200); do
    local n
    n=$(cat "$1" 2> /dev/null | grep -c '^end')
    [ "${n:-0}" -ge "$2" ] && return 0
    sleep 0.1
  done
  return 1
}

one_variant() { # NAME SIGNAL KILL_TARGET(pid|group)
  local name=$1 sig=$2 how=$3 log=$PWD/$1.log
  setsid env FLEXODE_FAKE_LOG=$log "$SWEEP" slow.cfg --out $name --jobs 2 --no-check 2> $name.err1 &
  local pid=$!
  wait_ends $log 5
  if [ $how = group ]; then kill -$sig -- -$pid; else kill -$sig $pid; fi
  wait $pid
  local rc=$?
  # points done (marker written) when the sweep died: the ones that must not run again
  ls $name/points/*/result.json 2> /dev/null | sed 's|.*/0*\([0-9][0-9]*\)/result.json|\1|' | sort > $name.done
  local done_before
  done_before=$(wc -l < $name.done)
  check "$name: interrupted half-way ($done_before of $N done)" [ "$done_before" -ge 1 -a "$done_before" -lt $N ]
  if [ $how = pid ]; then
    check "$name: exit 128+15 after SIGTERM" [ $rc -eq 143 ]
    check "$name: points.csv written on interruption, with pending rows" \
      [ "$(col $name/points.csv status | grep -c pending)" -eq $((N - done_before)) ]
  fi
  local before_lines
  before_lines=$(wc -l < $log)
  FLEXODE_FAKE_LOG=$log "$SWEEP" slow.cfg --out $name --jobs 2 --no-check 2> $name.err2
  check "$name: rerun exits 0" [ $? -eq 0 ]
  check "$name: $N rows, each point once" [ "$(col $name/points.csv point | sort -un | wc -l)" -eq $N -a "$(wc -l < $name/points.csv)" -eq $((N + 1)) ]
  check "$name: all ok" [ "$(col $name/points.csv status | sort -u)" = ok ]
  # the rerun started exactly the points that were not done, each once
  tail -n +$((before_lines + 1)) $log | awk '$1 == "start" { print $2 }' | sort > $name.rerun
  check "$name: no finished point rerun" [ -z "$(comm -12 $name.done $name.rerun)" ]
  check "$name: every unfinished point run once by the rerun" \
    cmp -s <(comm -23 <(seq 0 $((N - 1)) | sort) $name.done) $name.rerun
  # a point done before the kill ran to its end exactly once in all
  check "$name: done points ended exactly once" \
    [ -z "$(awk '$1 == "end" { print $2 }' $log | sort | uniq -c | awk '$1 != 1 { print $2 }' | sort | comm -12 - $name.done)" ]
  # the resumed sweep's f values are the fixture's closed form f = x*y, y = 2 (default)
  check "$name: f = 2x for every point" [ "$(awk -F, 'NR > 1 && $3 != 2 * $2' $name/points.csv | wc -l)" -eq 0 ]
}

one_variant term TERM pid
one_variant kill KILL group
report

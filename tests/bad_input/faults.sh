#!/usr/bin/env bash
# tests/bad_input/faults.sh — nothing lost, nothing claimed falsely (issue 12,
# docs/robustness.md): a full disk (a 48-96 kB tmpfs) gives exit 1 and a
# summary.json that says "failed" naming the file and ENOSPC (or a line saying
# the summary itself could not be written), never "ok"; SIGTERM/SIGINT mid-run
# give exit 128+N and a complete directory with "status": "interrupted"; a
# rerun into an existing --out replaces it whole (no old frames, no old
# summary); a rerun killed by SIGKILL leaves the previous directory
# byte-identical; no temporary file or sibling is left behind.
set -u
TOW=$1 SWEEPER=$2 MISSION=$4
W=$(mktemp -d)
trap 'for m in "$W"/fs*; do umount "$m" 2>/dev/null; done; rm -rf "$W"' EXIT
pass=0 fail=0
check() { local what=$1; shift; if "$@"; then pass=$((pass + 1)); echo "ok   $what"; else fail=$((fail + 1)); echo "FAIL $what"; fi; }
status_of() { sed -n 's/^\t"status":\t"\([a-z]*\)",$/\1/p' "$1"; }
no_tmp_left() { [ -z "$(find "$W" -name '*.tmp' -o -name '*.flexode-tmp.*' -o -name '*.flexode-old.*' | head -1)" ]; }
one_line() { [ "$(wc -l < "$1")" -eq 1 ]; }

# ---- full disk ----
if [ "$(id -u)" -eq 0 ] && mkdir -p "$W/fs0" && mount -t tmpfs -o size=64k tmpfs "$W/fs0" 2>/dev/null; then
  umount "$W/fs0"
  k=0
  for spec in "48k --duration 2" "64k --duration 2" "96k --duration 4" "48k --duration 0.12 --frames" \
              "64k --duration 0.12 --frames" "96k --duration 0.2 --frames" "64k --duration 40"; do
    k=$((k + 1)); set -- $spec; size=$1; shift
    mkdir -p "$W/fs$k" && mount -t tmpfs -o size=$size tmpfs "$W/fs$k"
    "$TOW" --quiet "$@" --out "$W/fs$k/run" 2> "$W/err$k"; rc=$?
    what="full disk $size $*"
    check "$what: exit 1 (got $rc)" [ $rc -eq 1 ]
    check "$what: stderr says No space left on device: $(head -c 200 "$W/err$k")" grep -q "No space left on device" "$W/err$k"
    if [ -s "$W/fs$k/run/summary.json" ]; then
      check "$what: summary.json says failed" [ "$(status_of "$W/fs$k/run/summary.json")" = failed ]
      check "$what: its error names a file and ENOSPC" grep -Eq '"error":.*(\.csv|\.png|\.json|\.cfg): .*No space left on device' "$W/fs$k/run/summary.json"
    else
      check "$what: no summary.json, and stderr says summary.json could not be written" grep -q "summary.json" "$W/err$k"
    fi
    check "$what: no temporary files" [ -z "$(find "$W/fs$k" -name '*.tmp' -o -name '*.flexode-tmp.*' | head -1)" ]
    umount "$W/fs$k"
  done
  # mission on a full disk
  mkdir -p "$W/fsm" && mount -t tmpfs -o size=4k tmpfs "$W/fsm" && head -c 4096 /dev/zero > "$W/fsm/fill" 2>/dev/null
  "$MISSION" --quiet --out "$W/fsm/m" 2> "$W/errm"; rc=$?
  check "mission, full disk: exit 1 naming ENOSPC (got $rc: $(cat "$W/errm"))" [ $rc -eq 1 ] && grep -q "No space left" "$W/errm"
  check "mission, full disk: no directory claimed" [ ! -e "$W/fsm/m/mission.json" ]
  umount "$W/fsm"
else
  echo "skip full disk: cannot mount a tmpfs (not root?)"
fi

# ---- reruns and signals ----
R=$W/run
"$TOW" --quiet --case 2 --duration 1 --frames --size 64x48 --out "$R" 2>/dev/null
check "first run (case 2, frames) ok" [ "$(status_of "$R/summary.json")" = ok ] && [ -d "$R/frames" ]
"$TOW" --quiet --case 1 --duration 1 --out "$R" 2>/dev/null
check "rerun without --frames: no old frames left" [ ! -e "$R/frames" ]
check "rerun: summary is the new run's (case 1)" grep -q '"case":	1,' "$R/summary.json"

# SIGTERM mid-run into the existing directory (case 3, frames)
"$TOW" --quiet --case 3 --duration 200 --frames --size 64x48 --out "$R" 2> "$W/err_term" &
pid=$!
for i in $(seq 1 100); do [ -n "$(ls -d "$R".flexode-tmp.* 2>/dev/null)" ] && [ "$(ls "$R".flexode-tmp.*/frames 2>/dev/null | wc -l)" -gt 3 ] && break; sleep 0.1; done
kill -TERM $pid; wait $pid; rc=$?
check "SIGTERM: exit 143 (got $rc)" [ $rc -eq 143 ]
check "SIGTERM: one stderr line naming the signal: $(cat "$W/err_term")" one_line "$W/err_term"
check "SIGTERM: status interrupted" [ "$(status_of "$R/summary.json")" = interrupted ]
check "SIGTERM: the new run's case 3" grep -q '"case":	3,' "$R/summary.json"
t_end=$(sed -n 's/^\t"t_end":\t\([0-9.e+-]*\),$/\1/p' "$R/summary.json")
check "SIGTERM: t_end = $t_end s, in (0, 200)" awk -v t="$t_end" 'BEGIN { exit !(t > 0 && t < 200) }'
check "SIGTERM: six plots written" [ "$(ls "$R/plots" | wc -l)" -eq 6 ]
# cJSON writes t_end with 15 significant digits when they read back within
# DBL_EPSILON (11.12 for the clock's 11.120000000000001), so compare to 1e-12
check "SIGTERM: timeseries.csv ends at t_end" awk -F, -v t="$t_end" 'END { d = $1 - t; if (d < 0) d = -d; exit !(d <= 1e-12 * (t > 1 ? t : 1)) }' "$R/timeseries.csv"
nfr=$(ls "$R/frames" | wc -l)
check "SIGTERM: frames up to t_end ($nfr frames at 25 fps)" awk -v n="$nfr" -v t="$t_end" 'BEGIN { exit !(n == int(t * 25 + 1e-6) + 1) }'
check "SIGTERM: run.cfg is the new run's" grep -q 'mount = "aft"' "$R/run.cfg"
check "SIGTERM: no temporary files" no_tmp_left

# SIGINT: 130
# long enough that the signal lands mid-run on a fast idle machine (case 1 runs ~1500x real time)
"$TOW" --quiet --duration 20000 --out "$W/int" 2>/dev/null &
pid=$!
for i in $(seq 1 100); do [ -n "$(ls -d "$W"/int.flexode-tmp.* 2>/dev/null)" ] && break; sleep 0.05; done
sleep 0.2
kill -INT $pid; wait $pid; rc=$?
check "SIGINT: exit 130 (got $rc)" [ $rc -eq 130 ]
check "SIGINT: status interrupted" [ "$(status_of "$W/int/summary.json")" = interrupted ]

# SIGKILL part-way through a rerun: the previous directory is untouched
(cd "$R" && find . -type f -exec md5sum {} + | sort -k2) > "$W/before.md5"
"$TOW" --quiet --case 1 --duration 200 --frames --size 64x48 --out "$R" 2>/dev/null &
pid=$!
for i in $(seq 1 100); do [ "$(ls "$R".flexode-tmp.*/frames 2>/dev/null | wc -l)" -gt 3 ] && break; sleep 0.1; done
kill -KILL $pid; wait $pid 2>/dev/null
(cd "$R" && find . -type f -exec md5sum {} + | sort -k2) > "$W/after.md5"
check "SIGKILL mid-rerun: the previous directory is byte-identical" cmp -s "$W/before.md5" "$W/after.md5"
"$TOW" --quiet --duration 0.1 --out "$R" 2>/dev/null
check "the next run removes the killed run's sibling" no_tmp_left

# the sweeper: same contract
"$SWEEPER" --quiet --duration 500 --out "$W/sw" 2>/dev/null &
pid=$!
for i in $(seq 1 100); do [ -n "$(ls -d "$W"/sw.flexode-tmp.* 2>/dev/null)" ] && break; sleep 0.05; done
sleep 0.5
kill -TERM $pid; wait $pid; rc=$?
check "sweeper SIGTERM: exit 143, status interrupted" [ $rc -eq 143 ] && [ "$(status_of "$W/sw/summary.json")" = interrupted ]

# --out . (the working directory) and a symbolic link: moved into, never swapped away
mkdir -p "$W/cwd" && touch "$W/cwd/keep" && (cd "$W/cwd" && "$TOW" --quiet --duration 0.1 --out . 2>/dev/null && "$TOW" --quiet --duration 0.1 --out . 2>/dev/null)
check "--out . twice: exit 0, a summary, the user's file kept" [ -f "$W/cwd/summary.json" ] && [ -e "$W/cwd/keep" ]
ln -s "$W/run" "$W/link"
"$TOW" --quiet --duration 0.1 --out "$W/link" 2>/dev/null
check "--out a symbolic link: the link kept, the run where it points" [ -L "$W/link" ] && [ -f "$W/run/summary.json" ] && grep -q '"t_end":	0.1' "$W/run/summary.json"
check "no temporary files at the end" no_tmp_left

echo "fault checks: passed $pass, failed $fail"
[ $fail -eq 0 ]

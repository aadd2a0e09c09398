#!/usr/bin/env bash
# tests/shaper/shaper_cli.sh — flexode-tow's shaper keys (docs/shaping.md §3):
# bad input -> exit 2, one stderr line naming key, value and reason, nothing
# written; a shaped run writes the design into summary.json and runs
# deterministically.
set -u
BIN="$1"
SWEEPER="${2:-}"
source "$(dirname "$0")/../cli_lib.sh"
expect2 "tug.shaper = zz: must be one of"          --set tug.shaper=zz
expect2 "tug.shaper_freq = -1: must be >= 0"        --set tug.shaper=zv --set tug.shaper_freq=-1
expect2 "tug.ramp_time = -1: must be >= 0"          --set tug.shaper=ramp --set tug.ramp_time=-1
expect2 "tug.shaper = ramp: its rise time 20 s exceeds the burn" --set tug.shaper=ramp --set tug.ramp_time=20 --set tug.burn_end=10
# case 1: ZVD at 6.0166 rad/s lasts 2 pi/w = 1.044 s, longer than a 1 s burn
expect2 "tug.shaper = zvd: its rise time 1.04"      --set tug.shaper=zvd --set tug.burn_end=1
expect2 "tug.ramp_time = 5: only used with tug.shaper = ramp" --set tug.ramp_time=5
expect2 "tug.shaper_zeta = -0.5"                    --set tug.shaper=zv --set tug.shaper_zeta=-0.5
expect2 "tug.shaper_freq_error = -1"                --set tug.shaper=zv --set tug.shaper_freq_error=-1
expect2 "tug.profile = \"\": tug.shaper = profile needs" --set tug.shaper=profile
expect2 "tug.profile = 0,0 2,1.5: profile value 1.5" --set tug.shaper=profile --set "tug.profile=0,0 2,1.5"
expect2 "tug.profile = 1,0 2,1: profile starts"     --set tug.shaper=profile --set "tug.profile=1,0 2,1"
expect2 "tug.profile = 0,0 x"                       --set tug.shaper=profile --set "tug.profile=0,0 x"
expect2 "tug.profile = 0,0 5,1: only used"          --set "tug.profile=0,0 5,1"

# a shaped run: the design in summary.json (docs/shaping.md §2: ZV, undamped, at
# w = sqrt(ct (m1 + m2')/(m1 m2')) = 1.90226 rad/s in case 2: impulses 1/2, 1/2 at
# 0 and pi/w = 1.65151 s), byte-identical twice
"$BIN" --quiet --case 2 --duration 10 --set tug.shaper=zv --out "$T/a" && \
"$BIN" --quiet --case 2 --duration 10 --set tug.shaper=zv --out "$T/b" || bad "shaped run failed"
python3 - "$T/a/summary.json" <<'PY' && ok "summary.json: ZV design (0.5, 0.5 at 0, 1.65151 s), w 1.90226 rad/s" || bad "summary.json shaper block"
import json, sys, math
s = json.load(open(sys.argv[1]))["shaper"]
w = math.sqrt(1558 * 3600 / (500 * 3100))
assert s["kind"] == "zv" and s["impulse_a"] == [0.5, 0.5], s
assert abs(s["design_w"] - w) < 1e-12 and abs(s["impulse_t"][1] - math.pi / w) < 1e-12, s
assert abs(s["duration"] - math.pi / w) < 1e-12 and s["design_zeta"] == 0, s
PY
cmp -s "$T/a/timeseries.csv" "$T/b/timeseries.csv" && ok "shaped run deterministic" || bad "shaped runs differ"
head -1 "$T/a/timeseries.csv" | grep -q ",thrust$" && ok "timeseries has a thrust column when shaped" || bad "thrust column"
# the thrust column: 10 N (half of 20) during the first impulse interval, 20 N after
awk -F, 'NR>1 && $1>0.5 && $1<1.6 && ($NF<9.999||$NF>10.001){e=1} NR>1 && $1>1.7 && ($NF<19.999||$NF>20.001){e=1} END{exit e}' "$T/a/timeseries.csv" \
  && ok "thrust 10 N before pi/w, 20 N after" || bad "thrust column values"
# negative control: the default run has no thrust column and no shaper block
"$BIN" --quiet --case 2 --duration 2 --out "$T/c"
! head -1 "$T/c/timeseries.csv" | grep -q thrust && ! grep -q '"shaper":' "$T/c/summary.json" \
  && ok "unshaped run: no thrust column, no shaper block" || bad "unshaped run carries shaper outputs"
# flexode-sweeper's burn.shaper (docs/shaping.md §7): a shaper needs its frequency
if [ -n "$SWEEPER" ]; then
  "$SWEEPER" --quiet --set burn.shaper=zv --out "$T/sw" > /dev/null 2> "$T/stderr"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$T/stderr")" -eq 1 ] && grep -q "burn.shaper_freq = 0: must be > 0 with burn.shaper = zv" "$T/stderr" && [ ! -e "$T/sw" ] \
    && ok "sweeper: burn.shaper=zv without a frequency -> $(cat "$T/stderr")" || bad "sweeper burn.shaper check (rc $rc: $(cat "$T/stderr"))"
  "$SWEEPER" --quiet --set burn.shaper=ramp --set burn.shaper_zeta=1.5 --out "$T/sw" > /dev/null 2> "$T/stderr"; rc=$?
  [ $rc -eq 2 ] && grep -q "burn.shaper_zeta = 1.5" "$T/stderr" && ok "sweeper: burn.shaper_zeta = 1.5 rejected" || bad "sweeper zeta check (rc $rc)"
fi
report

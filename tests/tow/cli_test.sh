#!/usr/bin/env bash
# tests/tow/cli_test.sh — flexode-tow's command-line contract (README.md,
# "Command line and outputs"): help/version, bad input -> exit 2 with one line
# naming the problem and nothing written, numerical failure -> exit 1 keeping
# the CSV, determinism, and run.cfg reproducing a run.
set -u
BIN="$1"
source "$(dirname "$0")/../cli_lib.sh"
"$BIN" --help > "$T/help" 2>&1 && grep -q -- "--case" "$T/help" && ok "--help exits 0 and lists --case" || bad "--help"
"$BIN" --version > "$T/ver" 2>&1 && grep -q "flexode-tow" "$T/ver" && ok "--version" || bad "--version"
"$BIN" --help-keys | grep -q "tether.ct" && ok "--help-keys lists tether.ct" || bad "--help-keys"
# bad input: exit 2, exactly one line on stderr that contains the expected words, no output dir
expect2 "tether.foo: unknown key"      --set tether.foo=1
expect2 "tether.ct = abc"              --set tether.ct=abc
expect2 "tug.mass = -5: must be > 0"   --set tug.mass=-5
expect2 "tether.ct = 0: must be > 0"   --set tether.ct=0
expect2 "panel.ej = nan"               --set panel.ej=nan
expect2 "debris.mass = inf"            --set debris.mass=inf
expect2 "tether.attach = 1,2"          --set tether.attach=1,2
expect2 "case = 7"                     --case 7
expect2 "tether.model = rope"          --set tether.model=rope
expect2 "--config $T/missing.cfg"      --config "$T/missing.cfg"
expect2 "run.dt = 0: must be > 0"      --dt 0
expect2 "run.dt = -0.001"              --dt -0.001
expect2 "run.duration = 0"             --duration 0
expect2 "--bogus: unknown option"      --bogus
expect2 "--set: missing value"         --set
printf 'tether = { ct = "stiff"; };\n' > "$T/bad.cfg"
expect2 "line 1"                       --config "$T/bad.cfg"
# unwritable --out: a path below a regular file (root ignores permission bits)
touch "$T/afile"
"$BIN" --quiet --duration 1 --out "$T/afile/sub" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l < "$T/stderr")" -eq 1 ] && grep -q -- "--out" "$T/stderr" \
  && ok "unwritable --out -> $(cat "$T/stderr")" || bad "unwritable --out (rc $rc: $(cat "$T/stderr"))"

# numerical failure: a 0.1 s step is far past panel mode 3's stability limit 2/omega3 = 0.06 s
"$BIN" --quiet --dt 0.1 --duration 200 --set panel.break_q=inf --out "$T/blow" 2> "$T/stderr"; rc=$?
rows=$(wc -l < "$T/blow/timeseries.csv" 2>/dev/null || echo 0)
if [ $rc -eq 1 ] && grep -q "step" "$T/stderr" && [ "$rows" -gt 1 ] && grep -q '"failed"' "$T/blow/summary.json"; then
  ok "numerical blow-up exits 1, says where ($(head -1 "$T/stderr")), keeps $rows CSV lines"
else
  bad "blow-up: rc $rc, rows $rows, stderr: $(cat "$T/stderr")"
fi

# determinism: the same inputs give the same bytes
"$BIN" --quiet --case 2 --duration 80 --out "$T/d1" && "$BIN" --quiet --case 2 --duration 80 --out "$T/d2"
cmp -s "$T/d1/timeseries.csv" "$T/d2/timeseries.csv" && cmp -s "$T/d1/events.csv" "$T/d2/events.csv" \
  && ok "two runs write byte-identical timeseries.csv and events.csv" || bad "determinism"
grep -v wall_s "$T/d1/summary.json" | grep -v real_time > "$T/s1"; grep -v wall_s "$T/d2/summary.json" | grep -v real_time > "$T/s2"
cmp -s "$T/s1" "$T/s2" && ok "summary.json identical but for wall-clock figures" || bad "summary determinism"
# a negative control for the comparison itself: a different case must differ
"$BIN" --quiet --case 3 --duration 80 --out "$T/d3"
cmp -s "$T/d1/timeseries.csv" "$T/d3/timeseries.csv" && bad "case 3 equals case 2?" || ok "negative control: case 3 differs"

# run.cfg reproduces the run, overrides included
"$BIN" --quiet --case 2 --set tether.dt=3.5 --set panel.zeta=0.01 --duration 30 --out "$T/r1"
"$BIN" --quiet --config "$T/r1/run.cfg" --out "$T/r2"
cmp -s "$T/r1/timeseries.csv" "$T/r2/timeseries.csv" && ok "rerun from run.cfg is byte-identical" || bad "run.cfg rerun"
grep -q "ct = 1558" "$T/r1/run.cfg" && grep -q 'mount = "fore"' "$T/r1/run.cfg" && ok "run.cfg states case 2's ct and mount" || bad "run.cfg contents"

# outputs of the contract
for f in timeseries.csv events.csv summary.json run.cfg plots/tow.png plots/deflection.png plots/tension.png plots/phi.png plots/distance.png plots/energy.png; do
  [ -s "$T/d1/$f" ] || { bad "missing $f"; continue; }
done
head -1 "$T/d1/timeseries.csv" | grep -q "^t,x,y,z,tug_x,tug_y,tug_z,tension,length,phi_deg" && ok "timeseries header" || bad "header"
grep -q "panel_break" "$T/d1/events.csv" && ok "events.csv logs panel_break" || bad "events"

report

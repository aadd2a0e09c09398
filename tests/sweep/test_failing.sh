#!/usr/bin/env bash
# A point that fails does not stop the others and is recorded with its exit
# status and the scenario's message (issue 6). Oracle: fake_scenario.c's
# documented behaviour: x = oops -> exit 2 "fake: x = oops: not a finite number";
# mode = numeric -> exit 1 "fake: step 3: ..."; mode = crash -> abort(), SIGABRT (6).
source "$(dirname "$0")/lib.sh" "$@"
cat > bad.cfg <<CFG
scenario = "$FAKE";
grid = (
  { key = "mode"; values = ["ok", "numeric", "crash", "ok"]; },
  { key = "x"; values = (1, "oops", 3); }
);
collect = ["f"];
CFG
"$SWEEP" bad.cfg --out s --jobs 2 2> s.err
check "sweep exits 0: every point ran" [ $? -eq 0 ]
P=s/points.csv
row() { awk -F, -v p=$1 'NR > 1 && $1 == p' $P; }
# points: index = 3 * mode index + x index; columns point,mode,x,f,fail,status,exit,signal,wall_s,message
for i in 1 4 7 10; do
  check "point $i (x = oops): failed, exit 2, message" \
    [ "$(row $i | cut -d, -f6-8)" = "failed,2," -a "$(row $i | cut -d, -f10-)" = "fake: x = oops: not a finite number" ]
done
for i in 3 5; do
  check "point $i (numeric): failed, exit 1, message" \
    [ "$(row $i | cut -d, -f6-8)" = "failed,1," -a "$(row $i | cut -d, -f10-)" = "fake: step 3: element fake: NaN in the state" ]
done
for i in 6 8; do
  check "point $i (crash): crashed, signal 6" [ "$(row $i | cut -d, -f6-8)" = "crashed,,6" ]
done
for i in 0 2 9 11; do
  check "point $i: ok with f = 2x" [ "$(row $i | cut -d, -f6)" = ok -a "$(row $i | awk -F, '{ print $4 == 2 * $3 }')" = 1 ]
done
check "summary counts 4 ok, 6 failed, 2 crashed" [ "$(jq -r '"\(.ok) \(.failed) \(.crashed) \(.pending)"' s/summary.json)" = "4 6 2 0" ]
check "stderr names the failed point" grep -q "point 000001 failed (exit 2): fake: x = oops" s.err
# failed points are results: a rerun does not retry them
FLEXODE_FAKE_LOG=$PWD/rerun.log "$SWEEP" bad.cfg --out s --no-check 2> /dev/null
check "rerun retries nothing" [ ! -e rerun.log ]
report

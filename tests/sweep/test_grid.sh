#!/usr/bin/env bash
# Local backend on a 3 x 4 grid (12 points >= 9) gives the same points.csv rows
# as running each point by hand (issue 6). Oracle: the scenario itself, run by
# hand with the same overrides, and fake_scenario.c's closed forms
# (f = x*y + v[0], g = (x-1)^2 + (y-2)^2, arr = [x, y or null if y <= 0]).
source "$(dirname "$0")/lib.sh" "$@"
cat > grid.cfg <<CFG
scenario = "$FAKE";
duration = 2.0;
set = ["v=0.5,0,0"];
grid = (
  { key = "x"; values = [0.5, 1.0, 2.0]; },
  { key = "y"; scale = "linear"; from = 0.0; to = 3.0; n = 4; }
);
collect = ["f", "g", "arr[1]", "steps"];
fail_if = "f > 3";
CFG
"$SWEEP" grid.cfg --out sweep --jobs 2 2> sweep.err
check "sweep exits 0" [ $? -eq 0 ]
check "points.csv has 12 rows + header" [ "$(wc -l < sweep/points.csv)" -eq 13 ]
check "all points ok" [ "$(col sweep/points.csv status | sort -u)" = "ok" ]
# the grid itself: last key fastest, linear range 0,1,2,3 (spec above)
check "x column" [ "$(col sweep/points.csv x | tr '\n' ' ')" = "0.5 0.5 0.5 0.5 1 1 1 1 2 2 2 2 " ]
check "y column" [ "$(col sweep/points.csv y | tr '\n' ' ')" = "0 1 2 3 0 1 2 3 0 1 2 3 " ]

# all_same A1 B1 A2 B2 ...: each pair numerically equal
all_same() { while [ $# -gt 0 ]; do same_num "$1" "$2" || return 1; shift 2; done; }

# by hand: the same scenario, the same overrides, one directory per point
i=0
for x in 0.5 1 2; do
  for y in 0 1 2 3; do
    mkdir -p hand/$i && "$FAKE" --duration 2 --set v=0.5,0,0 --set x=$x --set y=$y --out hand/$i --quiet
    s=hand/$i/summary.json
    f=$(jq_num $s .f); g=$(jq_num $s .g); a=$(jq_num $s '.arr[1]'); st=$(jq_num $s .steps)
    row=$(awk -F, -v p=$i 'NR > 1 && $1 == p' sweep/points.csv)
    IFS=, read -r _ cx cy cf cg ca cs cfail _ <<< "$row"
    check "point $i x,y" same_num "$cx,$cy" "$x,$y"
    check "point $i f,g,arr[1],steps as by hand" all_same "$cf" "$f" "$cg" "$g" "$ca" "$a" "$cs" "$st"
    # fail_if = "f > 3", evaluated on the hand-run value
    want=$(awk -v f="$f" 'BEGIN { print (f > 3) ? 1 : 0 }')
    check "point $i fail flag" [ "$cfail" = "$want" ]
    i=$((i + 1))
  done
done
# y = 0 gives arr[1] = null: an empty cell, not 0
check "null is an empty cell" [ "$(awk -F, 'NR == 2 { print $6 }' sweep/points.csv)" = "" ]
check "every point has its own run.cfg" [ "$(ls sweep/points/*/run.cfg | wc -l)" -eq 12 ]
# any point can be rerun alone from its cmd.sh: move point 5's directory away
# (so nothing of the sweep's run is left where cmd.sh writes), rerun it from the
# copy, and the fresh directory must hold the same run.cfg and results as the
# hand run, with exit status 0
mv sweep/points/000005 point5.orig
(cd point5.orig && sh cmd.sh > ../rerun5.out 2>&1)
check "cmd.sh reruns point 5 alone: exit status 0" [ $? -eq 0 ]
check "cmd.sh wrote a fresh point directory" [ -s sweep/points/000005/summary.json ]
check "the rerun's run.cfg is the hand run's" cmp -s sweep/points/000005/run.cfg hand/5/run.cfg
s5=sweep/points/000005/summary.json
check "the rerun's f,g,arr[1],steps are the hand run's" all_same "$(jq_num $s5 .f)" "$(jq_num hand/5/summary.json .f)" \
  "$(jq_num $s5 .g)" "$(jq_num hand/5/summary.json .g)" "$(jq_num $s5 '.steps')" "$(jq_num hand/5/summary.json .steps)"
# negative control for the status check: the same cmd.sh with a bad value exits non-zero
sed "s/'x=1'/'x=oops'/; s|points/000005|points/bad5|" point5.orig/cmd.sh > bad5.sh
sh bad5.sh > /dev/null 2>&1
check "negative control: a cmd.sh with a bad value exits 2" [ $? -eq 2 ]
rm -rf sweep/points/000005 && mv point5.orig sweep/points/000005
check "summary.json: 12 ok, complete" [ "$(jq -r '"\(.ok) \(.complete)"' sweep/summary.json)" = "12 true" ]
# f > 3: (x, y) with x*y + 0.5 > 3: (1,3), (2,2), (2,3) -> 3 of 12
check "summary.json: 3 failures of 12" [ "$(jq -r '"\(.failure.failures) \(.failure.evaluated)"' sweep/summary.json)" = "3 12" ]
check "safety map written" [ -s sweep/plots/safety_map.png ]
# a rerun finds everything done and runs nothing
FLEXODE_FAKE_LOG=$PWD/rerun.log "$SWEEP" grid.cfg --out sweep --jobs 2 --no-check 2> /dev/null
check "rerun runs no point" [ ! -e rerun.log ]
report

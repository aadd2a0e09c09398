#!/usr/bin/env bash
# The spec is checked up front (issue 6, README.md's contract): a bad spec or
# option exits 2 with one line naming the key, the value and the reason,
# before anything runs (the fixture's log stays empty, --out is not created).
# Expected texts: spec.c's and main.c's messages; the scenario's own message
# for a value only it can judge (fake_scenario.c: "x = oops: not a finite number").
source "$(dirname "$0")/lib.sh" "$@"
export FLEXODE_FAKE_LOG=$PWD/ran.log
base="scenario = \"$FAKE\"; collect = [\"f\"];"
ok_grid='grid = ( { key = "x"; values = [1.0, 2.0]; } );'

no_point_ran() { [ ! -e ran.log ] || ! grep -q '^start [0-9]' ran.log; }
one_line_with() { [ "$(wc -l < "$1")" -eq 1 ] && grep -qF -- "$2" "$1"; }

# expect_2 NAME EXPECTED-TEXT SPEC-BODY [OPTIONS...]
expect_2() {
  local name=$1 want=$2 body=$3
  shift 3
  printf '%s\n' "$body" > $name.cfg
  rm -f ran.log
  "$SWEEP" $name.cfg --out out_$name "$@" 2> $name.err > /dev/null
  local rc=$?
  check "$name: exit 2 (got $rc)" [ $rc -eq 2 ]
  check "$name: one line naming it: $(head -c 160 $name.err)" one_line_with $name.err "$want"
  check "$name: nothing created" [ ! -e out_$name ]
  check "$name: no point ran (only check runs)" no_point_ran
}
expect_2 unknown_top 'grdi: unknown key in the spec' "$base grdi = 1;"
expect_2 unknown_axis 'grid[0].scael: unknown key in the spec' "$base grid = ( { key = \"x\"; scael = \"log\"; } );"
expect_2 empty_range 'grid[0].n = 0: empty range' "$base grid = ( { key = \"x\"; scale = \"linear\"; from = 0.0; to = 1.0; n = 0; } );"
expect_2 empty_values 'grid[0].values = []: empty range' "$base grid = ( { key = \"x\"; values = []; } );"
expect_2 log_zero 'grid[0].from = 0: a log range needs from > 0' "$base grid = ( { key = \"x\"; scale = \"log\"; from = 0.0; to = 1.0; n = 3; } );"
expect_2 bad_dist 'montecarlo.keys[0].dist = "gauss": bad distribution' \
  "$base montecarlo = { seed = 1; draws = 3; keys = ( { key = \"x\"; dist = \"gauss\"; mean = 0.0; sd = 1.0; } ); };"
expect_2 bad_sd 'montecarlo.keys[0].sd = -1: bad distribution (must be >= 0)' \
  "$base montecarlo = { seed = 1; draws = 3; keys = ( { key = \"x\"; dist = \"normal\"; mean = 0.0; sd = -1.0; } ); };"
expect_2 wrong_param 'montecarlo.keys[0]: uniform takes only its own parameters' \
  "$base montecarlo = { seed = 1; draws = 3; keys = ( { key = \"x\"; dist = \"uniform\"; min = 0.0; max = 1.0; sd = 1.0; } ); };"
expect_2 no_exe 'scenario = "/nonexistent/flexode-x": not an executable' \
  "scenario = \"/nonexistent/flexode-x\"; collect = [\"f\"]; $ok_grid"
expect_2 bad_fail_if 'fail_if = "f >> 1"' "$base $ok_grid fail_if = \"f >> 1\";"
expect_2 syntax 'syntax error' "$base grid = ( { key = \"x\"; values = [1.0 2.0]; } );"
# only the scenario knows its keys: the check run of the first and last point asks it
expect_2 scenario_key 'the scenario rejects it: fake: zz = 1: unknown key' "$base grid = ( { key = \"zz\"; values = [1.0, 2.0]; } );"
expect_2 scenario_value 'point 1 (x=oops): the scenario rejects it: fake: x = oops: not a finite number' \
  "$base grid = ( { key = \"x\"; values = (1, \"oops\"); } );"
expect_2 collect_missing 'collect[0] = "nosuch": not in the scenario'"'"'s summary.json' \
  "scenario = \"$FAKE\"; collect = [\"nosuch\"]; $ok_grid"
expect_2 jobs_zero '--jobs = 0: must be an integer >= 1' "$base $ok_grid" --jobs 0
expect_2 bad_option '--jbos: unknown option' "$base $ok_grid" --jbos 2
# the check run itself is visible in the log as "start check", before the points
rm -f ran.log
printf '%s\n' "$base $ok_grid" > c.cfg
"$SWEEP" c.cfg --out c --quiet
check "a good spec: the check ran the scenario first" [ "$(head -1 ran.log)" = "start check" ]

# a different sweep into an existing DIR is refused, the old one kept
printf '%s\n' "$base $ok_grid" > one.cfg
printf '%s\n' "$base grid = ( { key = \"x\"; values = [1.0, 3.0]; } );" > two.cfg
"$SWEEP" one.cfg --out same --quiet
"$SWEEP" two.cfg --out same --quiet 2> two.err
check "other plan into the same DIR: exit 2" [ $? -eq 2 ]
check "... naming the reason" grep -q 'holds a different sweep' two.err
check "... old sweep untouched" [ "$(col same/points.csv x | tr '\n' ' ')" = "1 2 " ]
report

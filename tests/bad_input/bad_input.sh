#!/usr/bin/env bash
# tests/bad_input/bad_input.sh — the bad-input contract (README "Scenarios",
# docs/robustness.md) over all six executables: every case must exit 2, print
# exactly one line on stderr containing each expected text (the option or key,
# the value as given, the reason), and create nothing (the case's directory,
# TMPDIR included, holds the same entries afterwards). The cases include every
# bad input listed in issue 12. Negative control at the end: a good run in the
# same harness must fail the "nothing created" check, so the check can fail.
set -u
TOW=$1 SWEEPER=$2 FID=$3 MISSION=$4 SWEEP=$5 IMGDIFF=$6
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
W=$(mktemp -d)
trap 'umount "$W/ro" 2>/dev/null; rm -rf "$W"' EXIT
pass=0 fail=0 n=0

# inputs (made once, before any snapshot)
cd "$W"
mkdir cfgdir
printf 'tug = { mass = true; };\n' > bool.cfg
printf 'case = true;\n' > casebool.cfg
printf 'tug = { mass = "heavy"; };\n' > str.cfg
printf 'tether = { model = 5; };\n' > modelnum.cfg
printf 'tug = {\n  mass = 500.0;\n  mass = 600.0;\n};\n' > dup.cfg
printf 'tug = { mass = 500.0 \n' > syntax.cfg
printf 'frame = { mass = false; };\n' > swbool.cfg
printf 'phasing_revs = "abc";\n' > m_revs.cfg
printf 'deorbit = { at = 5; };\n' > m_at.cfg
printf 'phasing_revs = 2.5;\n' > m_trunc.cfg
printf 'targets = ( { name = 5; mass = 1000.0; alt_p = 700e3; i_deg = 98.0; } );\n' > m_name.cfg
printf 'targets = ( { name = "x"; mass = 1000.0; alt_p = 700e3; i_deg = 500.0; } );\n' > m_incl.cfg
printf 'targets = ( { name = "x"; mass = -1.0; alt_p = 700e3; i_deg = 98.0; } );\n' > m_mass.cfg
printf 'targets = ( { name = "x"; mass = 1.0; alt_p = 700e3; i_deg = 98.0; colour = 1; } );\n' > m_unknown.cfg
printf 'sweeper = { fuel = true; };\n' > m_bool.cfg
# flexode-run scenes (the scene parser: engine/scene_file.c, engine/scene.c)
SB='bodies = { tug = { mass = 5.0; }; debris = { mass = 10.0; }; };'
printf '%s tethers = { main = { a = "debris"; b = "tug"; l0 = true; }; };\n' "$SB" > r_bool.cfg
printf 'bodies = { tug = { mass = 5.0; collide = true; }; };\n' > r_collide.cfg
printf '%s tethers = { main = { a = "debris"; b = "tug"; ct = "stiff"; }; };\n' "$SB" > r_str.cfg
printf '%s tethers = { main = { a = "debris"; b = "tug"; model = 5; }; };\n' "$SB" > r_num_str.cfg
printf 'bodies = { tug = {\n  mass = 5.0;\n  mass = 6.0;\n}; };\n' > r_dupkey.cfg
printf 'bodies = { tug = { mass = 5.0; }; };\nbodies = { tug2 = { mass = 6.0; }; };\n' > r_dupsec.cfg
printf 'bodies = { tug = { mass = 5.0; }; };\ntethers = { tug = { a = "tug"; b = "tug"; }; };\n' > r_dupelem.cfg
printf '%s tethers = { main = { a = "debris"; b = "ghost"; }; };\n' "$SB" > r_ref.cfg
printf '%s thrusters = { push = { body = "nobody"; force = [1.0, 0.0, 0.0]; }; };\n' "$SB" > r_thref.cfg
printf '%s appendages = { p = { host = "nohost"; }; };\n' "$SB" > r_host.cfg
printf 'bodies = { tug = { mass = 1e300; }; };\n' > r_oob.cfg
printf 'bodies = { tug = { mass = 5.0; }; }; run = { dt = -1.0; };\n' > r_dt.cfg
printf '%s tethers = { main = { a = "debris"; b = "tug"; segments = 100000; }; };\n' "$SB" > r_seg.cfg
printf 'bodies = { tug = { mass = 5.0; shape = "cube\001x"; }; };\n' > r_ctrl.cfg
printf 'bodies = { tug = { mass = 5.0; shape = "%s"; }; };\n' "$(head -c 10000 /dev/zero | tr '\0' a)" > r_long.cfg
printf 'bodies = { tug = { mass = 5.0; dims = 1.0; }; };\n' > r_vec_scalar.cfg
printf 'bodies = { tug = { mass = 5.0; }; }; ropes = { r = { l0 = 1.0; }; };\n' > r_section.cfg
printf 'bodies = { tug = { mass = 5.0 \n' > r_syntax.cfg
# arrays and lists: an element of the wrong type names the element with its index,
# its value and the reason; a mixed array [1.0, true, 0.0], which libconfig refuses
# without naming it, included (engine/config.c fx_config_read_file)
printf 'bodies = { tug = { mass = 5.0; pos = [1.0, true, 0.0]; }; };\n' > r_arr_bool.cfg
printf 'bodies = { tug = { mass = 5.0; pos = [1.0, "x", 0.0]; }; };\n' > r_arr_str.cfg
printf 'bodies = { tug = { mass = 5.0; pos = (1.0, true, 0.0); }; };\n' > r_list_bool.cfg
printf 'bodies = { tug = { mass = 5.0; pos = [true, false, true]; }; };\n' > r_arr_allbool.cfg
printf 'bodies = { tug = { mass = 5.0; pos = (1.0, { a = 1; }, 0.0); }; };\n' > r_list_group.cfg
printf 'bodies = { tug = { mass = 5.0; channels = ["x", 5]; }; };\n' > r_ch_num.cfg
printf 'bodies = { tug = { mass = 5.0; }; };\nrender = { up = [0.0, false, 1.0]; };\n' > r_render_arr.cfg
printf '# a comment [ with a "quote\n%s\n/* [x] */ thrusters = { p = { body = "tug"; force = [1.0, "a]b", 0.0]; }; };\n' "$SB" > r_thr_arr.cfg
printf 'bodies = { tug = { mass = 5.0; pos = [1.0, true, 0.0]; };\n  shape = ; };\n' > r_arr_syntax.cfg
printf 'tether = { attach = [1.0, true, 0.0]; };\n' > t_arr_bool.cfg
printf 'tether = { attach = (1.0, "x", 0.0); };\n' > t_list_str.cfg
printf 'debris = { dims = [0.6, "long", 0.0]; };\n' > sw_arr_str.cfg
printf 'targets = ( { name = "x"; mass = [1.0, true]; alt_p = 700e3; i_deg = 98.0; } );\n' > m_tgt_arr.cfg
# campaigns: booleans and strings where numbers belong (one shared conversion, engine/config.c)
CLEO=$ROOT/scenarios/campaigns/leo_upper_stages.cfg
if [ -f "$CLEO" ]; then
  sed 's/mass = 1000.0; altitude = 800e3/mass = true; altitude = 800e3/' "$CLEO" > c_tbool.cfg
  sed 's/^fuel = 200.0;/fuel = true;/' "$CLEO" > c_fbool.cfg
  sed 's/phasing_revs = 15;/phasing_revs = "15";/' "$CLEO" > c_revs_str.cfg
  sed 's/^fuel = 200.0;/fuel = 200.0; sweeper = { membrane = { nodes = true; }; };/' "$CLEO" > c_swbool.cfg
  sed 's/dims = \[1.22, 5.97, 0.0\]/dims = [1.22, true, 0.0]/' "$CLEO" > c_dims_arr.cfg
  sed 's/^fuel = 200.0;/fuel = 200.0; sweeper = { debris = { spin = [0.0, true, 0.0]; }; };/' "$CLEO" > c_sw_arr.cfg
  { cat "$CLEO"; printf 'sweeper_set = ["membrane.nodes=21", 5];\n'; } > c_set_arr.cfg
fi
base="scenario = \"$TOW\"; collect = [\"max_abs_q\"];"
printf '%s grid = ( { key = "tether.ct"; scale = "linear"; from = "abc"; to = 2.0; n = 2; } );\n' "$base" > s_from.cfg
printf '%s duration = -1.0; grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$base" > s_dur.cfg
printf '%s grid = ( { key = "tether.ct"; values = [1000.0]; } ); fail_if = "max_abs_q >> 1";\n' "$base" > s_fail.cfg
printf '%s grdi = 1;\n' "$base" > s_unknown.cfg
printf '%s grid = ( { key = "tether.ct"; from = 1.0; to = 2.0; n = 3; } );\n' "$base" > s_noscale.cfg
printf '%s grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$base" > s_ok.cfg
printf '%s set = ["tug.mass=1\n2"]; grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$base" > s_setnl.cfg
printf '%s grid = ( { key = "tether.ct"; values = [1000.0, true]; } );\n' "$base" > s_vals_arr.cfg
printf 'scenario = "%s"; collect = ["max_abs_q", 5]; grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$TOW" > s_coll_arr.cfg
printf '%s set = ["tug.mass=5", true]; grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$base" > s_set_arr.cfg
printf '%s args = [1, 2]; grid = ( { key = "tether.ct"; values = [1000.0]; } );\n' "$base" > s_args_num.cfg
printf 'not a png\n' > notpng.png
head -c 300 /dev/zero | tr '\0' a > long300
LONG_NAME=$(cat long300)
KEY10K=$(head -c 10000 /dev/zero | tr '\0' k)
VAL10K=$(head -c 10000 /dev/zero | tr '\0' 1)
touch afile
mkdir ro
RO=0
if mount -t tmpfs -o ro,size=64k tmpfs "$W/ro" 2>/dev/null; then RO=1; fi
export TMPDIR=$W/tmp
mkdir -p "$TMPDIR"

snapshot() { (cd "$W" && find . ! -name 'snap.*' ! -name err | sort) > "$1.tmp" && mv "$1.tmp" "$1"; }

# expect NAME "TEXT1|TEXT2|..." EXE ARGS...   (an --out of ./o_NAME is the caller's to add)
expect() {
  local name=$1 want=$2 exe=$3
  shift 3
  n=$((n + 1))
  snapshot "$W/snap.before"
  (cd "$W" && "$exe" "$@" > /dev/null 2> "$W/err" < /dev/null)
  local rc=$? lines problems=""
  lines=$(wc -l < "$W/err")
  snapshot "$W/snap.after"
  [ $rc -eq 2 ] || problems+=" exit $rc;"
  [ "$lines" -eq 1 ] || problems+=" $lines stderr lines;"
  local IFS='|'
  for t in $want; do grep -qF -- "$t" "$W/err" || problems+=" no '$t';"; done
  unset IFS
  cmp -s "$W/snap.before" "$W/snap.after" || problems+=" created: $(comm -13 "$W/snap.before" "$W/snap.after" | head -3 | tr '\n' ' ');"
  if [ -z "$problems" ]; then pass=$((pass + 1)); echo "ok   $name: $(head -c 200 "$W/err")"
  else fail=$((fail + 1)); echo "FAIL $name:$problems stderr: $(head -c 300 "$W/err")"; fi
}

# ---- flexode-tow (issue 12's cases first) ----
expect tow_mass_1e308   "tug.mass|1e308|physical range"      "$TOW" --duration 1 --set tug.mass=1e308 --out o
expect tow_mass_1e200   "tug.mass|1e200|physical range"      "$TOW" --duration 1 --set tug.mass=1e200 --out o
expect tow_inertia_huge "debris.inertia|1e200|physical range" "$TOW" --set debris.inertia=1e200,8000,8000 --out o
expect tow_dur_1e308    "run.duration|1e308"                 "$TOW" --duration 1e308 --out o
expect tow_attach_1e308 "tether.attach|1e308,0,0"            "$TOW" --set tether.attach=1e308,0,0 --out o
expect tow_mass_tiny    "tug.mass|1e-300|physical range"     "$TOW" --set tug.mass=1e-300 --out o
expect tow_steps        "run.duration|steps"                 "$TOW" --duration 1e8 --dt 1e-6 --out o
expect tow_bool         "tug.mass|true|boolean"              "$TOW" --config bool.cfg --out o
expect tow_case_bool    "case|true|boolean"                  "$TOW" --config casebool.cfg --out o
expect tow_string_num   "tug.mass|heavy|string"              "$TOW" --config str.cfg --out o
expect tow_num_string   "tether.model|5|a number where a string" "$TOW" --config modelnum.cfg --out o
expect tow_dup          "mass|duplicate|line 3"              "$TOW" --config dup.cfg --out o
expect tow_syntax       "syntax.cfg|line"                    "$TOW" --config syntax.cfg --out o
expect tow_config_dir   "cfgdir|is a directory"              "$TOW" --config cfgdir --out o
expect tow_config_miss  "missing.cfg|No such file"           "$TOW" --config missing.cfg --out o
expect tow_newline_val  'tether.model|a\nb|must be one of'   "$TOW" --set "tether.model=a
b" --out o
expect tow_newline_out  'x\ny|Not a directory'               "$TOW" --out "afile/x
y"
expect tow_long_key     "key too long|10000"                 "$TOW" --set "$KEY10K=1" --out o
expect tow_long_val     "tug.mass|too long|10000"            "$TOW" --set "tug.mass=$VAL10K" --out o
expect tow_long_choice  "tether.model|too long"              "$TOW" --set "tether.model=$VAL10K" --out o
expect tow_out_option   "--out|--quiet|missing value"        "$TOW" --out --quiet
expect tow_set_option   "--set|--frames|missing value"       "$TOW" --set --frames --out o
expect tow_out_long     "--out|File name too long"           "$TOW" --duration 1 --out "n1/n2/$LONG_NAME"
expect tow_out_toolong  "--out|path too long"                "$TOW" --out "$(printf 'd/%.0s' $(seq 1 600))x"
expect tow_out_file     "--out|afile|not a directory"        "$TOW" --out afile
[ $RO = 1 ] && expect tow_out_ro "--out|ro|Read-only"       "$TOW" --out ro/x
expect tow_case         "case = 4|between 1 and 3"              "$TOW" --case 4 --out o
expect tow_neg          "tug.mass = -5|must be > 0"          "$TOW" --set tug.mass=-5 --out o
expect tow_nan          "panel.ej = nan|not a number"        "$TOW" --set panel.ej=nan --out o
expect tow_inf          "debris.mass = inf|finite"           "$TOW" --set debris.mass=inf --out o
expect tow_dt0          "run.dt = 0|must be > 0"             "$TOW" --dt 0 --out o
expect tow_dt_neg       "run.dt = -1"                        "$TOW" --dt -1 --out o
expect tow_unknown_key  "nosuch.key|unknown key"             "$TOW" --set nosuch.key=1 --out o
expect tow_no_eq        "tug.mass|expected key=value"        "$TOW" --set tug.mass --out o
expect tow_unknown_opt  "--bogus|unknown option"             "$TOW" --bogus
expect tow_missing_val  "--duration|missing value"           "$TOW" --duration
expect tow_size         "--size 10x10|16..8192"              "$TOW" --size 10x10 --out o
expect tow_fps          "--fps 0|(0, 1000]"                  "$TOW" --fps 0 --out o
expect tow_tether       "tether.model = rope|must be one of" "$TOW" --tether rope --out o
expect tow_int          "tether.segments = 2.5|integer"      "$TOW" --set tether.segments=2.5 --out o
expect tow_vec          "tug.thrust = 1,2|three numbers"     "$TOW" --set tug.thrust=1,2 --out o
expect tow_range        "panel.count = 3|between 0 and 2"    "$TOW" --set panel.count=3 --out o
expect tow_follow       "render.follow = nobody|no body"     "$TOW" --frames --set render.follow=nobody --out o
expect tow_arr_bool     "t_arr_bool.cfg (line 1)|tether.attach[1] = true|must be a number (m)" "$TOW" --config t_arr_bool.cfg --out o
expect tow_list_str     'tether.attach[1] = "x"|must be a number (m)' "$TOW" --config t_list_str.cfg --out o
expect tow_ctrl_key     'ab\x01c|unknown key'                "$TOW" --set "$(printf 'ab\001c')=1" --out o

# ---- flexode-sweeper ----
expect sw_mass0         "debris.mass = 0|must be > 0"        "$SWEEPER" --set debris.mass=0 --out o
expect sw_model         "model = 4d|must be one of"          "$SWEEPER" --model 4d --out o
expect sw_nodes         "membrane.nodes = 2|between"         "$SWEEPER" --nodes 2 --out o
expect sw_bool          "frame.mass|false|boolean"           "$SWEEPER" --config swbool.cfg --out o
expect sw_out_option    "--out|--frames|missing value"       "$SWEEPER" --out --frames
expect sw_arr_str       'debris.dims[1] = "long"|must be a number (m)' "$SWEEPER" --config sw_arr_str.cfg --out o
expect sw_isp           "module.isp = -inf"                  "$SWEEPER" --set module.isp=-inf --out o
expect sw_fuel_huge     "module.fuel|1e300|physical range"   "$SWEEPER" --set module.fuel=1e300 --out o

# ---- flexode-fidelity ----
expect fid_jobs         "fidelity.jobs = 100|between"        "$FID" --jobs 100 --out o
expect fid_case         "case = 7|between 1 and 3"              "$FID" --case 7 --out o
expect fid_workload     "fidelity.workload = nope"           "$FID" --workload nope --out o
expect fid_out_option   "--out|--quiet|missing value"        "$FID" --out --quiet
expect fid_config_dir   "cfgdir|is a directory"              "$FID" --config cfgdir --out o

# ---- flexode-mission (issue 12's cases) ----
expect m_revs_string    'phasing_revs|"abc"|a string where an integer' "$MISSION" --config m_revs.cfg --out o
expect m_at_number      "deorbit.at|5|a number where a string" "$MISSION" --config m_at.cfg --out o
expect m_name_number    "targets[0].name|5|a number where a string" "$MISSION" --config m_name.cfg --out o
expect m_revs_trunc     "phasing_revs = 2.5|integer"         "$MISSION" --config m_trunc.cfg --out o
expect m_incl_500       "targets[0].i_deg|500|between 0 and 180" "$MISSION" --config m_incl.cfg --out o
expect m_mass_neg       "targets[0].mass|-1|between"         "$MISSION" --config m_mass.cfg --out o
expect m_unknown        "targets[0].colour|unknown key"      "$MISSION" --config m_unknown.cfg --out o
expect m_bool           "sweeper.fuel|true|boolean"          "$MISSION" --config m_bool.cfg --out o
expect m_target_arr     "targets[0].mass|[...]|where a number (kg) belongs" "$MISSION" --config m_tgt_arr.cfg --out o
expect m_set_incl       "parking.i_deg = 500|between 0 and 180" "$MISSION" --set parking.i_deg=500 --out o
expect m_set_unknown    "nosuch|unknown key"                 "$MISSION" --set nosuch=1 --out o
expect m_config_miss    "missing.cfg|No such file"           "$MISSION" --config missing.cfg --out o
expect m_config_dir     "cfgdir|is a directory"              "$MISSION" --config cfgdir --out o
expect m_out_option     "--out|--quiet|missing value"        "$MISSION" --out --quiet
expect m_frames         "--frames|no frames"                 "$MISSION" --frames --out o

# ---- flexode-sweep ----
expect sweep_from_str   'grid[0].from = "abc"|finite number' "$SWEEP" s_from.cfg --out o
expect sweep_dur_neg    "duration = -1|must be > 0"          "$SWEEP" s_dur.cfg --out o
expect sweep_fail_if    "fail_if|max_abs_q >> 1"             "$SWEEP" s_fail.cfg --out o
expect sweep_unknown    "grdi|unknown key"                   "$SWEEP" s_unknown.cfg --out o
expect sweep_no_scale   "grid[0]|need scale"                 "$SWEEP" s_noscale.cfg --out o
expect sweep_out_file   "--out afile|not a directory"        "$SWEEP" s_ok.cfg --out afile
[ $RO = 1 ] && expect sweep_out_ro "--out ro/x|not writable" "$SWEEP" s_ok.cfg --out ro/x
expect sweep_out_option "--out|--quiet|missing value"        "$SWEEP" s_ok.cfg --out --quiet
expect sweep_spec_miss  "missing.cfg"                        "$SWEEP" missing.cfg --out o
expect sweep_jobs0      "--jobs = 0|integer >= 1"            "$SWEEP" s_ok.cfg --out o --jobs 0
expect sweep_unknown_op "--bogus|unknown option"             "$SWEEP" s_ok.cfg --out o --bogus
expect sweep_out_long   "--out|File name too long"           "$SWEEP" s_ok.cfg --out "n1/n2/$LONG_NAME"
expect sweep_no_out     "--out|missing"                      "$SWEEP" s_ok.cfg
expect sweep_values_arr "grid[0].values[1] = true|must be a number or a string" "$SWEEP" s_vals_arr.cfg --out o
expect sweep_collect_arr "collect[1] = 5|must be a string"   "$SWEEP" s_coll_arr.cfg --out o
expect sweep_set_arr    "set[1] = true|must be a string"     "$SWEEP" s_set_arr.cfg --out o
expect sweep_args_num   "args[0] = 1|must be a string"       "$SWEEP" s_args_num.cfg --out o
expect sweep_set_newline 'tug.mass=1\n2|tabs or newlines'    "$SWEEP" s_setnl.cfg --out o

# ---- flexode-campaign (beside flexode-tow) ----
CAMP=$(dirname "$TOW")/flexode-campaign
LEO=$ROOT/scenarios/campaigns/leo_upper_stages.cfg
if [ -x "$CAMP" ] && [ -f "$LEO" ]; then
  expect camp_out_option "--out|--quiet|missing value"       "$CAMP" "$LEO" --out --quiet
  expect camp_config_dir "cfgdir|is a directory"              "$CAMP" cfgdir --out o
  expect camp_fuel_huge  "fuel|1e308|physical range"          "$CAMP" "$LEO" --set fuel=1e308 --out o
  expect camp_duration   "run.duration|1e+308|physical range" "$CAMP" "$LEO" --duration 1e308 --out o
  expect camp_target_bool "targets.1.mass|true|a boolean where a number" "$CAMP" c_tbool.cfg --out o
  expect camp_fuel_bool  "fuel|true|a boolean where a number"  "$CAMP" c_fbool.cfg --out o
  expect camp_revs_str   'campaign.phasing_revs|"15"|a string where an integer' "$CAMP" c_revs_str.cfg --out o
  expect camp_sweeper_bool "sweeper.membrane.nodes|true|a boolean" "$CAMP" c_swbool.cfg --out o
  expect camp_dims_arr   "c_dims_arr.cfg (line 42)|targets.2.dims[1] = true|must be a number (m)" "$CAMP" c_dims_arr.cfg --out o
  expect camp_sweeper_arr "sweeper.debris.spin[1] = true|must be a number" "$CAMP" c_sw_arr.cfg --out o
  expect camp_set_arr    'sweeper_set[1] = 5|expected "key=value"' "$CAMP" c_set_arr.cfg --out o
fi

# ---- flexode-run (beside flexode-tow): the scene parser (more scene errors: tests/scenes/errors.sh) ----
RUN=$(dirname "$TOW")/flexode-run
SCENE=$ROOT/scenarios/scenes/tow_case1.cfg
if [ -x "$RUN" ] && [ -f "$SCENE" ]; then
  expect run_out_option  "--out|--quiet|missing value"        "$RUN" "$SCENE" --out --quiet
  expect run_duration    "run.duration|1e308"                 "$RUN" "$SCENE" --duration 1e308 --out o
  expect run_bool        "tethers.main.l0 = true|a boolean where a number belongs" "$RUN" r_bool.cfg --out o
  expect run_collide_bool "bodies.tug.collide = true|a boolean where an integer" "$RUN" r_collide.cfg --out o
  expect run_string_num  'tethers.main.ct = "stiff"|a string where a number' "$RUN" r_str.cfg --out o
  expect run_num_string  "tethers.main.model = 5|a number where a string" "$RUN" r_num_str.cfg --out o
  expect run_dup_key     "r_dupkey.cfg:3|mass|duplicate"      "$RUN" r_dupkey.cfg --out o
  expect run_dup_section "r_dupsec.cfg:2|bodies|duplicate"    "$RUN" r_dupsec.cfg --out o
  expect run_dup_element "tethers.tug|already taken"          "$RUN" r_dupelem.cfg --out o
  expect run_ref_tether  'tethers.main.b = "ghost"|no such body' "$RUN" r_ref.cfg --out o
  expect run_ref_thrust  'thrusters.push.body = "nobody"|no such body' "$RUN" r_thref.cfg --out o
  expect run_ref_host    'appendages.p.host = "nohost"|no such body' "$RUN" r_host.cfg --out o
  expect run_mass_huge   "bodies.tug.mass|e+300|physical range" "$RUN" r_oob.cfg --out o
  expect run_dt_neg      "run.dt = -1|must be > 0"            "$RUN" r_dt.cfg --out o
  expect run_segments    "tethers.main.segments = 100000|between 1 and 2000" "$RUN" r_seg.cfg --out o
  expect run_ctrl_value  'bodies.tug.shape = cube\x01x|must be one of' "$RUN" r_ctrl.cfg --out o
  expect run_long_value  "bodies.tug.shape|bytes cut|too long (10000 characters)" "$RUN" r_long.cfg --out o
  expect run_vec_scalar  "bodies.tug.dims = 1|a number where a list of three numbers" "$RUN" r_vec_scalar.cfg --out o
  expect run_arr_bool    "r_arr_bool.cfg:1|bodies.tug.pos[1] = true|must be a number (m)" "$RUN" r_arr_bool.cfg --out o
  expect run_arr_str     'bodies.tug.pos[1] = "x"|must be a number (m)' "$RUN" r_arr_str.cfg --out o
  expect run_list_bool   "bodies.tug.pos[1] = true|must be a number (m)" "$RUN" r_list_bool.cfg --out o
  expect run_arr_allbool "bodies.tug.pos[0] = true|must be a number (m)" "$RUN" r_arr_allbool.cfg --out o
  expect run_list_group  "bodies.tug.pos[1] = {...}|must be a number (m)" "$RUN" r_list_group.cfg --out o
  expect run_channels_num "bodies.tug.channels[1] = 5|must be a string" "$RUN" r_ch_num.cfg --out o
  expect run_render_arr  "r_render_arr.cfg:2|render.up[1] = false|must be a number" "$RUN" r_render_arr.cfg --out o
  expect run_arr_quoted  'r_thr_arr.cfg:3|thrusters.p.force[1] = "a]b"|must be a number (N)' "$RUN" r_thr_arr.cfg --out o
  expect run_arr_syntax  "r_arr_syntax.cfg:2|syntax error"    "$RUN" r_arr_syntax.cfg --out o
  expect run_section     "ropes|unknown section"              "$RUN" r_section.cfg --out o
  expect run_syntax      "r_syntax.cfg:|syntax error"         "$RUN" r_syntax.cfg --out o
  expect run_scene_dir   "cfgdir|is a directory, not a scene file" "$RUN" cfgdir --out o
  expect run_scene_miss  "missing.cfg|No such file"           "$RUN" missing.cfg --out o
  expect run_no_scene    "no scene file|usage"                "$RUN" --out o
  expect run_set_unknown "bodies.ghost.mass|no body named ghost" "$RUN" "$SCENE" --set bodies.ghost.mass=1 --out o
  expect run_set_section "nosuch.x.y|unknown section"         "$RUN" "$SCENE" --set nosuch.x.y=1 --out o
  expect run_set_key     "bodies.tug.colour|unknown key of a body" "$RUN" "$SCENE" --set bodies.tug.colour=1 --out o
  expect run_set_bad     "bodies.tug.mass = abc|expected a number" "$RUN" "$SCENE" --set bodies.tug.mass=abc --out o
  expect run_set_bool    "bodies.tug.mass = true|expected a number" "$RUN" "$SCENE" --set bodies.tug.mass=true --out o
  expect run_set_range   "tethers.main.ct = -5|must be > 0"   "$RUN" "$SCENE" --set tethers.main.ct=-5 --out o
  expect run_set_newline 'bodies.tug.shape = a\nb|must be one of' "$RUN" "$SCENE" --set "bodies.tug.shape=a
b" --out o
  expect run_set_long    "bodies.tug.mass|too long|10000"     "$RUN" "$SCENE" --set "bodies.tug.mass=$VAL10K" --out o
  expect run_set_longkey "bytes cut|path too long"            "$RUN" "$SCENE" --set "$KEY10K=1" --out o
  expect run_set_option  "--set|--frames|missing value"       "$RUN" "$SCENE" --set --frames --out o
  expect run_dur_option  "--duration|--out|missing value"     "$RUN" "$SCENE" --duration --out o
  expect run_set_no_eq   "bodies.tug.mass|expected path=value" "$RUN" "$SCENE" --set bodies.tug.mass --out o
fi

# ---- flexode-imgdiff ----
expect img_one_arg      "a.png|expected two images"          "$IMGDIFF" a.png
expect img_no_arg       "expected two images"                "$IMGDIFF"
expect img_tol          "--tol bogus|expected"               "$IMGDIFF" notpng.png notpng.png --tol bogus
expect img_not_png      "notpng.png|not a readable PNG"      "$IMGDIFF" notpng.png notpng.png
expect img_three        "c.png|only two images"              "$IMGDIFF" a.png b.png c.png
expect img_out_option   "--out|--tol|missing value"          "$IMGDIFF" a.png b.png --out --tol

# negative control: a valid run must trip the "nothing created" check
snapshot "$W/snap.before"
(cd "$W" && "$TOW" --duration 0.01 --quiet --out o 2>/dev/null)
snapshot "$W/snap.after"
if cmp -s "$W/snap.before" "$W/snap.after"; then fail=$((fail + 1)); echo "FAIL control: a good run created nothing?"
else pass=$((pass + 1)); echo "ok   control: a good run is seen creating o/"; fi

# not bad input: a mixed array of numbers, which libconfig alone refuses, reads as
# the same floats (oracle: the run.cfg of [1.0, 0.5, 0.0], byte for byte)
printf 'tether = { attach = [1, 0.5, 0]; };\n' > "$W/t_mixnum.cfg"
printf 'tether = { attach = [1.0, 0.5, 0.0]; };\n' > "$W/t_float.cfg"
(cd "$W" && "$TOW" --duration 0.01 --quiet --config t_mixnum.cfg --out mix 2>/dev/null &&
            "$TOW" --duration 0.01 --quiet --config t_float.cfg --out flt 2>/dev/null)
if [ $? -eq 0 ] && grep -q "attach = \[1.0, 0.5, 0.0\]" "$W/mix/run.cfg" && cmp -s "$W/mix/run.cfg" "$W/flt/run.cfg"; then
  pass=$((pass + 1)); echo "ok   mixed number array [1, 0.5, 0] = [1.0, 0.5, 0.0] (run.cfg identical)"
else fail=$((fail + 1)); echo "FAIL mixed number array [1, 0.5, 0]: not read as [1.0, 0.5, 0.0]"; fi

echo "bad-input cases: $n, passed $pass, failed $fail (read-only mount: $RO)"
[ $fail -eq 0 ]

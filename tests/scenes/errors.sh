#!/usr/bin/env bash
# tests/scenes/errors.sh — scene-file errors (issue 9): each bad scene or
# --set exits 2 with exactly one stderr line naming the element, the key, the
# value and the reason, and writes nothing (no --out directory). The valid
# scene they are all made from runs (exit 0): the negative control.
# The sweeper's kinds (membranes, compliant pairs, thruster modules, the
# controller) are broken in the shipped sweeper scene by --set; its unbroken
# run is their negative control.
# Usage: errors.sh FLEXODE-RUN [SWEEPER.CFG]
set -u
RUN="$1"; SWCFG="${2:-}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0; n=0
D_TUG='mass = 500.0; inertia = [50.0, 50.0, 50.0]; at = "debris"; at_point = [1.0, 0.0, 0.0]; pos = [50.0, 0.0, 0.0]; shape = "sphere"; dims = [0.5, 0.0, 0.0];'
D_PANEL='host = "debris"; root = [0.8, 1.0, 0.0]; span = [0.0, 1.0, 0.0]; bend = [0.0, 0.0, 1.0];'
D_TETHER='model = "spring"; a = "debris"; a_point = [1.0, 0.0, 0.0]; b = "tug"; l0 = 50.0; ct = 1558.0;'
D_THRUST='body = "tug"; force = [20.0, 0.0, 0.0];'
mk() {
  cat <<CFG
bodies = {
  debris = { mass = 3000.0; inertia = [2000.0, 8000.0, 8000.0]; shape = "box"; dims = [2.0, 1.6, 1.6]; };
  tug = { ${TUG:-$D_TUG} };
  ${XBODY:-}
};
appendages = { p = { ${PANEL:-$D_PANEL} }; };
tethers = { main = { ${TETHER:-$D_TETHER} }; ${XTETHER:-} };
thrusters = { push = { ${THRUST:-$D_THRUST} }; };
run = { duration = 0.2; };
${EXTRA:-}
CFG
}
# expect WANT [env assignments...] -- [extra args]
expect2() {
  local want="$1"; shift
  n=$((n + 1))
  local f="$T/s$n.cfg" out="$T/out$n" args=()
  ( while [ $# -gt 0 ] && [ "$1" != "--" ]; do export "$1"; shift; done; mk > "$f" )
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do shift; done
  [ "${1:-}" = "--" ] && shift
  "$RUN" "$f" --quiet --out "$out" "$@" > /dev/null 2> "$T/err"
  local rc=$? lines
  lines=$(wc -l < "$T/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF -- "$want" "$T/err" && [ ! -e "$out" ]; then
    pass=$((pass + 1)); echo "ok   $(cat "$T/err")"
  else
    fail=$((fail + 1)); echo "FAIL want '$want': rc $rc, $lines lines: $(cat "$T/err"); out written: $([ -e "$out" ] && echo yes || echo no)"
  fi
}
# the negative control: the scene every case below breaks in one place runs
mk > "$T/good.cfg"
"$RUN" "$T/good.cfg" --quiet --out "$T/good" && [ -s "$T/good/summary.json" ] && { pass=$((pass+1)); echo "ok   the unbroken scene runs"; } \
  || { fail=$((fail+1)); echo "FAIL the unbroken scene does not run"; }

expect2 'tethers.main.ct = -5: must be > 0 (N/m)'                 -- --set tethers.main.ct=-5
expect2 'bodies.tug.mass = 0: must be > 0 (kg)'                    'TUG=mass = 0.0;'
expect2 'tethers.main.a = "nobody": no such body'                 'TETHER=model = "spring"; a = "nobody"; b = "tug";'
expect2 'tethers.main.stiffness: unknown key of a tether'          'TETHER=a = "debris"; b = "tug"; stiffness = 5.0;'
expect2 'ropes: unknown section'                                   'EXTRA=ropes = { r = { l0 = 1.0; }; };'
expect2 'a flexode-sweeper run.cfg? rerun it with flexode-sweeper --config' 'EXTRA=model = "3d";'
expect2 'tethers.main.model = rope: must be one of spring|lumped|modal' 'TETHER=model = "rope"; a = "debris"; b = "tug";'
expect2 'bodies.tug.inertia = 1,2: expected three numbers'        'TUG=inertia = [1.0, 2.0];'
expect2 'appendages.p.span = 0,2,0: must be a unit vector'         'PANEL=host = "debris"; span = [0.0, 2.0, 0.0];'
expect2 'appendages.p.host = "ghost": no such body'               'PANEL=host = "ghost";'
expect2 'thrusters.push.t_off = 5: must be after t_on = 10'       'THRUST=body = "tug"; t_on = 10.0; t_off = 5.0;'
expect2 'tethers.main.segments = 0: must be between 1 and 2000'   'TETHER=a = "debris"; b = "tug"; segments = 0;'
expect2 'tethers.tug: the name is already taken'                  'XTETHER=tug = { a = "debris"; b = "tug"; };'
expect2 'tethers.main.ct = "stiff": a string where a number belongs'  'TETHER=a = "debris"; b = "tug"; ct = "stiff";'
expect2 'bodies.tug.collide = true: a boolean where an integer belongs'  'TUG=mass = 500.0; collide = true;'
expect2 'tethers.main.model = 5: a number where a string belongs'  'TETHER=a = "debris"; b = "tug"; model = 5;'
expect2 'bodies.tug.mass = nan: not a number'                      -- --set bodies.tug.mass=nan
expect2 'outputs.columns: main.tensionx: a tether has no channel tensionx' 'EXTRA=outputs = { columns = ["t", "main.tensionx"]; };'
expect2 'outputs.results: x=main.foo: main has no result foo'     'EXTRA=outputs = { results = ["x=main.foo"]; };'
expect2 'bodies.tug.at = "late": must be a body listed before'    'TUG=at = "late";' 'XBODY=late = { mass = 1.0; };'
expect2 'tethers.main.b = "debris": must differ from a'           'TETHER=a = "debris"; b = "debris";'
expect2 'tethers.nope.ct: the scene has no tether named nope'     -- --set tethers.nope.ct=1
expect2 'bodies.tug.dims = 0,1,1: a box needs 3 positive dimensions' 'TUG=shape = "box"; dims = [0.0, 1.0, 1.0];'
expect2 'appendages.p.modes = 13: must be between 1 and 12'       'PANEL=host = "debris"; modes = 13;'
expect2 'run.dt = 0.5: must be between 0 and 0.1'                 -- --dt 0.5
expect2 'bodies.tug.shape = cone: must be one of none|box|sphere|cylinder|capsule' -- --set bodies.tug.shape=cone
expect2 'bodies.tug.dims = 0.5,0,0: a capsule needs 2 positive dimensions' 'TUG=shape = "capsule"; dims = [0.5, 0.0, 0.0];'
expect2 "bodies.tug.inertia = 0,0,0: a zero moment (the solid shape's inertia) needs a shape" 'TUG=mass = 500.0; inertia = [0.0, 0.0, 0.0];'
expect2 'bodies.tug.channels = speed: no such channel of a body (x, y, z, vx, vy, vz, wx, wy, wz, tilt_deg, or "none")' -- --set 'bodies.tug.channels=x;speed'
expect2 'appendages.p.channels = q4: no such channel of a panel (q1 .. q3, tip, or "none")' -- --set appendages.p.channels=q4
expect2 'tethers.main.channels = tension: listed twice'            -- --set 'tethers.main.channels=tension;length;tension'
expect2 'tethers.main.channels = none: "none" must be the only entry' -- --set 'tethers.main.channels=none;slack'
expect2 'tethers.main.channels = slack: outputs.columns is given'   'EXTRA=outputs = { columns = ["t"]; };' -- --set tethers.main.channels=slack
expect2 'appendages.p.bend = 0,1,0: must be normal to span'       'PANEL=host = "debris"; bend = [0.0, 1.0, 0.0];'
expect2 'bodies.debris.omega = 1,x,0: expected three numbers'     -- --set bodies.debris.omega=1,x,0
expect2 'syntax error'                                             'EXTRA=run2 = { duration = ; };'
# a missing scene file, and a second scene given with --config
"$RUN" "$T/missing.cfg" --quiet --out "$T/outm" 2> "$T/err"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l < "$T/err")" -eq 1 ] && grep -qF "missing.cfg: cannot read the scene file" "$T/err" && [ ! -e "$T/outm" ] \
  && { pass=$((pass+1)); echo "ok   $(cat "$T/err")"; } || { fail=$((fail+1)); echo "FAIL missing file: rc $rc $(cat "$T/err")"; }
expect2 'a scene file'                                             -- --config "$T/good.cfg"
# a membrane in the LVLH frame or a thruster module without the controller that builds them (the
# generic builder builds a membrane on its frame in an inertial frame: scenarios/scenes/net_catch.cfg)
expect2 'membranes.net: in frame.kind = lvlh needs a controller that builds it' 'EXTRA=membranes = { net = { frame = "f"; }; }; frame = { kind = "lvlh"; };' 'XBODY=f = { mass = 10.0; shape = "frame"; dims = [2.0, 0.1, 0.0]; };'
expect2 'membranes.net.frame = "tug": must be a body with shape = "frame"' 'EXTRA=membranes = { net = { frame = "tug"; }; };'
expect2 'compliant.c.b = "f": must differ from the frame membrane net spans' 'EXTRA=membranes = { net = { frame = "f"; }; }; compliant = { c = { a = "net"; b = "f"; }; };' 'XBODY=f = { mass = 10.0; shape = "frame"; dims = [2.0, 0.1, 0.0]; collide = 1; };'
expect2 'compliant.c.b = "tug": the body needs collide = 1' 'EXTRA=membranes = { net = { frame = "f"; }; }; compliant = { c = { a = "net"; b = "tug"; }; };' 'XBODY=f = { mass = 10.0; shape = "frame"; dims = [2.0, 0.1, 0.0]; };'
expect2 'bodies.x.inertia = 0,0,0: a zero moment (the solid shape'"'"'s inertia) needs a shape' 'XBODY=x = { mass = 1.0; inertia = [0.0, 0.0, 0.0]; };'
expect2 'thrusters.push: a module (fuel, dry_mass, size, isp, thrust_max) needs a controller' 'THRUST=body = "tug"; fuel = 5.0;'
# expect_sw WANT ARGS...: flexode-run SWEEPER.CFG ARGS must fail as expect2 says
expect_sw() {
  local want="$1"; shift
  n=$((n + 1))
  local out="$T/out$n"
  "$RUN" "$SWCFG" --quiet --duration 0.5 --out "$out" "$@" > /dev/null 2> "$T/err"
  local rc=$? lines
  lines=$(wc -l < "$T/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF -- "$want" "$T/err" && [ ! -e "$out" ]; then
    pass=$((pass + 1)); echo "ok   $(cat "$T/err")"
  else
    fail=$((fail + 1)); echo "FAIL want '$want': rc $rc, $lines lines: $(cat "$T/err"); out written: $([ -e "$out" ] && echo yes || echo no)"
  fi
}
if [ -n "$SWCFG" ]; then
  "$RUN" "$SWCFG" --quiet --duration 0.5 --out "$T/swgood" && [ -s "$T/swgood/summary.json" ] \
    && { pass=$((pass+1)); echo "ok   the unbroken sweeper scene runs"; } || { fail=$((fail+1)); echo "FAIL the unbroken sweeper scene does not run"; }
  expect_sw 'membranes.membrane.nodes = 2: must be between 3 and 401'          --set membranes.membrane.nodes=2
  expect_sw 'membranes.membrane.et = 50: must exceed tension = 100 (N/m)'      --set membranes.membrane.et=50
  expect_sw 'compliant.pads.a = "debris": no such membrane'                    --set compliant.pads.a=debris
  expect_sw 'compliant.pads.e = 1.5: must be between 0 and 1'                  --set compliant.pads.e=1.5
  expect_sw 'controllers.control.type = pid: must be one of sweeper'           --set controllers.control.type=pid
  expect_sw 'controllers.control.debris = "sweeper": must differ from stack'   --set controllers.control.debris=sweeper
  expect_sw 'thrusters.module2.fuel = 40: the sweeper'"'"'s modules are alike (thrusters.module1.fuel = 50)' --set thrusters.module2.fuel=40
  expect_sw 'thrusters.module1.point = 0,0,0: module 1 sits at the frame corner -5,0.6,-5' --set thrusters.module1.point=0,0,0
  expect_sw 'thrusters.module3.isp = -1: must be > 0 (s)'                      --set thrusters.module3.isp=-1
  expect_sw 'bodies.debris.pos = 1,0,0: must be 0,0,0 in a sweeper scene'      --set bodies.debris.pos=1,0,0
  expect_sw 'bodies.debris.shape = sphere: must be one of cylinder|box'        --set bodies.debris.shape=sphere
  expect_sw 'bodies.sweeper.inertia = 0,1,1: must be 0,0,0 (the stack'"'"'s inertia comes from its bars and modules)' --set bodies.sweeper.inertia=0,1,1
  expect_sw 'outputs.columns: the sweeper controller writes flexode-sweeper'"'"'s columns' --set 'outputs.columns=t;debris.x'
  expect_sw 'frame.kind = inertial: the sweeper controller works in the LVLH frame' --set frame.kind=inertial
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

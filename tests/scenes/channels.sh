#!/usr/bin/env bash
# tests/scenes/channels.sh — each element chooses the channels it records
# (its `channels` key, docs/scenes.md "Outputs"). Oracles:
#  - header: a scene whose body, panel and tether list channels writes
#    exactly t, those channels in the listed order (element order: bodies,
#    panels, tethers, thrusters), then the world's energy, work, px, py, pz;
#    an element with ["none"] writes none; the others keep their default set;
#  - values: each selected column holds the same bytes as that channel in
#    the run without selection (selection changes which columns, not what
#    they hold), and the two runs' events.csv are identical;
#  - negative control: without any `channels` the header is the default set
#    (docs/scenes.md), which differs from the selected one.
# Usage: channels.sh FLEXODE-RUN
set -u
RUN="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); echo "ok   $1"; }
bad() { fail=$((fail+1)); echo "FAIL $1"; }
mk() {
  cat <<CFG
bodies = {
  debris = { mass = 3000.0; inertia = [2000.0, 8000.0, 8000.0]; shape = "box"; dims = [2.0, 1.6, 1.6]; ${CH_DEBRIS:-} };
  tug = { mass = 500.0; inertia = [50.0, 50.0, 50.0]; at = "debris"; at_point = [1.0, 0.0, 0.0]; pos = [50.0, 0.0, 0.0];
          shape = "sphere"; dims = [0.5, 0.0, 0.0]; ${CH_TUG:-} };
};
appendages = { p = { host = "debris"; root = [0.8, 1.0, 0.0]; span = [0.0, 1.0, 0.0]; bend = [0.0, 0.0, 1.0]; modes = 3; ${CH_P:-} }; };
tethers = { main = { model = "lumped"; segments = 8; a = "debris"; a_point = [1.0, 0.0, 0.0]; b = "tug"; l0 = 50.0; ct = 1558.0; ${CH_MAIN:-} }; };
thrusters = { push = { body = "tug"; force = [20.0, 0.0, 0.0]; }; };
run = { duration = 5.0; };
CFG
}
mk > "$T/plain.cfg"
CH_DEBRIS='channels = ["vx", "x", "tilt_deg"];' CH_TUG='channels = ["none"];' CH_P='channels = ["tip", "q2"];' \
  CH_MAIN='channels = ["slack", "tension_a", "tension"];' mk > "$T/sel.cfg"
"$RUN" "$T/plain.cfg" --quiet --out "$T/plain" || bad "plain scene did not run"
"$RUN" "$T/sel.cfg" --quiet --out "$T/sel" || bad "selecting scene did not run"
want='t,debris.vx,debris.x,debris.tilt_deg,p.tip,p.q2,main.slack,main.tension_a,main.tension,push.fx,push.fy,push.fz,energy,work,px,py,pz'
got=$(head -1 "$T/sel/timeseries.csv")
[ "$got" = "$want" ] && ok "header is exactly the selected channels: $got" || bad "header: got $got want $want"
def='t,debris.x,debris.y,debris.z,debris.wx,debris.wy,debris.wz,debris.tilt_deg,tug.x,tug.y,tug.z,tug.wx,tug.wy,tug.wz,tug.tilt_deg,p.q1,p.q2,p.q3,p.tip,main.tension,main.length,main.phi_deg,main.distance,main.midspan,push.fx,push.fy,push.fz,energy,work,px,py,pz'
got=$(head -1 "$T/plain/timeseries.csv")
[ "$got" = "$def" ] && ok "negative control: without channels the default set: $got" || bad "default header: got $got want $def"
# each selected column, found by name in the unselected run (slack and tension_a
# are not in the default set: compared with a run that lists them in outputs.columns)
"$RUN" "$T/plain.cfg" --quiet --out "$T/cols" \
  --set 'outputs.columns=t;debris.vx;debris.x;debris.tilt_deg;p.tip;p.q2;main.slack;main.tension_a;main.tension;push.fx;push.fy;push.fz;energy;work;px;py;pz' \
  || bad "outputs.columns run did not run"
cmp -s "$T/sel/timeseries.csv" "$T/cols/timeseries.csv" && ok "selected columns hold the bytes outputs.columns gives them" \
  || bad "selected columns differ from the outputs.columns run: $(cmp "$T/sel/timeseries.csv" "$T/cols/timeseries.csv")"
col() { awk -F, -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next } { print $c }' "$1"; }
same=1
for c in debris.x debris.tilt_deg p.tip p.q2 main.tension energy; do
  [ "$(col "$T/sel/timeseries.csv" $c)" = "$(col "$T/plain/timeseries.csv" $c)" ] || { same=0; echo "  $c differs"; }
done
[ $same = 1 ] && ok "shared channels identical to the default run" || bad "shared channels differ"
cmp -s "$T/sel/events.csv" "$T/plain/events.csv" && ok "events.csv identical" || bad "events.csv differs"
# the selection survives run.cfg: rerun it, same bytes
"$RUN" "$T/sel/run.cfg" --quiet --out "$T/again" && cmp -s "$T/sel/timeseries.csv" "$T/again/timeseries.csv" \
  && cmp -s "$T/sel/run.cfg" "$T/again/run.cfg" && ok "run.cfg keeps the selection (same bytes)" || bad "run.cfg rerun differs"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

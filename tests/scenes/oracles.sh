#!/usr/bin/env bash
# tests/scenes/oracles.sh — closed forms for the shipped new scenes (issue 9):
#  - envisat.cfg: a steady tow accelerates everything at a = F / (m_tug +
#    m_debris), so the tug end of the tether carries F - m_tug a = F m_debris /
#    (m_tug + m_debris) (docs/model.md §1, the tow's mean tension); the mean
#    tension over 20-100 s must be within 1 % (m_debris = bus 7650 kg + array
#    350 kg = 8000 kg, m_tug = 1600 kg, F = 20 N: 16.667 N);
#  - bridle.cfg without its initial yaw: the static force balance at the
#    junction, T_leg = m_body a / (2 cos alpha), sin alpha = 1.2 m / 10 m, and
#    T_main = F - m_tug a, a = F / (m_tug + m_junction + m_body); the legs' and
#    the main tether's mean tension over 100-200 s within 1 %.
#  - tests/scenes/collide.cfg: two spheres meet through a rigid contact
#    (contact section, ODE joints): the linear spring-dashpot's restitution
#    e = exp(-pi zeta / sqrt(1 - zeta^2)) = 0.7834 within 1 % (the contact
#    cannot pull, which raises e a little; measured +0.5 % at h = 1e-4 s, -2.3 % at 5e-4 s), and
#    the total momentum stays -2 kg m/s (100 x 0.1 - 60 x 0.2) to 1e-9 relative.
#  - tests/scenes/collide_capsule.cfg: the same meeting with the left body a
#    capsule (inertia from its shape) hitting end-on through its cap: the
#    same restitution within 1 %, and contact starts when the gap its length
#    leaves closes, 0.2 m / 0.3 m/s = 0.667 s (first sample with a changed
#    velocity in (0.667, 0.687] s: one sample interval, 0.01 s, plus one);
#    a capsule taken as a sphere of its radius would start at 1.333 s.
#  - tests/scenes/hcw.cfg: a free body released 10 m above the reference point
#    of an 800 km orbit (frame = lvlh, HCW) follows x0 (4 - 3 cos nt),
#    6 x0 (sin nt - nt) (docs/model.md §5): both within 1e-4 relative at
#    t = 1000 s (measured 5e-6 and 1.4e-5 at h = 10 ms); with gravity = none
#    it stays at x0 (the control: the frame's gravity is what moves it).
# Negative control: with 22 N of thrust the envisat oracle for 20 N fails.
# Usage: oracles.sh FLEXODE-RUN SCENES_DIR [TESTS_DIR]
set -u
RUN="$1"; S="$2"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
within() { awk -v g="$1" -v w="$2" -v t="$3" 'BEGIN { e = (g - w) / w; if (e < 0) e = -e; exit !(e <= t) }'; }
near() { # name got want reltol
  if within "$2" "$3" "$4"; then
    pass=$((pass+1)); echo "ok   $1: got $2 want $3 (rel tol $4)"
  else fail=$((fail+1)); echo "FAIL $1: got $2 want $3 (rel tol $4)"; fi
}
"$RUN" "$S/envisat.cfg" --quiet --duration 100 --out "$T/env" || fail=$((fail+1))
near "envisat: mean tension 20-100 s vs F m_d/(m_t + m_d)" "$(jq '.results.main.tension_mean' "$T/env/summary.json")" \
     "$(awk 'BEGIN { printf "%.10g", 20 * 8000 / (1600 + 8000) }')" 0.01
"$RUN" "$S/envisat.cfg" --quiet --duration 100 --set thrusters.push.force=22,0,0 --out "$T/env22" || fail=$((fail+1))
if within "$(jq '.results.main.tension_mean' "$T/env22/summary.json")" \
     "$(awk 'BEGIN { printf "%.10g", 20 * 8000 / (1600 + 8000) }')" 0.01; then
  fail=$((fail+1)); echo "FAIL negative control: 22 N passed the 20 N oracle"
else pass=$((pass+1)); echo "ok   negative control: 22 N fails the 20 N oracle"; fi

"$RUN" "$S/bridle.cfg" --quiet --set bodies.rocket.rot=0,0,0 --out "$T/br" || fail=$((fail+1))
a=$(awk 'BEGIN { printf "%.12g", 20 / (500 + 5 + 1400) }')
leg=$(awk -v a="$a" 'BEGIN { printf "%.10g", 1400 * a / (2 * sqrt(1 - (1.2 / 10) ^ 2)) }')
main=$(awk -v a="$a" 'BEGIN { printf "%.10g", 20 - 500 * a }')
near "bridle: left leg mean tension vs static balance" "$(jq '.results.leg_left.tension_mean' "$T/br/summary.json")" "$leg" 0.01
near "bridle: right leg mean tension vs static balance" "$(jq '.results.leg_right.tension_mean' "$T/br/summary.json")" "$leg" 0.01
near "bridle: main tether mean tension vs F - m_tug a" "$(jq '.results.main.tension_mean' "$T/br/summary.json")" "$main" 0.01
D="${3:-$(dirname "$0")}"
"$RUN" "$D/collide.cfg" --quiet --out "$T/col" || fail=$((fail+1))
e=$(tail -1 "$T/col/timeseries.csv" | awk -F, '{ printf "%.10g", ($3 - $2) / 0.3 }')
near "collide: restitution vs exp(-pi zeta/sqrt(1-zeta^2))" "$e" 0.7834249089 0.01
px=$(awk -F, 'NR > 1 { v = $4 + 2; v = v < 0 ? -v : v; if (v > m) m = v } END { printf "%.3g", m }' "$T/col/timeseries.csv")
awk -v p="$px" 'BEGIN { exit !(p < 2e-9) }' && { pass=$((pass+1)); echo "ok   collide: max |px - p0| = $px kg m/s (p0 = -2)"; } \
  || { fail=$((fail+1)); echo "FAIL collide: max |px - p0| = $px kg m/s (p0 = -2)"; }
"$RUN" "$D/collide_capsule.cfg" --quiet --out "$T/cap" || fail=$((fail+1))
e=$(tail -1 "$T/cap/timeseries.csv" | awk -F, '{ printf "%.10g", ($3 - $2) / 0.3 }')
near "capsule: restitution vs exp(-pi zeta/sqrt(1-zeta^2))" "$e" 0.7834249089 0.01
tc=$(awk -F, 'NR > 1 && ($2 - 0.1 > 1e-12 || 0.1 - $2 > 1e-12) { print $1; exit }' "$T/cap/timeseries.csv")
awk -v t="${tc:-nan}" 'BEGIN { exit !(t > 0.2 / 0.3 && t <= 0.2 / 0.3 + 0.02) }' \
  && { pass=$((pass+1)); echo "ok   capsule: contact starts at $tc s (gap 0.2 m / 0.3 m/s = 0.667 s)"; } \
  || { fail=$((fail+1)); echo "FAIL capsule: contact starts at ${tc:-never} s, want (0.667, 0.687]"; }
"$RUN" "$D/hcw.cfg" --quiet --out "$T/hcw" || fail=$((fail+1))
hx=$(tail -1 "$T/hcw/timeseries.csv" | cut -d, -f2); hy=$(tail -1 "$T/hcw/timeseries.csv" | cut -d, -f3)
nt=$(awk 'BEGIN { printf "%.15g", sqrt(3.986004418e14 / (6378137.0 + 800e3) ^ 3) * 1000 }')
near "hcw: x(1000 s) - x0 vs 3 x0 (1 - cos nt)" "$(awk -v x="$hx" 'BEGIN { printf "%.12g", x - 10 }')" \
     "$(awk -v a="$nt" 'BEGIN { printf "%.12g", 30 * (1 - cos(a)) }')" 1e-4
near "hcw: y(1000 s) vs 6 x0 (sin nt - nt)" "$hy" "$(awk -v a="$nt" 'BEGIN { printf "%.12g", 60 * (sin(a) - a) }')" 1e-4
"$RUN" "$D/hcw.cfg" --quiet --set frame.gravity=none --out "$T/hcw0" || fail=$((fail+1))
[ "$(tail -1 "$T/hcw0/timeseries.csv" | cut -d, -f2,3)" = "10,0" ] && { pass=$((pass+1)); echo "ok   hcw control: without gravity the body stays at (10, 0)"; } \
  || { fail=$((fail+1)); echo "FAIL hcw control: $(tail -1 "$T/hcw0/timeseries.csv")"; }
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

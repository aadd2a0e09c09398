#!/usr/bin/env bash
# tests/scenes/net_catch.sh — oracles for scenarios/scenes/net_catch.cfg: a
# free frame + membrane (no controller, no thrust) catches a 50 kg cylinder
# thrown flat face first at v0 = 0.4 m/s.
#  1. momentum: the total linear momentum of frame, membrane nodes and
#     cylinder (the world's px, py, pz, which count the nodes and the impulse
#     not yet given to the bodies, docs/model.md §5) stays (0, m v0, 0) =
#     (0, 20, 0) kg m/s to 1e-9 relative at every sample (the issue's bound).
#  2. peak deflection against the energy it stores (docs/model.md §5's
#     membrane, §4's contact): quasi-statically a membrane of pretension N
#     pushed by a rigid disc of radius a (the cylinder's face, 0.4 m) at the
#     centre of a circular span of radius R stores U = pi N delta^2 / ln(R/a).
#     The square of side L lies between its inscribed (R = L/2) and
#     circumscribed (R = L/sqrt 2) circles, and a larger span stores less for
#     the same delta, so U_square is between those two. At the peak the
#     relative motion has stopped: U = 1/2 mu v0^2 - D, mu = m M / (m + M)
#     the reduced mass (M: frame 50 kg + membrane sigma L^2 = 3.2 kg), D the
#     energy dissipated until then (the recorded energy's drop), so
#       delta_lo = sqrt((1/2 mu v0^2 - D) ln(L/2 / a) / (pi N)) <= delta
#       delta   <= sqrt(1/2 mu v0^2 ln(L/sqrt2 / a) / (pi N)) = delta_hi.
#     Margin 10 % each side: the lumped grid (0.2 m cells, pads 0.05 m)
#     puts the contact edge within half a cell of a, which moves
#     sqrt(ln(R/a)) by up to 8 %; the membrane's own mass (6 % of mu) and
#     the stretching (et = 1.5 N: about 1 % more tension at the measured
#     slopes) make the peak a little lower.
#  3. peak contact force F = 2 pi N delta / ln(R/a) (the same disc solution)
#     with the measured peak delta, between R = L/sqrt 2 and L/2, margin 10 %.
#  4. the summary's results are the channels' maxima (the recorder).
# Negative controls: with tension 400 N/m (et 600) the oracle of 2. written
# for N = 100 fails (the check sees a wrong N); with 1 N of thrust on the frame
# for 1 s the momentum check of 1. fails, and the change is the impulse, 1 N s.
# Usage: net_catch.sh FLEXODE-RUN NET_CATCH.CFG
set -u
RUN="$1"; CFG="$2"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); echo "ok   $*"; }
bad() { fail=$((fail+1)); echo "FAIL $*"; }
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
# momentum DIR -> max |p - (0, 20, 0)| over the samples
momentum_err() {
  local f="$1/timeseries.csv"
  awk -F, -v x="$(col "$f" px)" -v y="$(col "$f" py)" -v z="$(col "$f" pz)" 'NR > 1 {
    e = $x; if (e < 0) e = -e; if (e > m) m = e
    e = $y - 20; if (e < 0) e = -e; if (e > m) m = e
    e = $z; if (e < 0) e = -e; if (e > m) m = e } END { printf "%.6g\n", m }' "$f"
}
# peak DIR -> "delta t_peak D F_max"
peak() {
  local f="$1/timeseries.csv"
  awk -F, -v d="$(col "$f" net.deflection)" -v e="$(col "$f" energy)" -v fc="$(col "$f" pads.force)" 'NR == 2 { e0 = $e }
    NR > 1 { if ($d > dm) { dm = $d; t = $1; D = e0 - $e } if ($fc > fm) fm = $fc }
    END { printf "%.17g %.17g %.17g %.17g\n", dm, t, D, fm }' "$f"
}
# deflection_check delta D: the band of 2. for N = 100 N/m, L = 4 m, a = 0.4 m
deflection_check() {
  awk -v d="$1" -v D="$2" 'BEGIN { pi = 3.141592653589793; N = 100; L = 4; a = 0.4; m = 50; M = 50 + 0.2 * L * L; v0 = 0.4
    mu = m * M / (m + M); K = 0.5 * mu * v0 * v0
    lo = sqrt((K - D) * log(L / 2 / a) / (pi * N)); hi = sqrt(K * log(L / sqrt(2) / a) / (pi * N))
    printf "delta %.4f m, band [%.4f, %.4f] m (0.9 lo, 1.1 hi: [%.4f, %.4f]); 1/2 mu v0^2 = %.4f J, D = %.4f J\n", d, lo, hi, 0.9 * lo, 1.1 * hi, K, D
    exit !(d >= 0.9 * lo && d <= 1.1 * hi) }'
}

"$RUN" "$CFG" --quiet --out "$T/a" || { bad "net_catch.cfg does not run"; exit 1; }
err=$(momentum_err "$T/a")
awk -v e="$err" 'BEGIN { exit !(e <= 1e-9 * 20) }' && ok "momentum: max |p - p0| = $err kg m/s <= 2e-8 (1e-9 of m v0)" \
  || bad "momentum: max |p - p0| = $err kg m/s > 2e-8"
read -r delta tpk D fmax < <(peak "$T/a")
msg=$(deflection_check "$delta" "$D") && ok "peak deflection at t = $tpk s: $msg" || bad "peak deflection: $msg"
msg=$(awk -v d="$delta" -v f="$fmax" 'BEGIN { pi = 3.141592653589793; N = 100; L = 4; a = 0.4
  lo = 2 * pi * N * d / log(L / sqrt(2) / a); hi = 2 * pi * N * d / log(L / 2 / a)
  printf "F_max %.3f N, 2 pi N delta / ln(R/a) in [%.3f, %.3f] N", f, lo, hi; exit !(f >= 0.9 * lo && f <= 1.1 * hi) }') \
  && ok "peak contact force: $msg" || bad "peak contact force: $msg"
# 4. summary results = the channels' maxima (same samples; JSON and CSV print
#    doubles differently, awk reads them back to within 1e-12)
sd=$(grep -o '"deflection_max":[[:space:]]*[0-9.eE+-]*' "$T/a/summary.json" | awk '{ print $2 }')
sf=$(grep -o '"force_max":[[:space:]]*[0-9.eE+-]*' "$T/a/summary.json" | awk '{ print $2 }')
awk -v a="$sd" -v b="$delta" -v c="$sf" -v d="$fmax" 'function r(x, y) { x = (x - y) / y; return x < 0 ? -x : x }
  BEGIN { exit !(a > 0 && c > 0 && r(a, b) <= 1e-12 && r(c, d) <= 1e-12) }' \
  && ok "summary: net.deflection_max = $sd m, pads.force_max = $sf N (the channels' maxima)" \
  || bad "summary: deflection_max $sd vs $delta, force_max $sf vs $fmax"

# negative control: four times the tension halves the deflection; the N = 100 band rejects it
"$RUN" "$CFG" --quiet --out "$T/b" --set membranes.net.tension=400 --set membranes.net.et=600 || bad "tension 400 does not run"
read -r delta4 tpk4 D4 f4 < <(peak "$T/b")
msg=$(deflection_check "$delta4" "$D4") && bad "negative control: tension 400 passes the N = 100 band: $msg" \
  || ok "negative control: tension 400 N/m fails the N = 100 band: $msg"
# negative control: 1 N along +y on the frame over [0, 1) s breaks conservation by exactly the impulse
{ cat "$CFG"; echo 'thrusters = { push = { body = "net_frame"; force = [0.0, 1.0, 0.0]; t_on = 0.0; t_off = 1.0; }; };'; } > "$T/thrust.cfg"
"$RUN" "$T/thrust.cfg" --quiet --out "$T/c" || bad "the thrust control does not run"
errc=$(momentum_err "$T/c")
awk -v e="$errc" 'BEGIN { d = e - 1; if (d < 0) d = -d; exit !(e > 1e-9 * 20 && d <= 1e-9) }' \
  && ok "negative control: 1 N s of thrust breaks the momentum check (max |p - p0| = $errc kg m/s = the impulse within 1e-9)" \
  || bad "negative control: thrust gives max |p - p0| = $errc kg m/s, want 1 N s"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

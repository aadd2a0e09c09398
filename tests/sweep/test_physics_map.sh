#!/usr/bin/env bash
# Physics of the safety map (issue 6; docs/model.md §1-2). Needs the real
# flexode-tow (4th argument); reports SKIP (77) when it is not built.
# Map: ct x EJ of the tow (case 2, panels unbreakable, 100 s). Oracle, per EJ row:
#  - the tether frequency sqrt(ct/m_red) meets the cantilever frequency
#      w1 = k1^2 sqrt(EJ/(mu l^4)),  k1^2 = 3.516015, mu = 10 kg/m, l = 5 m,
#    at ct_res = m_red w1^2, m_red = 500*3000/3500 = 428.571 kg (docs/model.md §1;
#    1560 N/m at EJ = 1840, the paper's case 2): a local maximum of max_abs_q
#    lies within one grid cell of ct_res, well above the row's ends;
#  - the row's worst deflection lies within one cell of ct_res or of the second
#    resonance, the antisymmetric panel mode, which rolls the bus (docs/model.md §2's
#    coupled frequency w1/sqrt(1 - m_eff/M_h), with roll inertias): per panel
#    (mu int f (y0 + xi) dxi)^2 / (mu int f^2) = (10 (1.95748 + 7.11032))^2 / 12.5
#    = 657.8 kg m^2 (y0 = 1 m root offset), two panels 1315.6 kg m^2, against the
#    roll inertia 2000 + 2 mu ((y0 + l)^3 - y0^3)/3 = 3433.3 kg m^2, so
#    w_anti = w1 / sqrt(1 - 0.38318) = 1.2733 w1 and ct_anti = 1.6213 ct_res.
# One cell is the grid's log step in ct (a factor 1.263 here).
TOW=${4:+$(realpath -m "$4")}
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
[ -x "$TOW" ] || { echo "SKIP: flexode-tow not built ($TOW); this test needs the real tow scenario"; exit 77; }
cat > map.cfg <<CFG
scenario = "$TOW";
duration = 100.0;
set = ["case=2", "panel.break_q=inf"];
grid = (
  { key = "panel.ej";  values = [1250.0, 1840.0, 3000.0]; },
  { key = "tether.ct"; scale = "log"; from = 300.0; to = 10000.0; n = 16; }
);
collect = ["max_abs_q"];
fail_if = "max_abs_q > 0.01";
CFG
"$SWEEP" map.cfg --out map --jobs 2 --quiet
check "the map ran: 48 points ok" [ "$(col map/points.csv status | grep -c '^ok$')" -eq 48 ]
step=$(awk 'BEGIN { print log(10000 / 300) / 15 }') # log of one cell
for ej in 1250 1840 3000; do
  res=$(awk -v e=$ej 'BEGIN { w1 = 3.516015 * sqrt(e / (10 * 5^4)); print 428.571 * w1 * w1 }')
  # local maxima of the row, as "ct q cells-from-ct_res cells-from-ct_anti", and the ends
  awk -F, -v e=$ej -v r=$res -v s=$step 'function ab(x) { return x < 0 ? -x : x }
      NR > 1 && $2 == e { n++; c[n] = $3; q[n] = $4 }
      END { for (i = 2; i < n; i++) if (q[i] > q[i - 1] && q[i] > q[i + 1])
              print c[i], q[i], ab(log(c[i] / r) / s), ab(log(c[i] / (1.6213 * r)) / s), q[1], q[n] }' \
      map/points.csv > peaks_$ej.txt
  near=$(awk '$3 <= 1 && $2 > 2 * $5 && $2 > 2 * $6' peaks_$ej.txt | head -1)
  check "EJ $ej: a peak within one cell of ct_res = $res: ${near:-none} (ct q cells ...)" [ -n "$near" ]
  worst=$(sort -k2,2g peaks_$ej.txt | tail -1)
  check "EJ $ej: worst point on one of the two resonances: $worst" \
    awk -v l="$worst" 'BEGIN { split(l, f, " "); exit !(f[3] <= 1 || f[4] <= 1) }'
done
check "safety map drawn" [ -s map/plots/safety_map.png ]
report

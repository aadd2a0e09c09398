#!/usr/bin/env bash
# Monte Carlo (issue 6): the same seed gives the same draws and the same
# failure count; another seed gives other draws. Oracles: determinism is
# byte equality of points.csv (less wall_s); the statistics are the
# distributions' own moments (4 standard errors: a fixed seed makes this
# deterministic, the tolerance makes it meaningful); the failure probability
# fail_if = "arr[0] > 1.5" with arr[0] = x ~ U(0, 2) is exactly 1/4.
source "$(dirname "$0")/lib.sh" "$@"
N=400
mc() { # SEED OUT
  cat > mc_$1.cfg <<CFG
scenario = "$FAKE";
montecarlo = { seed = $1; draws = $N; keys = (
  { key = "x"; dist = "uniform"; min = 0.0; max = 2.0; },
  { key = "y"; dist = "normal"; mean = 2.0; sd = 0.5; },
  { key = "v"; template = "{},0,0"; dist = "lognormal"; median = 1.0; sigma = 0.5; }
); };
collect = ["f", "arr[0]", "g"];
fail_if = "arr[0] > 1.5";
CFG
  "$SWEEP" mc_$1.cfg --out $2 --jobs 2 --quiet
}
mc 12345 a && mc 12345 b && mc 777 c
check "three sweeps ran" [ $? -eq 0 ]
check "same seed: same points.csv (less wall_s)" cmp -s <(csv_no_wall a/points.csv) <(csv_no_wall b/points.csv)
check "same seed: same failure count" [ "$(jq .failure.failures a/summary.json)" = "$(jq .failure.failures b/summary.json)" ]
check "other seed: other draws" [ "$(col a/points.csv x | head -5)" != "$(col c/points.csv x | head -5)" ]
# the template reached the scenario: its v[0] is the drawn value
check "vector key via template: run.cfg has v = [draw, 0, 0]" \
  grep -q "^v = \[$(awk -F, 'NR == 2 { print $4 }' a/points.csv | awk '{ printf "%.17g", $1 }'), 0, 0\];" a/points/000000/run.cfg
# moments of the draws (N = 400): U(0,2) mean 1, sd 2/sqrt(12); N(2, 0.5) mean 2, sd 0.5; lognormal median 1
stats() { col a/points.csv $1 | awk '{ s += $1; q += $1 * $1; n++ } END { m = s / n; printf "%.6f %.6f\n", m, sqrt(q / n - m * m) }'; }
read -r mx sx <<< "$(stats x)"
read -r my sy <<< "$(stats y)"
check "x mean $mx = 1 +- 4*0.577/sqrt(N)" awk -v m=$mx -v n=$N 'BEGIN { exit !(m - 1 < 4 * 0.5774 / sqrt(n) && 1 - m < 4 * 0.5774 / sqrt(n)) }'
check "y mean $my = 2 +- 4*0.5/sqrt(N)" awk -v m=$my -v n=$N 'BEGIN { exit !(m - 2 < 4 * 0.5 / sqrt(n) && 2 - m < 4 * 0.5 / sqrt(n)) }'
check "y sd $sy = 0.5 +- 4*0.5/sqrt(2N)" awk -v s=$sy -v n=$N 'BEGIN { d = s - 0.5; exit !(d < 4 * 0.5 / sqrt(2 * n) && -d < 4 * 0.5 / sqrt(2 * n)) }'
below=$(col a/points.csv v | awk '$1 < 1' | wc -l)
check "lognormal median 1: $below of $N below (N/2 +- 4 sqrt(N)/2)" [ $below -gt $((N / 2 - 40)) -a $below -lt $((N / 2 + 40)) ]
check "x within [0, 2)" [ "$(col a/points.csv x | awk '$1 < 0 || $1 >= 2' | wc -l)" -eq 0 ]
# failure: the fail column is arr[0] > 1.5 row by row, and P = 1/4 lies in the Wilson 95 % interval
check "fail column = (arr[0] > 1.5) in every row" [ "$(awk -F, 'NR > 1 && $8 != ($6 > 1.5)' a/points.csv | wc -l)" -eq 0 ]
read -r k n lo hi <<< "$(jq -r '"\(.failure.failures) \(.failure.evaluated) \(.failure.ci95_wilson[0]) \(.failure.ci95_wilson[1])"' a/summary.json)"
check "P(fail) = $k/$n, CI [$lo, $hi] contains 1/4" awk -v lo=$lo -v hi=$hi 'BEGIN { exit !(lo < 0.25 && 0.25 < hi) }'
check "montecarlo plot written" [ -s a/plots/montecarlo.png ]
report

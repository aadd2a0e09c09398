#!/usr/bin/env bash
# tests/shaper/sweep_curves.sh SWEEP FAKE — flexode-sweep's plots/curves.png
# (docs/sweep.md, used by scenarios/sweeps/tow_shaper_robustness.cfg): with two
# grid keys of which the first is a list of names, the sweep draws the outcome
# against the second key, one line per name; with two numeric keys it does not
# (negative control). Oracle for the numbers: fake_scenario.c's f = x*y + v[0].
set -u
SWEEP="$1"; FAKE="$2"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
cat > "$T/cat.cfg" <<CFG
scenario = "$FAKE";
grid = (
  { key = "v"; values = ["0.5,0,0", "1.5,0,0"]; },
  { key = "x"; scale = "linear"; from = 0.0; to = 2.0; n = 5; }
);
collect = ["f"];
fail_if = "f > 3";
CFG
sed -e 's/{ key = "v"; values = \["0.5,0,0", "1.5,0,0"\]; }/{ key = "y"; values = [1.0, 2.0]; }/' "$T/cat.cfg" > "$T/num.cfg"
"$SWEEP" "$T/cat.cfg" --out "$T/cat" --jobs 2 --quiet 2> "$T/err" && ok "categorical sweep runs" || bad "categorical sweep: $(cat "$T/err")"
[ -s "$T/cat/plots/curves.png" ] && [ "$(head -c 8 "$T/cat/plots/curves.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] \
  && ok "curves.png is a PNG" || bad "no curves.png"
# PNG width and height from the IHDR chunk: 1000 x 620 (tools/sweep/plots.c)
wh=$(od -An -tu1 -j16 -N8 "$T/cat/plots/curves.png" | awk '{print $3*256+$4 "x" $7*256+$8}')
[ "$wh" = "1000x620" ] && ok "curves.png 1000x620" || bad "curves.png size $wh"
# f = x*y + v0 with y = 2: the points.csv values the lines are drawn from
python3 - "$T/cat/points.csv" <<'PY' && ok "points: f = 2 x + v0" || bad "points.csv values"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 10
for r in rows:
    assert abs(float(r["f"]) - (2 * float(r["x"]) + float(r["v"].split(",")[0]))) < 1e-12, r
PY
"$SWEEP" "$T/num.cfg" --out "$T/num" --jobs 2 --quiet 2> "$T/err" && [ -s "$T/num/plots/safety_map.png" ] && [ ! -e "$T/num/plots/curves.png" ] \
  && ok "two numeric keys: safety_map.png, no curves.png" || bad "numeric sweep drew curves or failed: $(cat "$T/err")"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

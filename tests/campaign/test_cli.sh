#!/bin/sh
# tests/campaign/test_cli.sh CAMPAIGN SWEEPER — flexode-campaign's command-line
# contract: bad campaign files exit 2 with one line naming key, value and
# reason and write nothing; a one-target campaign writes for its capture the
# same bytes as flexode-sweeper with the same inputs (docs/campaign.md,
# "One capture = one flexode-sweeper run"); same inputs, same campaign bytes.
bin="$1" sweeper="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { echo "ok   $1"; passes=$((passes + 1)); }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }

sw='sweeper = { model = "2d"; membrane = { nodes = 11; }; };'
tgt='{ name = "one"; mass = 900.0; altitude = 800e3; inclination = 98.0; raan = 0.0; phase = 0.0; spin = [0.0, 0.0, 0.01]; offset = [0.2, 0.0, 0.0]; }'
good="$sw
fuel = 60.0;
parking = { altitude = 800e3; inclination = 98.0; raan = 0.0; };
targets = ( $tgt );"

# bad FILE-TEXT PATTERN WHAT [ARGS...]: exit 2, one stderr line matching PATTERN, no --out
n=0
badfile() {
    n=$((n + 1))
    printf '%s\n' "$1" > "$tmp/bad$n.cfg"
    pat=$2 what=$3
    shift 3
    "$bin" "$tmp/bad$n.cfg" --out "$tmp/o$n" "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    lines=$(wc -l < "$tmp/err")
    if [ "$got" -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "$pat" "$tmp/err"; then ok "$what: $(cat "$tmp/err")"
    else bad "$what (status $got, $lines lines: $(head -c 300 "$tmp/err"))"; fi
    [ -e "$tmp/o$n" ] && bad "$what: wrote $tmp/o$n"
}
badfile "$sw
fuel = 60.0;" "targets: none" "no targets"
badfile "$sw
targets = ( );" "targets: none" "an empty target list"
badfile "$sw
targets = ( { name = \"x\"; mass = -5.0; altitude = 800e3; } );" "mass = -5" "negative mass"
badfile "$sw
targets = ( { name = \"x\"; altitude = 800e3; } );" "targets.1.mass: missing" "missing mass"
badfile "$sw
targets = ( $tgt );
campaign = { on_faliure = \"skip\"; };" "campaign.on_faliure: unknown key" "unknown campaign key"
badfile "$sw
targets = ( { name = \"x\"; mass = 900.0; altitude = 800e3; colour = 1; } );" "colour: unknown key" "unknown target key"
badfile "sweeper = { membrane = { nodez = 11; }; };
targets = ( $tgt );" "sweeper.membrane.nodez: unknown key" "unknown sweeper key"
badfile "$sw
targets = ( { name = \"x\"; mass = 900.0; altitude = 150e3; } );" "targets.1.altitude = 150000: must be above campaign.reentry_altitude" "orbit below the re-entry altitude"
badfile "$sw
targets = ( { name = \"x\"; mass = 900.0; altitude = -8e5; } );" "altitude = -8" "negative altitude"
badfile "$sw
targets = ( { name = \"x\"; mass = 900.0; altitude = 800e3; inclination = 200.0; } );" "inclination = 200" "inclination beyond 180 deg"
badfile "$sw
targets = ( { name = \"x\"; mass = 900.0; altitude = 800e3; dims = [5.0, 1.0, 0.0]; } );" "debris.dims" "debris wider than the frame"
badfile "$good" "sweeper.module.fuel" "the campaign's own sweeper keys refused" --set sweeper.module.fuel=10
badfile "$good" "campaign.order = 1,1" "repeated target in the order" --set campaign.order=1,1
badfile "$good" "targets.N.key" "--set of a target that is not there" --set targets.2.mass=5
badfile "$good" "fuel = -1" "negative fuel" --set fuel=-1
badfile "$good
targets = ( $tgt" "line" "libconfig syntax error"
"$bin" "$tmp/missing.cfg" --out "$tmp/om" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "missing.cfg" "$tmp/err" && [ ! -e "$tmp/om" ] && ok "missing file exits 2" || bad "missing file"
"$bin" --help | grep -q "CAMPAIGN.cfg" && ok "--help" || bad "--help"
"$bin" --help-keys | grep -q "campaign.on_failure" && ok "--help-keys" || bad "--help-keys"

# one target on the sweeper's own orbit (transfer dv exactly 0): the capture
# directory equals flexode-sweeper's run with the same keys, byte for byte
printf '%s\n' "$good" > "$tmp/one.cfg"
"$bin" "$tmp/one.cfg" --quiet --out "$tmp/c1" || bad "one-target campaign exits 0"
"$sweeper" --quiet --set model=2d --set membrane.nodes=11 --set module.fuel=60 --set debris.mass=900 \
    --set debris.spin=0,0,0.01 --set debris.offset=0.2,0,0 --out "$tmp/s1" || bad "flexode-sweeper exits 0"
cap="$tmp/c1/captures/01-one"
for f in timeseries.csv events.csv run.cfg; do
    cmp -s "$cap/$f" "$tmp/s1/$f" && ok "capture $f = flexode-sweeper's" || bad "capture $f differs from flexode-sweeper's"
done
grep -v '"wall_s"\|"real_time_factor"' "$cap/summary.json" > "$tmp/a.json"
grep -v '"wall_s"\|"real_time_factor"' "$tmp/s1/summary.json" > "$tmp/b.json"
cmp -s "$tmp/a.json" "$tmp/b.json" && ok "capture summary.json = flexode-sweeper's (wall clock aside)" || bad "capture summary differs"
# negative control: 1 kg more fuel gives other bytes (first 30 s of both)
"$sweeper" --quiet --duration 30 --set model=2d --set membrane.nodes=11 --set module.fuel=61 --set debris.mass=900 \
    --set debris.spin=0,0,0.01 --set debris.offset=0.2,0,0 --out "$tmp/s2"
head -n 200 "$cap/timeseries.csv" > "$tmp/a.csv"; head -n 200 "$tmp/s2/timeseries.csv" > "$tmp/b.csv"
cmp -s "$tmp/a.csv" "$tmp/b.csv" && bad "negative control: 61 kg gives the same bytes" || ok "negative control: 61 kg differs"
"$sweeper" --quiet --config "$cap/run.cfg" --out "$tmp/s3"
cmp -s "$cap/timeseries.csv" "$tmp/s3/timeseries.csv" && ok "flexode-sweeper --config run.cfg reproduces the capture" || bad "run.cfg rerun differs"
for f in campaign.csv summary.json plots/fuel.png plots/dv.png plots/perigee.png "captures/01-one/plots/perigee.png"; do
    [ -s "$tmp/c1/$f" ] && ok "writes $f" || bad "writes $f"
done
# deterministic: the same campaign twice (30 s captures), the same bytes (wall clock aside)
"$bin" "$tmp/one.cfg" --quiet --duration 30 --out "$tmp/c2"
"$bin" "$tmp/one.cfg" --quiet --duration 30 --out "$tmp/c3"
cmp -s "$tmp/c2/campaign.csv" "$tmp/c3/campaign.csv" && ok "campaign.csv deterministic" || bad "campaign.csv differs between runs"
grep -v '"wall_s"' "$tmp/c2/campaign.json" > "$tmp/a.json"; grep -v '"wall_s"' "$tmp/c3/campaign.json" > "$tmp/b.json"
cmp -s "$tmp/a.json" "$tmp/b.json" && ok "campaign.json deterministic (wall clock aside)" || bad "campaign.json differs"
cmp -s "$tmp/c2/plots/fuel.png" "$tmp/c3/plots/fuel.png" && ok "plots deterministic" || bad "plots differ"
cmp -s "$tmp/c2/captures/01-one/timeseries.csv" "$tmp/c3/captures/01-one/timeseries.csv" && ok "capture deterministic" || bad "capture differs"

# campaign.on_failure (docs/campaign.md "Stopping rule"): captures cut at 2 s
# never finish; abort stops after the first, skip recovers and tries the second
two="$sw
fuel = 60.0;
parking = { altitude = 800e3; inclination = 98.0; raan = 0.0; };
targets = ( $tgt, { name = \"two\"; mass = 500.0; altitude = 810e3; inclination = 98.0; } );"
printf '%s\n' "$two" > "$tmp/two.cfg"
"$bin" "$tmp/two.cfg" --quiet --duration 2 --set campaign.on_failure=abort --out "$tmp/ab"
grep -Eq '"stop_reason":[[:space:]]*"capture_failed"' "$tmp/ab/summary.json" && grep -Eq '"attempted":[[:space:]]*1,' "$tmp/ab/summary.json" \
    && ok "on_failure = abort stops after the failed capture" || bad "on_failure = abort"
"$bin" "$tmp/two.cfg" --quiet --duration 2 --set campaign.on_failure=skip --out "$tmp/sk"
grep -Eq '"attempted":[[:space:]]*2,' "$tmp/sk/summary.json" && grep -Eq '"removed":[[:space:]]*0,' "$tmp/sk/summary.json" \
    && ok "on_failure = skip goes on to the next target" || bad "on_failure = skip"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]

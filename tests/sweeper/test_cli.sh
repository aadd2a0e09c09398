#!/bin/sh
# tests/sweeper/test_cli.sh BIN — flexode-sweeper's command-line contract
# (README.md, the command-line contract): help, version, bad input exits 2 naming the key, outputs,
# rerun from run.cfg reproduces the bytes.
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }

# expect STATUS PATTERN DESCRIPTION -- ARGS...
expect() {
    want=$1 pat=$2 what=$3
    shift 4
    "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -eq "$want" ] && grep -q -- "$pat" "$tmp/out" "$tmp/err"; then ok "$what"
    else bad "$what (status $got, want $want; stderr: $(head -c 200 "$tmp/err"))"; fi
}

expect 0 "--model" "--help lists --model" -- --help
expect 0 "flexode-sweeper 0" "--version" -- --version
expect 0 "membrane.tension" "--help-keys lists the keys" -- --help-keys
expect 2 "foo.bar" "unknown key exits 2 naming it" -- --set foo.bar=1 --out "$tmp/x1"
expect 2 "debris.mass" "negative mass exits 2 naming it" -- --set debris.mass=-5 --out "$tmp/x2"
expect 2 "contact.mu_s" "mu_s < mu_k exits 2" -- --set contact.mu_s=0.1 --out "$tmp/x3"
expect 2 "model" "--model 4d exits 2" -- --model 4d --out "$tmp/x4"
expect 2 "contact.damping" "unknown damping exits 2" -- --damping magic --out "$tmp/x5"
expect 2 "debris.dims" "debris wider than the frame exits 2" -- --set debris.dims=5,1,0 --out "$tmp/x6"
expect 2 "NaN\|nan\|contact.e" "NaN restitution exits 2" -- --set contact.e=nan --out "$tmp/x7"
expect 2 "missing.cfg" "missing --config exits 2" -- --config "$tmp/missing.cfg" --out "$tmp/x8"
expect 2 "\-\-out" "unwritable --out exits 2" -- --out /proc/flexode-sweeper-test
for d in x1 x2 x3 x4 x5 x6 x7 x8; do
    [ -e "$tmp/$d" ] && bad "bad input left $d behind"
done

"$bin" --quiet --duration 3 --out "$tmp/run" || bad "short run exits 0"
for f in timeseries.csv events.csv summary.json run.cfg plots/relative.png plots/contact_force.png \
         plots/deflection.png plots/thrust.png plots/fuel.png plots/perigee.png; do
    [ -s "$tmp/run/$f" ] && ok "writes $f" || bad "writes $f"
done
head -1 "$tmp/run/timeseries.csv" | grep -q '^t,phase,' && ok "timeseries.csv starts with t" || bad "timeseries header"
grep -q '"verdict"' "$tmp/run/summary.json" && ok "summary has a verdict" || bad "summary verdict"
"$bin" --quiet --config "$tmp/run/run.cfg" --out "$tmp/rerun" || bad "rerun from run.cfg"
cmp -s "$tmp/run/timeseries.csv" "$tmp/rerun/timeseries.csv" && ok "rerun reproduces timeseries.csv" || bad "rerun differs"

echo "$fails failed"
[ "$fails" -eq 0 ]

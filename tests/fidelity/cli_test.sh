#!/bin/bash
# tests/fidelity/cli_test.sh — flexode-fidelity's command-line contract
# (README.md, the command-line contract): bad input exits 2 naming the key and writes nothing; a short
# study writes report.md, the CSV tables, plots, summary.json and run.cfg; the
# same input gives the same bytes (wall times aside), at any --jobs.
set -u
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

out=$("$bin" --lumped 5,x --out "$tmp/bad" 2>&1); rc=$?
check "bad list: exit 2" "[ $rc -eq 2 ]"
check "bad list: names the key" "grep -q 'fidelity.lumped = 5,x' <<<\"\$out\""
check "bad list: nothing written" "[ ! -e $tmp/bad ]"
out=$("$bin" --set tether.density=-1 --out "$tmp/bad" 2>&1); rc=$?
check "negative density: exit 2" "[ $rc -eq 2 ] && grep -q 'tether.density' <<<\"\$out\""

args=(--duration 20 --lumped 5,10 --modal 1,3 --quiet)
"$bin" "${args[@]}" --jobs 1 --out "$tmp/a"; rc=$?
check "short study: exit 0" "[ $rc -eq 0 ]"
for f in report.md verdict.csv convergence.csv cost.csv summary.json run.cfg plots/tension.png plots/midspan.png \
         plots/spectra.png plots/convergence.png plots/cost.png runs/spring.csv runs/lumped_10.csv runs/modal_3_events.csv; do
    check "writes $f" "[ -s $tmp/a/$f ]"
done
check "report answers the question" "grep -q 'Does fidelity change the verdict?' $tmp/a/report.md"
"$bin" "${args[@]}" --jobs 2 --out "$tmp/b"
same=1
for f in verdict.csv convergence.csv runs/spring.csv runs/lumped_5.csv runs/lumped_10.csv runs/modal_1.csv runs/modal_3.csv; do
    cmp -s "$tmp/a/$f" "$tmp/b/$f" || { echo "     differs: $f"; same=0; }
done
check "deterministic across --jobs 1 and 2" "[ $same -eq 1 ]"
"$bin" --config "$tmp/a/run.cfg" --quiet --out "$tmp/c"
check "run.cfg reproduces the study" "cmp -s $tmp/a/verdict.csv $tmp/c/verdict.csv"
"$bin" --workload free --duration 10 --lumped 10 --modal 3 --quiet --out "$tmp/free"; rc=$?
check "free workload: exit 0 and a report" "[ $rc -eq 0 ] && grep -q 'free tether' $tmp/free/report.md"
out=$("$bin" --workload free --set tug.burn_start=5 --set tug.burn_end=2 --out "$tmp/bad" 2>&1); rc=$?
check "free workload: a burn that ends before it starts: exit 2 naming the key, nothing written" \
      "[ $rc -eq 2 ] && grep -q 'tug.burn_end = 2: must be after tug.burn_start = 5' <<<\"\$out\" && [ ! -e $tmp/bad ]"
exit $fail

#!/usr/bin/env bash
# tests/ref/reference_test.sh FLEXODE_TOW TOW_REF — flexode-tow's paper cases
# 1-3 with unbreakable panels (panel.break_q=inf), massless spring tether,
# 0-100 s, at h = 2 ms (the default) and 1 ms, against the independent
# reference model tests/ref/tow_ref.c (docs/verification.md). tow_ref runs
# its own self-checks (roots, orthogonality, frequencies, eigenfrequencies of
# its mass matrix, momentum, angular momentum, energy) and fails if any
# signal (tip1, tip2, tension, phi, debris omega, bus z) is out of its bound.
set -uo pipefail
tow=$1 ref=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
for c in 1 2 3; do
  for h in 0.002 0.001; do
    if ! "$tow" --case "$c" --set panel.break_q=inf --set tether.model=spring --duration 100 --dt "$h" \
        --out "$dir/c${c}_$h" --quiet; then
      echo "FAIL: flexode-tow case $c h $h exited with status $?"; fail=1; continue
    fi
  done
  "$ref" --case "$c" --duration 100 --compare "$dir/c${c}_0.002/timeseries.csv" "$dir/c${c}_0.001/timeseries.csv" || fail=1
done
# Negative control: a bus 10 kg (0.3 %) lighter in flexode only must fail the
# comparison (measured: tips 1.8 %, tension 1.5 % of their amplitudes, bound 0.15 %).
for h in 0.002 0.001; do
  "$tow" --case 2 --set panel.break_q=inf --set debris.mass=2990 --duration 100 --dt "$h" --out "$dir/neg_$h" --quiet || fail=1
done
if "$ref" --case 2 --duration 100 --compare "$dir/neg_0.002/timeseries.csv" "$dir/neg_0.001/timeseries.csv" > "$dir/neg.log"; then
  echo "FAIL: negative control (debris.mass=2990 in flexode only) passed the comparison"; cat "$dir/neg.log"; fail=1
else
  echo "ok   negative control: debris.mass=2990 in flexode only fails the comparison"
fi
exit $fail

# tests/sweep/lib.sh — shared by the flexode-sweep tests (bash).
# usage in a test: source lib.sh SWEEP FAKE WORKDIR; then check/report.
set -uo pipefail
SWEEP=$(realpath "$1")
FAKE=$(realpath "$2")
WORK=$(realpath -m "$3")
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
npass=0
nfail=0

# check DESCRIPTION COMMAND...: counts and prints ok/FAIL
check() {
  local what=$1
  shift
  if "$@"; then npass=$((npass + 1)); echo "ok   $what"
  else nfail=$((nfail + 1)); echo "FAIL $what"; fi
}

# closing line in the kit's format (tests/check.h): "N passed, M failed"
report() {
  echo "$npass passed, $nfail failed"
  [ "$nfail" -eq 0 ]
}

# col FILE NAME: the values of CSV column NAME (fields before the last,
# free-text message column hold no commas)
col() {
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } { print $c }' "$1"
}

# csv_no_wall FILE: the CSV without its wall_s column (the one thing that differs between runs)
csv_no_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i }
           { out = ""; for (i = 1; i <= NF; i++) if (i != w) out = out (out == "" && i == 1 ? "" : ",") $i; print out }' "$1"
}

# jq_num FILE EXPR: a number from JSON, empty for null
jq_num() { jq -r "$2 // empty" "$1"; }

# same_num A B: numerically equal (both empty counts as equal)
same_num() { awk -v a="$1" -v b="$2" 'BEGIN { exit !((a == "" && b == "") || (a != "" && b != "" && a + 0 == b + 0)) }'; }

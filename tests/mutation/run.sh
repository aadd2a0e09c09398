#!/usr/bin/env bash
# tests/mutation/run.sh — the mutation harness (docs/verification.md, "Mutants").
#
#   tests/mutation/run.sh [--src DIR] [--work DIR] [--all] [--no-baseline] [--jobs N] [ID ...]
#
# Copies the source tree DIR (default: this repository; tracked and untracked,
# not ignored files) to a scratch directory, builds it once, then for every
# mutant of tests/mutation/mutants.txt (or the IDs given): applies it (every
# substitution must occur exactly once, else the harness stops with status 2
# naming the mutant: the code moved), rebuilds what changed, runs the mutant's
# killing tests in order (the first failure kills it; --all: the whole suite
# except the image, slurm and mutation labels, as for the old suite's score,
# restricted to the tests that can execute the mutated file, see scope())
# and restores the file. First (unless --no-baseline) the same tests must pass
# on the unmutated copy, so that a kill means something.
# Prints one line per mutant and the score; writes WORK/report.tsv.
# Exit status: 0 every mutant killed, 1 some survived, 2 harness error.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
work= all=0 baseline=1 jobs=2 ids=()
while [ $# -gt 0 ]; do
  case $1 in
    --src) src=$(cd "$2" && pwd); shift 2 ;;
    --work) work=$2; shift 2 ;;
    --all) all=1; shift ;;
    --no-baseline) baseline=0; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) ids+=("$1"); shift ;;
  esac
done
muts=$here/mutants.txt
apply="perl $here/apply.pl $muts"
if [ -z "$work" ]; then work=$(mktemp -d /tmp/flexode-mutation.XXXXXX); trap 'rm -rf "$work"' EXIT; fi
mkdir -p "$work"
t_start=$(date +%s)

# every mutant must apply to the tree under test before anything runs
if ! $apply check "$src"; then echo "run.sh: mutants do not apply to $src (see above)" >&2; exit 2; fi

echo "== copying $src to $work/src"
rm -rf "$work/src" "$work/pristine"; mkdir -p "$work/src"
if git -C "$src" rev-parse --git-dir > /dev/null 2>&1; then
  (cd "$src" && git ls-files -co --exclude-standard -z | xargs -0 tar cf - 2>/dev/null) | tar xf - -C "$work/src"
else
  (cd "$src" && tar cf - --exclude='./build*' --exclude=./out .) | tar xf - -C "$work/src"
fi
cp -a "$work/src" "$work/pristine"
echo "== building (once)"
if ! cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$work/cmake.log" 2>&1 ||
   ! cmake --build "$work/build" -j"$jobs" > "$work/build.log" 2>&1; then
  tail -20 "$work/build.log" "$work/cmake.log" 2>/dev/null; echo "run.sh: the unmutated tree does not build" >&2; exit 2
fi

mapfile -t rows < <($apply list)
sel=()
for r in "${rows[@]}"; do
  id=${r%%$'\t'*}
  if [ ${#ids[@]} -eq 0 ]; then sel+=("$r"); else for i in "${ids[@]}"; do [ "$i" = "$id" ] && sel+=("$r"); done; fi
done
[ ${#sel[@]} -gt 0 ] || { echo "run.sh: no such mutant: ${ids[*]}" >&2; exit 2; }

# --all: the suite's tests that can run the mutated file (a test that never
# executes it cannot kill it): the sweeper's files only reach the test_sw_*
# tests, the lumped and modal tethers only tests/fidelity and tow_cli, the
# other tow and tether files every test but the sweeper's; engine/ reaches all.
scope() {
  case $1 in
    flex/contact.c|flex/membrane.c|scenarios/sweeper/*) echo "-R ^test_sw_" ;;
    flex/tether_lumped.c|flex/tether_modal.c) echo "-R ^(test_tether_|fidelity_cli|tow_cli)" ;; # the only tests with those tethers
    flex/*|scenarios/*) echo "-E ^test_sw_" ;;
    *) echo "" ;;
  esac
}
suite_args=(-LE 'image|slurm|mutation')
run_tests() { # $1: space-separated test names (ignored with --all); $2: the mutated file; prints the first failing test, status 1 if one failed
  if [ $all -eq 1 ]; then
    # the quick tests one by one, quickest first (CTest's cost data of the
    # baseline), the first failure stops; then the long ones in parallel
    local log=$work/ctest.log cost=$work/build/Testing/Temporary/CTestCostData.txt t quick=() long=()
    local names
    names=$(cd "$work/build" && ctest "${suite_args[@]}" $(scope "${2:-}") -N | sed -nE 's/^ *Test +#[0-9]+: ([^ ]+).*/\1/p')
    while read -r t c; do
      [ -n "$t" ] || continue
      if awk -v c="$c" 'BEGIN { exit !(c < 20) }'; then quick+=("$t"); else long+=("$t"); fi
    done < <(for t in $names; do echo "$t $(awk -v t="$t" '$1 == t { print $3 }' "$cost" 2>/dev/null | head -1)"; done |
             awk '{ print $1, ($2 == "" ? 1 : $2) }' | sort -k2 -g)
    for t in "${quick[@]}"; do
      if ! (cd "$work/build" && ctest -R "^${t}\$" > "$log" 2>&1); then echo "$t"; return 1; fi
    done
    [ ${#long[@]} -gt 0 ] || return 0
    local re
    re=$(printf '%s|' "${long[@]}"); re="^(${re%|})\$"
    (cd "$work/build" && ctest -R "$re" --stop-on-failure -j"$jobs" > "$log" 2>&1)
    if [ $? -ne 0 ]; then
      grep -E '^\s+[0-9]+ - ' "$log" | sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/' | head -3 | tr '\n' ' '
      return 1
    fi
    return 0
  fi
  local t
  for t in $1; do
    if ! (cd "$work/build" && ctest -R "^${t}\$" > "$work/ctest.log" 2>&1); then echo "$t"; return 1; fi
    if grep -q 'No tests were found' "$work/ctest.log"; then echo "run.sh: no test named $t" >&2; echo "NO-SUCH-TEST:$t"; return 2; fi
  done
  return 0
}

if [ $baseline -eq 1 ]; then
  echo "== baseline: the killing tests pass on the unmutated tree"
  if [ $all -eq 1 ]; then names=all; else
    names=$(for r in "${sel[@]}"; do IFS=$'\t' read -r _ _ tests _ <<< "$r"; echo $tests; done | tr ' ' '\n' | awk 'NF && !s[$0]++' | tr '\n' ' ')
  fi
  out=$(run_tests "$names"); rc=$?
  if [ $rc -ne 0 ]; then echo "run.sh: baseline failed ($out): fix the suite first" >&2; exit 2; fi
fi

printf '%s\t%s\t%s\t%s\t%s\n' id file result killed_by what > "$work/report.tsv"
killed=0 survived=0 errors=0
for r in "${sel[@]}"; do
  IFS=$'\t' read -r id file tests what <<< "$r"
  t0=$(date +%s)
  # rebuild only what the mutant's tests run (their executables: CTest's commands
  # under the build tree); everything with --all
  targets=()
  if [ $all -eq 0 ]; then
    re=$(printf '%s|' $tests); re="^(${re%|})\$"
    mapfile -t targets < <(cd "$work/build" && ctest --show-only=json-v1 -R "$re" 2>/dev/null |
      jq -r '.tests[].command[]' | grep "^$work/build/" | while read -r f; do [ -x "$f" ] && basename "$f"; done | sort -u)
  fi
  if ! $apply apply "$work/src" "$id"; then errors=$((errors + 1)); res=ERROR by=apply
  elif ! cmake --build "$work/build" -j"$jobs" ${targets[@]:+--target "${targets[@]}"} > "$work/build_$id.log" 2>&1; then
    errors=$((errors + 1)); res=ERROR by=build; tail -5 "$work/build_$id.log"
  else
    out=$(run_tests "$tests" "$file"); rc=$?
    if [ $rc -eq 1 ]; then killed=$((killed + 1)); res=killed by=$out
    elif [ $rc -eq 2 ]; then errors=$((errors + 1)); res=ERROR by=$out
    else survived=$((survived + 1)); res=SURVIVED by=-; fi
  fi
  cp -p "$work/pristine/$file" "$work/src/$file" && touch "$work/src/$file"
  printf '%-4s %-28s %-9s %-32s %4ss  %s\n' "$id" "$file" "$res" "$by" $(( $(date +%s) - t0 )) "$what"
  printf '%s\t%s\t%s\t%s\t%s\n' "$id" "$file" "$res" "$by" "$what" >> "$work/report.tsv"
done
n=${#sel[@]}
echo "mutation score: $killed/$n killed, $survived survived, $errors errors ($(( $(date +%s) - t_start )) s; report $work/report.tsv)"
[ $errors -gt 0 ] && exit 2
[ $survived -gt 0 ] && exit 1
exit 0

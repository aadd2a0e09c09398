# tests/cli_lib.sh — what the command-line tests of one executable share
# (tests/tow/cli_test.sh, tests/shaper/shaper_cli.sh). Source it after setting
# BIN (the executable under test). It makes the scratch directory $T (removed
# on exit) and defines:
#   ok TEXT / bad TEXT   count a passed / failed check and print it
#   expect2 WANT ARGS... run "$BIN --quiet --duration 1 --out DIR ARGS...": it
#                        must exit 2, print exactly one stderr line containing
#                        WANT (grep pattern) and create no DIR — the bad-input
#                        contract of README.md
#   report               print "N passed, M failed"; the exit status says
#                        whether all passed (use it last)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }
expect2() {
  local want="$1"; shift
  local out="$T/out-$pass-$fail"
  "$BIN" --quiet --duration 1 --out "$out" "$@" > "$T/stdout" 2> "$T/stderr"
  local rc=$? lines
  lines=$(wc -l < "$T/stderr")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "$want" "$T/stderr" && [ ! -e "$out" ]; then
    ok "exit 2: $* -> $(cat "$T/stderr")"
  else
    bad "expected exit 2 naming '$want' for: $* (rc $rc, $lines lines: $(cat "$T/stderr"), out exists: $([ -e "$out" ] && echo yes || echo no))"
  fi
}
report() {
  echo "$pass passed, $fail failed"
  [ $fail -eq 0 ]
}

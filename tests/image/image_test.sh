#!/usr/bin/env bash
# tests/image/image_test.sh MODE BIN SRC OUT [NAME]
#   compare NAME    re-render golden NAME and compare with tests/golden/NAME.png
#   neg-camera NAME / neg-deflect NAME
#                   render NAME with the camera moved / the panels bent more:
#                   passes only when flexode-imgdiff says "different" (exit 1)
#   determinism     the same frames twice give the same bytes (shots, and
#                   flexode-tow --frames through the writer thread)
#   imgdiff-cli     flexode-imgdiff's exit codes and messages
set -u
mode=$1 bin=$2 src=$3 out=$4 name=${5:-}
. "$src/tests/image/golden.sh"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

render() { # dir name extra...
  golden_render "$bin" "$@" || fail "rendering $2"
}

compare() { # dir name -> imgdiff status
  "$bin/flexode-imgdiff" "$src/tests/golden/$2.png" "$1/$2.png" --out "$1/$2.diff.png" --tol "$GOLDEN_TOL"
}

case $mode in
compare)
  [ -f "$src/tests/golden/$name.png" ] || fail "tests/golden/$name.png missing (make update-golden)"
  render "$out/new" "$name"
  compare "$out/new" "$name" || fail "$name differs from its golden: see $out/new/$name.diff.png"
  ;;
neg-camera|neg-deflect)
  # shellcheck disable=SC2086
  if [ $mode = neg-camera ]; then render "$out/$mode" "$name" $NEG_CAMERA; else render "$out/$mode" "$name" $NEG_DEFLECT; fi
  compare "$out/$mode" "$name"; st=$?
  [ $st -eq 1 ] || fail "$mode: the comparison must report a difference (exit 1), got $st"
  echo "ok: $mode is detected"
  ;;
determinism)
  for k in a b; do render "$out/det_$k" tow_deflect; done
  cmp "$out/det_a/tow_deflect.png" "$out/det_b/tow_deflect.png" || fail "two renderings differ"
  for k in a b; do
    "$bin/flexode-tow" --case 2 --duration 2 --fps 5 --frames --size 160x120 --quiet --out "$out/tow_$k" || fail "flexode-tow --frames"
  done
  n=$(ls "$out/tow_a/frames" | wc -l)
  [ "$n" -eq 11 ] || fail "expected 11 frames for 2 s at 5 fps, got $n"
  for f in "$out"/tow_a/frames/*.png; do cmp "$f" "$out/tow_b/frames/$(basename "$f")" || fail "$(basename "$f") differs"; done
  ls "$out"/tow_a/frames | grep -q tmp && fail "a temporary frame file was left"
  echo "ok: $n frames byte-identical across runs"
  ;;
imgdiff-cli)
  d="$bin/flexode-imgdiff" g="$src/tests/golden/tow_t0.png"
  "$d" "$g" "$g" >/dev/null || fail "an image must equal itself"
  msg=$("$d" "$out/missing.png" "$g" 2>&1); st=$?
  [ $st -eq 2 ] && [[ $msg == *missing.png* ]] || fail "missing file: status $st, message '$msg'"
  msg=$("$d" "$src/tests/image/golden.sh" "$g" 2>&1); st=$?
  [ $st -eq 2 ] && [[ $msg == *golden.sh*"Not a PNG"* ]] || fail "not a PNG: status $st, message '$msg'"
  "$d" "$g" "$g" --tol frac=2 >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad --tol must exit 2"
  "$d" "$g" "$src/tests/golden/tow_deflect.png" >/dev/null; [ $? -eq 1 ] || fail "different images must exit 1"
  echo "ok: imgdiff exit codes"
  ;;
*) fail "unknown mode $mode" ;;
esac

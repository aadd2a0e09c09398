#!/usr/bin/env bash
# tools/update-golden.sh [BUILD] — regenerates tests/golden/*.png (make update-golden).
# Legitimate only when the picture is meant to change (docs/render.md): a
# deliberate change of the renderer's look or defaults, or of the tow's
# physics, reviewed by looking at the old and new frames side by side.
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
. "$root/tests/image/golden.sh"
mkdir -p "$root/tests/golden"
for n in $(golden_names); do
  spec=$(golden_shot "$n")
  t=${spec%% *}
  # shellcheck disable=SC2086
  "$build/bin/render_tow_shots" --out "$root/tests/golden" --shot "$n@$t" $GOLDEN_ARGS ${spec#"$t"}
  echo "update-golden: tests/golden/$n.png ($(stat -c %s "$root/tests/golden/$n.png") bytes)"
done
echo "update-golden: look at them, then git add tests/golden" >&2

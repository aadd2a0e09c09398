#!/usr/bin/env bash
# tools/update-golden.sh [BUILD] — regenerates tests/golden/*.png (make update-golden).
# Legitimate only when the picture is meant to change (docs/render.md): a
# deliberate change of the renderer's look or defaults, or of a scene's
# physics, reviewed by looking at the old and new frames side by side.
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
. "$root/tests/image/golden.sh"
for n in $(golden_names); do
  golden_render "$build/bin" "$root/tests/golden" "$n"
  echo "update-golden: tests/golden/$n.png ($(stat -c %s "$root/tests/golden/$n.png") bytes)"
done
echo "update-golden: look at them, then git add tests/golden" >&2

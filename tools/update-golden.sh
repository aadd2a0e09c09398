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
shots=()
for s in $GOLDEN_SHOTS; do shots+=(--shot "$s"); done
# shellcheck disable=SC2086
"$build/bin/render_tow_shots" --out "$root/tests/golden" "${shots[@]}" $GOLDEN_ARGS
for s in $GOLDEN_SHOTS; do echo "update-golden: tests/golden/${s%@*}.png ($(stat -c %s "$root/tests/golden/${s%@*}.png") bytes)"; done
echo "update-golden: look at them, then git add tests/golden" >&2

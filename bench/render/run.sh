#!/usr/bin/env bash
# bench/render/run.sh [BUILD] — the renderer's benchmark: ms per frame by
# stage and PNG settings (bench-render), then what --frames --fps 25 adds to
# a 200 s tow of case 2 (5001 frames at 640x480, aa 2). Never fails a build.
set -u
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/bench-render" --frames "${BENCH_RENDER_FRAMES:-200}" --out "$tmp"
echo
wall() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
tow="$build/bin/flexode-tow --case 2 --duration 200 --quiet"
plain=$(wall $tow --out "$tmp/plain")
frames=$(wall $tow --out "$tmp/frames" --frames --fps 25)
n=$(ls "$tmp/frames/frames" | wc -l)
printf '200 s tow, case 2: %.2f s without frames, %.2f s with --frames --fps 25 (%d frames, 640x480 aa 2):\n' "$plain" "$frames" "$n"
printf '  frames add %.2f s = %.2f ms per frame\n' "$(echo "$frames - $plain" | bc -l)" "$(echo "($frames - $plain) * 1000 / $n" | bc -l)"

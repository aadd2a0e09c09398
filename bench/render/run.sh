#!/usr/bin/env bash
# bench/render/run.sh [BUILD] — the renderer's benchmark: ms per frame by
# stage and PNG settings (bench-render), flexode's 640x480 frames against a
# plain OSMesa floor in one process (bench-render-floor: issue 10, goal 3;
# docs/render.md), then what --frames --fps 25 adds to
# a 200 s tow of case 2 (5001 frames at 640x480, aa 2), in wall time and in
# CPU time (the writer thread overlaps PNG encoding with stepping and
# drawing, so the wall cost is below the CPU cost). Never fails a build.
set -u
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/bench-render" --frames "${BENCH_RENDER_FRAMES:-200}" --out "$tmp"
echo
uptime
"$build/bin/bench-render-floor" --frames "${BENCH_RENDER_FRAMES:-200}" --out "$tmp"
echo
TIMEFORMAT='%R %U %S'
run() { { time "$@" >/dev/null 2>&1; } 2>&1; } # -> "wall user sys"
tow="$build/bin/flexode-tow --case 2 --duration 200 --quiet"
read -r w0 u0 s0 < <(run $tow --out "$tmp/plain")
read -r w1 u1 s1 < <(run $tow --out "$tmp/frames" --frames --fps 25)
n=$(ls "$tmp/frames/frames" | wc -l)
printf '200 s tow, case 2 (load average %s): without frames %.2f s wall, %.2f s CPU; with --frames --fps 25 (%d frames, 640x480 aa 2) %.2f s wall, %.2f s CPU\n' \
  "$(cut -d' ' -f1 /proc/loadavg)" "$w0" "$(echo "$u0 + $s0" | bc -l)" "$n" "$w1" "$(echo "$u1 + $s1" | bc -l)"
printf '  frames add %.2f ms wall and %.2f ms CPU per frame\n' "$(echo "($w1 - $w0) * 1000 / $n" | bc -l)" \
  "$(echo "($u1 + $s1 - $u0 - $s0) * 1000 / $n" | bc -l)"

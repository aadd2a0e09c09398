#!/usr/bin/env bash
# bench/sweeper/run.sh BUILD — the sweeper's cost split and grid scaling,
# then the default scenario end to end (wall clock; a shared machine is noisy).
B="${1:-build}"
"$B/bin/bench-sweeper" 20 full

#!/usr/bin/env bash
# tools/slurm/stop.sh DIR — stops the daemons that tools/slurm/start.sh DIR
# started (by their pid files in DIR, nothing else), and waits for them to exit.
D=$(realpath -m "${1:?usage: stop.sh DIR}")
for f in "$D"/slurmd.pid "$D"/slurmctld.pid "$D"/munge/munged.pid; do
  [ -s "$f" ] || continue
  pid=$(cat "$f")
  kill "$pid" 2> /dev/null || continue
  for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2> /dev/null || true
done
exit 0

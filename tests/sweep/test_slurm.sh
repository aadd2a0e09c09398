#!/usr/bin/env bash
# Slurm backend on a real single-node cluster (issue 6): tools/slurm/start.sh
# starts munged, slurmctld and slurmd from Debian's packages with a generated
# slurm.conf for this host; a sweep with --slurm --wait, and one submitted
# without waiting and gathered with --collect, must give the same points.csv
# (less wall_s) as the local backend: the oracle is the local backend, itself
# checked against runs by hand in test_grid.sh. The daemons are stopped on exit.
# Skips (77) only when the packages are missing and cannot be installed.
TOOLS=$(realpath "$4")
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
t0=$(date +%s.%N)
have() { for b in munged slurmctld slurmd sbatch squeue sinfo; do command -v $b > /dev/null || return 1; done; }
if ! have; then
  echo "slurm packages missing: trying tools/install-deps.sh"
  bash "$TOOLS"/install-deps.sh || true
  have || { echo "SKIP: slurm-wlm/munge not installed and not installable here"; exit 77; }
fi
CL=$WORK/cluster
trap 'bash "$TOOLS"/slurm/stop.sh "$CL"' EXIT
if ! bash "$TOOLS"/slurm/start.sh "$CL" > start.out; then
  echo "FAIL cluster did not start"; tail -n 20 "$CL"/log/*.log; exit 1
fi
export SLURM_CONF=$CL/slurm.conf
check "cluster up: one idle node" [ "$(sinfo -h -o %T)" = idle ]

# 12 points, one of them failing on purpose (x = oops), in array tasks of 5
cat > s.cfg <<CFG
scenario = "$FAKE";
set = ["sleep=0.05"];
grid = ( { key = "x"; values = (1, "oops", 2); },
         { key = "y"; scale = "linear"; from = 0.0; to = 3.0; n = 4; } );
collect = ["f", "g", "arr[1]"];
fail_if = "f > 3";
CFG
"$SWEEP" s.cfg --out local --jobs 2 --quiet
check "local backend ran" [ $? -eq 0 ]
"$SWEEP" s.cfg --out slurm --slurm --wait --chunk 5 --time 00:05:00 --partition test 2> slurm.err
check "--slurm --wait exits 0" [ $? -eq 0 ]
check "one job array of 3 tasks" grep -q '^#SBATCH --array=0-2$' slurm/slurm/sweep.sbatch
check "each array task wrote its log" [ "$(ls slurm/slurm/task_*.out | wc -l)" -eq 3 ]
check "points ran as Slurm tasks (job id recorded)" [ -s slurm/slurm/jobid ]
check "collected points equal the local backend's" cmp -s <(csv_no_wall local/points.csv) <(csv_no_wall slurm/points.csv)
check "failed point recorded as locally" [ "$(col slurm/points.csv status | grep -c failed)" -eq 4 ]

# submit and return; wait for the queue to empty; gather with --collect
"$SWEEP" s.cfg --out later --slurm --chunk 4 --quiet
check "--slurm without --wait returns at once" [ $? -eq 0 -a ! -e later/points.csv ]
job=$(cat later/slurm/jobid)
for _ in $(seq 240); do [ -z "$(squeue -h -j $job 2> /dev/null)" ] && break; sleep 0.5; done
"$SWEEP" later --collect --quiet
check "--collect after the job: equal to the local backend's" cmp -s <(csv_no_wall local/points.csv) <(csv_no_wall later/points.csv)
echo "slurm test took $(awk -v a=$t0 -v b=$(date +%s.%N) 'BEGIN { printf "%.1f", b - a }') s"
report

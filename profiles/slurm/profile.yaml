# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, installed with the dev extras).
#   snakemake --profile profiles/slurm              full reproduction, one cluster job per rule instance
#   snakemake --profile profiles/slurm study        the parameter study, one job per grid point
# Edit the account/partition for your site (or pass --default-resources slurm_account=... slurm_partition=...).
# A cluster without job accounting (no slurmdbd; `sacct` answers but never sees a job end, so the run waits
# forever) needs two options on the command line:
#   snakemake --profile profiles/slurm study --slurm-status-command squeue --slurm-no-account
# They are not set here: on a cluster with accounting, sacct is the reliable status query. The tests run the
# smoke study this way on a one-node cluster (tests/slurm_cluster.py; CI installs slurm-wlm and munge).
# Every rule reads and writes files only (no shared in-memory state), so jobs may run on any node that sees
# the repository on a shared filesystem.
executor: slurm
jobs: 100                    # at most this many jobs queued at once
latency-wait: 60             # seconds to wait for outputs to appear on the shared filesystem
rerun-incomplete: true
nolock: true
retries: 1
default-resources:
  slurm_partition: "compute"   # site-specific: change
  runtime: 20                  # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  model:        {runtime: 10, mem_mb: 4000}
  linear:       {runtime: 10}
  simulate:     {runtime: 20}
  ramp:         {runtime: 30}
  study_point:  {runtime: 30}
  calibration:  {runtime: 20}

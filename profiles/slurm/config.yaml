# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm 2.x).
# Use: snakemake --profile profiles/slurm   (docs/cluster.md: partition, account,
# resources per rule, logs).
# Each rule declares threads, mem_mb and runtime; the plugin turns them into the
# sbatch request (--cpus-per-task, --mem, --time).
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
# Job status by `squeue`, which answers wherever `sbatch` works, with or without
# an accounting database. The plugin's default, `sacct`, fails on clusters
# without accounting ("Slurm accounting storage is disabled"), and the plugin then
# stops tracking the submitted jobs: the run waits forever. squeue sees finished
# jobs for MinJobAge (SLURM's default 300 s); the plugin itself switches to sacct
# when MinJobAge is below 3x the status check interval (40 s by default).
# On a cluster with accounting you may use `--slurm-status-command sacct` (it also
# reports why a job failed).
slurm-status-command: squeue
# SLURM's own logs of each job: .snakemake/slurm_logs/rule_<rule>/<wildcards>/<jobid>.log
# (deleted after success unless --slurm-keep-successful-logs).
default-resources:
  mem_mb: 2000
  runtime: 30
  # slurm_partition: "compute"
  # slurm_account: "my-account"

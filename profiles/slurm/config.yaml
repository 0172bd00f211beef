# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm).
# Use: snakemake --profile profiles/slurm
# Each rule declares threads, mem_mb and runtime; the plugin turns them into
# sbatch requests. Set your partition/account below or via
# `--default-resources slurm_partition=... slurm_account=...`.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
default-resources:
  mem_mb: 2000
  runtime: 30
  # slurm_partition: "compute"
  # slurm_account: "my-account"

# Snakemake profile that submits every job as a separate, detached process with a
# minimal environment (snakemake-executor-plugin-cluster-generic). It stands in for
# a batch scheduler on one machine and shows that no job depends on state outside
# its declared inputs. Use: snakemake --profile profiles/cluster-generic
executor: cluster-generic
cluster-generic-submit-cmd: "profiles/cluster-generic/submit.sh"
jobs: 2
latency-wait: 10
rerun-incomplete: true

# Workflow profile that Snakemake picks up by itself (it reads profiles/default/
# when no --workflow-profile is given), so `make run` and a plain
# `snakemake --cores 2` use it. Other profiles (profiles/slurm) are combined with
# it key by key.
#
# A run killed hard (kill -9, power loss) can leave outputs of jobs that ran on
# after Snakemake died: complete files (written atomically) that Snakemake's
# metadata still marks incomplete. Without this setting the next run stops with
# IncompleteFilesException; with it, those jobs are rerun.
rerun-incomplete: true

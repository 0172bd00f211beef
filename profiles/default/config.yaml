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
#
# The greedy job selector: with every rule of the default target given a priority
# (rules/common.smk, PRIORITY) it starts the ready jobs of highest priority, as the ILP
# selector does, without starting a CBC solver process each time it picks jobs (0.08 s a
# solve on the loaded machine; some 60 picks in a default run).
scheduler: greedy

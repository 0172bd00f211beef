# Gear test-rig workflow: geometry -> FE contact -> rig dynamics -> report.
#
# Run `snakemake --cores 2` (or `make run`). Each stage's rules live in
# rules/<stage>.smk, their helpers (paths, config values, input and params
# functions) by stage in rules/common.smk, included first. Each rule passes
# exactly the config keys its command reads (`params:`) and lists exactly the
# project modules its command imports (`input: code=`), both from the command's
# declaration (pipeline/params.py), so a change reruns only what reads it
# (docs/rerun.md).

import os

from pipeline.process import one_blas_thread as _one_blas_thread

# One BLAS thread in every job: Snakemake runs one job per core, and the threads a BLAS
# starts for each core spin while they wait, on the cores of the other jobs. Set before
# anything here imports NumPy, so every job inherits it.
_one_blas_thread()

from pipeline import config as _cfg

# Read config.yaml with the project's reader first: Snakemake's own gives no line
# or column for a YAML error. (--configfile may replace a missing config.yaml.)
if os.path.exists("config.yaml"):
    try:
        _cfg.read_mapping("config.yaml")
    except _cfg.ConfigError as _err:
        raise SystemExit(str(_err))


configfile: "config.yaml"


# Validate (and fill defaults) before any job is scheduled, and check the input
# files the config names (the rig file), so a bad one stops the run here.
try:
    _cfg.validate(config, check_files=True)
except _cfg.ConfigError as _err:
    raise SystemExit(f"config.yaml: {_err}")

# A results folder the workflow cannot write to would fail its jobs only after Snakemake
# removed their old outputs: refuse to start instead (the outputs stay as they are).
from pipeline.atomic import unwritable_folders as _unwritable

if _unwritable("results"):
    raise SystemExit(
        "results: cannot write to "
        + ", ".join(str(p) for p in _unwritable("results")[:5])
        + " (make it writable, or remove it to rebuild its outputs); nothing was run"
    )

# The project's modules compiled to bytecode once for all the jobs (pipeline/bytecode.py):
# where the environment says not to write bytecode, every job compiled them again.
from pipeline.bytecode import write_bytecode as _write_bytecode

_write_bytecode()

# benchmarks/cold_run.py sets this to record each job's wall time, CPU time and peak
# memory (GNU time); `env` lets a command start with environment assignments, as the
# integrator jobs' do.
if os.environ.get("GEAR_RIG_MEASURE_TO"):
    shell.prefix(
        f"/usr/bin/time -a -o '{os.environ['GEAR_RIG_MEASURE_TO']}' -f '%e\t%U\t%S\t%M\t%C' env "
    )


# Rules with a `group:` (a tiny job and the job it follows: the geometry figure, a
# torque's gather and gauges, each Poincare map) travel in one batch job on a cluster
# (profiles/slurm); a local run ignores groups. Each job keeps its own outputs, so
# what reruns is the same either way.
include: "rules/common.smk"
include: "rules/geometry.smk"
include: "rules/fem.smk"
include: "rules/dynamics.smk"
include: "rules/modal.smk"
include: "rules/report.smk"
include: "rules/sweeps.smk"
include: "rules/reproduction.smk"
include: "rules/unknowns.smk"
include: "rules/band.smk"


localrules: all, sensitivity, poincare, studies


rule all:
    default_target: True
    input:
        ALL_TARGETS,


# The studies, one command each (README, "Studies"): snakemake --cores 2 sensitivity
rule sensitivity:
    input:
        SENSITIVITY_TARGETS,


rule poincare:
    input:
        POINCARE_TARGETS,


rule studies:
    input:
        STUDIES_TARGETS,


# every rule's files lie in the results folder (workflow.results_dir): a new one reruns all
dag_key("workflow.results_dir", *(r.name for r in workflow.rules if r.name != "all"))

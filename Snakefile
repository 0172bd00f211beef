# Gear test-rig workflow: geometry -> FE contact -> rig dynamics -> report.
#
# Run `snakemake --cores 2` (or `make run`). Each stage's rules live in
# rules/<stage>.smk; config values reach rules through `params:` only, and each
# rule lists its own package's sources as inputs so that a code change reruns
# that stage and what depends on it.

import json
import os
import sys
from pathlib import Path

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

PY = sys.executable
RESULTS = "results"

# benchmarks/resources.py sets this to record each job's wall time and peak memory
# (GNU time), the measurements behind the rules' `mem_mb` and `runtime`.
if os.environ.get("GEAR_RIG_MEASURE_TO"):
    shell.prefix(
        f"/usr/bin/time -a -o {os.environ['GEAR_RIG_MEASURE_TO']} -f '%e\t%M\t%C' "
    )
#: Final outputs; each rules/<stage>.smk appends its own.
ALL_TARGETS = []


def src(package):
    """The Python sources of one stage package (a rule input: code changes rerun it)."""
    return sorted(str(p) for p in Path(package).glob("*.py")) + ["pipeline/atomic.py", "pipeline/cli.py"]


def as_json(obj):
    """A config section as JSON text for a stage's --params (quote it with :q)."""
    return json.dumps(obj, sort_keys=True)


include: "rules/geometry.smk"
include: "rules/fem.smk"
include: "rules/dynamics.smk"
include: "rules/modal.smk"
include: "rules/report.smk"
include: "rules/sweeps.smk"


rule all:
    default_target: True
    input:
        ALL_TARGETS,

# Rules of the design-of-experiments sweeps.
#
# Every design of config `sweeps.designs` is expanded at parse time; each point's merged
# config is validated (schema, stage checks, FE-vs-geometry checks) before any job runs.
# One job per point runs the real stages through their CLIs into
# results/sweeps/{design}/{point}/ and writes point.json; a collect job per design writes
# summary.csv and summary.png. Point ids come from the override values, so adding one
# value to a grid plans one new point job (and the collect job).

import json

from sweeps import design as _sweeps_design

dag_key("sweeps.designs", "sweeps_point", "sweeps_collect")
try:
    SWEEPS = _sweeps_design.plan(config)
except _cfg.ConfigError as _err:
    raise SystemExit(f"config.yaml: {_err}")


wildcard_constraints:
    sweep_design=r"[A-Za-z0-9][A-Za-z0-9_-]*",
    sweep_point=r"[A-Za-z0-9][A-Za-z0-9._=-]*",


def _sweep_point(wc):
    try:
        return SWEEPS[wc.sweep_design].points[wc.sweep_point]
    except KeyError:
        raise ValueError(f"no sweep point {wc.sweep_design}/{wc.sweep_point} in config.yaml")


def _sweep_point_inputs(wc):
    point = _sweep_point(wc)
    inputs = {"code": code("sweeps.cli:point")}
    if SWEEPS[wc.sweep_design].dynamics:
        inputs["rig"] = point.config["dynamics"]["rig_file"]
    return inputs


def _sweep_runtime(wc):
    """Minutes: the sum of the declared runtimes of the stage rules the point runs.

    geometry_build 10, fem_condense 20, per torque fem_sweep_chunk 15 + gather 5 + gauges 5,
    fem_summary 5; with dynamics fem_force_approach 15 and dynamics_steady 20 per frequency.
    (A coarse 2-point test design takes ~15 s per point; the default FE settings dominate.)
    """
    point = _sweep_point(wc)
    minutes = 10 + 20 + 25 * len(point.config["fem"]["torques_Nm"]) + 5
    if SWEEPS[wc.sweep_design].dynamics:
        minutes += 15 + 20 * len(point.config["dynamics"]["steady"]["mesh_frequencies_Hz"])
    return minutes


rule sweeps_point:
    input:
        unpack(_sweep_point_inputs),
    output:
        f"{RESULTS}/sweeps/{{sweep_design}}/{{sweep_point}}/point.json",
    params:
        p=lambda wc: json.dumps(
            _sweeps_design.job_sections(_sweep_point(wc).config, SWEEPS[wc.sweep_design].dynamics)
        ),
        overrides=lambda wc: json.dumps(_sweep_point(wc).overrides, sort_keys=True),
        dynamics=lambda wc: "--dynamics" if SWEEPS[wc.sweep_design].dynamics else "",
    threads: 1
    resources:
        mem_mb=3000,  # as fem_condense, the largest stage of a point
        runtime=_sweep_runtime,
    log:
        f"{RESULTS}/logs/sweeps/{{sweep_design}}/{{sweep_point}}.log",
    shell:
        "{PY:q} -m sweeps point --params {params.p:q} --design {wildcards.sweep_design}"
        " --point {wildcards.sweep_point} --overrides {params.overrides:q} {params.dynamics}"
        " --out {output:q} > {log:q} 2>&1"


rule sweeps_collect:
    input:
        points=lambda wc: [
            f"{RESULTS}/sweeps/{wc.sweep_design}/{pid}/point.json"
            for pid in SWEEPS[wc.sweep_design].points
        ],
        code=code("sweeps.cli:collect"),
    output:
        csv=f"{RESULTS}/sweeps/{{sweep_design}}/summary.csv",
        png=report(
            f"{RESULTS}/sweeps/{{sweep_design}}/summary.png",
            category="Design sweeps",
            caption="../sweeps/captions/summary.rst",
        ),
    params:
        p=lambda wc: json.dumps({"designs": [SWEEPS[wc.sweep_design].spec]}, sort_keys=True),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/sweeps/{{sweep_design}}/collect.log",
    shell:
        "{PY:q} -m sweeps collect --params {params.p:q} --design {wildcards.sweep_design}"
        " --points {input.points:q} --out-csv {output.csv:q} --out-png {output.png:q}"
        " > {log:q} 2>&1"


ALL_TARGETS.extend(
    [f"{RESULTS}/sweeps/{name}/summary.csv" for name in SWEEPS]
    + [f"{RESULTS}/sweeps/{name}/summary.png" for name in SWEEPS]
)

# Rules of the design-of-experiments sweeps.
#
# Every design of config `sweeps.designs` is expanded at parse time; each point's merged
# config is validated (schema, stage checks, FE-vs-geometry checks) before any job runs.
# One job per point runs the real stages through their CLIs into
# results/sweeps/{design}/{point}/ and writes point.json; a collect job per design writes
# summary.csv and summary.png. The plan and the helpers: rules/common.smk.


rule sweeps_point:
    input:
        unpack(sweep_point_inputs),
    output:
        f"{RESULTS}/sweeps/{{sweep_design}}/{{sweep_point}}/point.json",
    params:
        p=sweep_point_params,
        overrides=lambda wc: json.dumps(sweep_point(wc).overrides, sort_keys=True),
        dynamics=lambda wc: "--dynamics" if SWEEPS[wc.sweep_design].dynamics else "",
    threads: 1
    resources:
        mem_mb=3000,  # as fem_condense, the largest stage of a point
        runtime=sweep_runtime,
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

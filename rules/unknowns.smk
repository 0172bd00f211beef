# Rules of the unknowns study (analysis.unknowns, analysis.uncertainty,
# analysis.measurements): `snakemake --cores 2 unknowns`. The plan and the helpers are in
# rules/common.smk; what each job runs: sweeps/study.py and report/unknowns_study.py.


rule unknowns_fe:
    input:
        code=code("sweeps.cli:study-fe"),
    output:
        f"{UNK_DIR}/fe/{{unk_fe}}/fe.json",
    params:
        p=unk_fe_params,
    threads: 1
    resources:
        mem_mb=3000,  # as fem_condense
        runtime=30,  # geometry 10, condense 20
    log:
        f"{RESULTS}/logs/unknowns/fe/{{unk_fe}}.log",
    shell:
        "{PY:q} -m sweeps study-fe --params {params.p:q} --out {output:q} > {log:q} 2>&1"


rule unknowns_point:
    input:
        fe=lambda wc: unk_fe_json(unk_point(wc).fe_id),
        rig=lambda wc: unk_point(wc).config["dynamics"]["rig_file"],
        code=code("sweeps.cli:study-point"),
        warm=DYN_WARM,
    output:
        f"{UNK_DIR}/{{unk_design}}/{{unk_point}}/point.json",
    params:
        p=unk_point_params,
        overrides=lambda wc: json.dumps(unk_point(wc).overrides, sort_keys=True),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,  # LTCA 10, steady runs 5 per frequency, harmonic balance 5, per realization 10
    log:
        f"{RESULTS}/logs/unknowns/{{unk_design}}/{{unk_point}}.log",
    shell:
        "{PY:q} -m sweeps study-point --params {params.p:q} --fe {input.fe:q}"
        " --point {wildcards.unk_point} --overrides {params.overrides:q} --out {output:q}"
        " > {log:q} 2>&1"


rule unknowns_study:
    input:
        morris=unk_points("morris"),
        train=unk_points("train"),
        holdout=unk_points("holdout"),
        code=code("report.unknowns_cli:study"),
    output:
        json=f"{UNK_DIR}/study.json",
        sensitivity=f"{UNK_DIR}/sensitivity.png",
        identification=f"{UNK_DIR}/identification.png",
    params:
        p=cfg_params("report.unknowns_cli:study", "analysis"),
        d=cfg_params("report.unknowns_cli:study", "dynamics"),
        nominal=lambda wc: unk_nominal(),
        out=UNK_DIR,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    log:
        f"{RESULTS}/logs/unknowns/study.log",
    shell:
        "{PY:q} -m report.unknowns_cli study --params {params.p:q} --dynamics-params {params.d:q}"
        " --nominal {params.nominal:q} --morris {input.morris:q} --train {input.train:q}"
        " --holdout {input.holdout:q} --out-dir {params.out:q} > {log:q} 2>&1"


rule unknowns:
    input:
        UNKNOWNS_TARGETS,

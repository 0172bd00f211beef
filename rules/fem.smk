# Rules of the fem stage. Paths, config values and helpers: rules/common.smk.
#
# condense (mesh + one factorisation per body) -> sweep chunks per torque ->
# gather per torque -> gauges per torque -> summary; plus force-approach law,
# tip-relief calibration and figures, all reusing {RESULTS}/fem/compliance.npz.


rule fem_condense:
    input:
        pair=FEM_PAIR,
        code=code("fem.cli:condense"),
    output:
        f"{RESULTS}/fem/compliance.npz",
    params:
        p=cfg_params("fem.cli:condense", "fem"),
    priority: priority("fem_condense")
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    log:
        f"{RESULTS}/logs/fem/condense.log",
    shell:
        "{PY:q} -m fem condense --params {params.p:q} --pair {input.pair:q} --out {output:q} > {log:q} 2>&1"


rule fem_sweep_chunk:
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        code=code("fem.cli:sweep"),
    output:
        f"{RESULTS}/fem/chunks/ltca_{{torque}}Nm_{{chunk}}of{{nchunks}}.npz",
    params:
        p=cfg_params("fem.cli:sweep", "fem"),
    group:
        "fem_torque"
    priority: priority("fem_sweep_chunk")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    log:
        f"{RESULTS}/logs/fem/sweep_{{torque}}Nm_{{chunk}}of{{nchunks}}.log",
    shell:
        "{PY:q} -m fem sweep --params {params.p:q} --pair {input.pair:q} --model {input.model:q} "
        "--torque {wildcards.torque} --chunk {wildcards.chunk} --chunks {wildcards.nchunks} "
        "--out {output:q} > {log:q} 2>&1"


rule fem_gather:
    input:
        pair=FEM_PAIR,
        chunks=lambda wc: expand(
            f"{RESULTS}/fem/chunks/ltca_{{torque}}Nm_{{chunk}}of{{n}}.npz",
            torque=wc.torque,
            chunk=range(FEM_CHUNKS),
            n=FEM_CHUNKS,
        ),
        code=code("fem.cli:gather"),
    output:
        csv=f"{RESULTS}/fem/ltca_{{torque}}Nm.csv",
        npz=f"{RESULTS}/fem/ltca_{{torque}}Nm.npz",
    group:
        "fem_torque"
    priority: priority("fem_gather")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/fem/gather_{{torque}}Nm.log",
    shell:
        "{PY:q} -m fem gather --pair {input.pair:q} --chunks {input.chunks:q} "
        "--out-csv {output.csv:q} --out-npz {output.npz:q} > {log:q} 2>&1"


rule fem_turn:
    # the turn tables of the first batch of realizations of a set, one job: the condensed
    # model is loaded and each phase set up once for all of them (rules/common.smk)
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        deviations=[f"{DEV_DIR}/{{devset}}_r{k}.csv" for k in DEV_FIRST_KS],
        code=code("fem.cli:turn"),
    output:
        [f"{RESULTS}/fem/turn/{{devset}}/ltca_{DEV_TORQUE}Nm_r{k}.csv" for k in DEV_FIRST_KS],
    params:
        p=cfg_params("fem.cli:turn", "fem"),
    priority: priority("fem_turn")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    log:
        f"{RESULTS}/logs/fem/turn_{{devset}}_first.log",
    shell:
        "{PY:q} -m fem turn --params {params.p:q} --pair {input.pair:q} --model {input.model:q} "
        f"--deviations {{input.deviations:q}} --torque {DEV_TORQUE} --out {{output:q}} "
        "> {log:q} 2>&1"


if DEV_REST_KS:

    rule fem_turn_rest:
        # the default set's further realizations, one job
        input:
            pair=FEM_PAIR,
            model=f"{RESULTS}/fem/compliance.npz",
            deviations=[deviations_csv(DEV_SET, k) for k in DEV_REST_KS],
            code=code("fem.cli:turn"),
        output:
            [turn_table(DEV_SET, k) for k in DEV_REST_KS],
        params:
            p=cfg_params("fem.cli:turn", "fem"),
        priority: priority("fem_turn_rest")
        threads: 1
        resources:
            mem_mb=1000,
            runtime=60,
        log:
            f"{RESULTS}/logs/fem/turn_{DEV_SET}_rest.log",
        shell:
            "{PY:q} -m fem turn --params {params.p:q} --pair {input.pair:q} "
            f"--model {{input.model:q}} --deviations {{input.deviations:q}} --torque {DEV_TORQUE}"
            " --out {output:q} > {log:q} 2>&1"


rule fem_gauges:
    input:
        pair=FEM_PAIR,
        ltca=f"{RESULTS}/fem/ltca_{{torque}}Nm.npz",
        code=code("fem.cli:gauges"),
    output:
        f"{RESULTS}/fem/gauges_{{torque}}Nm.csv",
    params:
        p=cfg_params("fem.cli:gauges", "fem"),
    group:
        "fem_torque"
    priority: priority("fem_gauges")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/fem/gauges_{{torque}}Nm.log",
    shell:
        "{PY:q} -m fem gauges --params {params.p:q} --pair {input.pair:q} --ltca {input.ltca:q} "
        "--out {output:q} > {log:q} 2>&1"


rule fem_force_approach:
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        code=code("fem.cli:force-approach"),
    output:
        f"{RESULTS}/fem/force_approach.csv",
    params:
        p=cfg_params("fem.cli:force-approach", "fem"),
    priority: priority("fem_force_approach")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    log:
        f"{RESULTS}/logs/fem/force_approach.log",
    shell:
        "{PY:q} -m fem force-approach --params {params.p:q} --pair {input.pair:q} "
        "--model {input.model:q} --out {output:q} > {log:q} 2>&1"


rule fem_calibrate:
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        code=code("fem.cli:calibrate"),
    output:
        csv=f"{RESULTS}/fem/calibration.csv",
        json=f"{RESULTS}/fem/calibration.json",
    params:
        p=cfg_params("fem.cli:calibrate", "fem"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/fem/calibrate.log",
    shell:
        "{PY:q} -m fem calibrate --params {params.p:q} --pair {input.pair:q} --model {input.model:q} "
        "--out-csv {output.csv:q} --out-json {output.json:q} > {log:q} 2>&1"


rule fem_calibration_figure:
    input:
        curve=f"{RESULTS}/fem/calibration.csv",
        result=f"{RESULTS}/fem/calibration.json",
        code=code("fem.cli:calibration-figure"),
    output:
        png=report(
            f"{RESULTS}/fem/calibration.png",
            category="FE contact",
            caption="../report/captions/fem_calibration.rst",
        ),
    params:
        p=cfg_params("fem.cli:calibration-figure", "fem"),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/fem/calibration_figure.log",
    shell:
        "{PY:q} -m fem calibration-figure --params {params.p:q} --curve {input.curve:q} "
        "--result {input.result:q} --out-png {output.png:q} > {log:q} 2>&1"


rule fem_summary:
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        ltca=expand(f"{RESULTS}/fem/ltca_{{torque}}Nm.npz", torque=FEM_TORQUES),
        table=expand(f"{RESULTS}/fem/ltca_{{torque}}Nm.csv", torque=FEM_TORQUES),
        gauges=expand(f"{RESULTS}/fem/gauges_{{torque}}Nm.csv", torque=FEM_TORQUES),
        calibration=FEM_CALIBRATION,
        fa=f"{RESULTS}/fem/force_approach.csv",
        te=f"{RESULTS}/geometry/unloaded_te.csv",
        code=code("fem.cli:summary"),
    output:
        f"{RESULTS}/fem/summary.json",
    params:
        p=cfg_params("fem.cli:summary", "fem"),
        cal=lambda wc, input: optional("--calibration", input.calibration),
    priority: priority("fem_summary")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/fem/summary.log",
    shell:
        "{PY:q} -m fem summary --params {params.p:q} --pair {input.pair:q} --model {input.model:q} "
        "--ltca {input.ltca:q} --table {input.table:q} --gauges {input.gauges:q} {params.cal} "
        "--unloaded-te {input.te:q} --out {output:q} > {log:q} 2>&1"


rule fem_stiffness_reference:
    input:
        pair=FEM_PAIR,
        code=code("fem.cli:preview"),
    output:
        csv=f"{RESULTS}/fem/stiffness_reference.csv",
        json=f"{RESULTS}/fem/stiffness_reference.json",
    params:
        p=cfg_params("fem.cli:preview", "fem"),
    priority: priority("fem_stiffness_reference")
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/fem/stiffness_reference.log",
    shell:
        "{PY:q} -m fem preview --params {params.p:q} --pair {input.pair:q} "
        "--out-csv {output.csv:q} --out-json {output.json:q} > {log:q} 2>&1"


rule fem_figures:
    input:
        pair=FEM_PAIR,
        model=f"{RESULTS}/fem/compliance.npz",
        ltca=expand(f"{RESULTS}/fem/ltca_{{torque}}Nm.npz", torque=FEM_TORQUES),
        table=expand(f"{RESULTS}/fem/ltca_{{torque}}Nm.csv", torque=FEM_TORQUES),
        gauges=expand(f"{RESULTS}/fem/gauges_{{torque}}Nm.csv", torque=FEM_TORQUES),
        reference=f"{RESULTS}/fem/stiffness_reference.csv",
        code=code("fem.cli:figures"),
    output:
        [
            report(
                f"{RESULTS}/fem/figures/{name}.png",
                category="FE contact",
                caption=f"../report/captions/{name}.rst",
            )
            for name in FEM_FIGURES
        ],
    params:
        p=cfg_params("fem.cli:figures", "fem"),
        out_dir=f"{RESULTS}/fem/figures",
    priority: priority("fem_figures")
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    log:
        f"{RESULTS}/logs/fem/figures.log",
    shell:
        "{PY:q} -m fem figures --params {params.p:q} --pair {input.pair:q} --model {input.model:q} "
        "--ltca {input.ltca:q} --table {input.table:q} --gauges {input.gauges:q} "
        "--reference {input.reference:q} --out-dir {params.out_dir:q} > {log:q} 2>&1"

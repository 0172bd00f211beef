# Rules of manufactured gears (tooth deviations, run-out): the dynamics on the turn mesh
# tables of every realization, the K_V band, the order spectrum of the mesh force and the
# band figure (dynamics/turn.py; report/band.py, report/orders.py, report/tooth_gauges.py).
# Only planned when geometry.deviations is not none. Paths and helpers: rules/common.smk.


rule dynamics_turn_steady:
    # the steady runs of the first batch of realizations of a set at the endurance speed
    # and the quasi-static reference, one process (its start-up and the kernels' load paid
    # once; rules/common.smk, DEV_FIRST)
    input:
        tables=[f"{RESULTS}/fem/turn/{{devset}}/ltca_{DEV_TORQUE}Nm_r{k}.csv" for k in DEV_FIRST_KS],
        geometry=PAIR_JSON,
        rig=DYN_RIG,
        code=code("dynamics.cli:steady-turn"),
        warm=DYN_WARM,
    output:
        json=[f"{BAND_DIR}/{{devset}}/steady_{f}Hz_r{k}.json" for f in BAND_BASE_FREQS for k in DEV_FIRST_KS],
        h5=[f"{BAND_DIR}/{{devset}}/steady_{f}Hz_r{k}.h5" for f in BAND_BASE_FREQS for k in DEV_FIRST_KS],
    params:
        p=cfg_params("dynamics.cli:steady-turn", "dynamics", **dyn_preload([DYN_MODEL])),
        cases=lambda wc: " ".join(f"{wc.devset}_r{k}" for k in DEV_FIRST_KS),
        freqs=" ".join(BAND_BASE_FREQS),
    priority: priority("dynamics_turn_steady")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/dynamics/turn/{{devset}}/steady_first.log",
    shell:
        "{PY:q} -m dynamics steady-turn --params {params.p:q} --turn-table {input.tables:q}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --frequency-Hz {params.freqs}"
        " --case {params.cases} --out-json {output.json:q} --out-h5 {output.h5:q}"
        " --no-progress > {log:q} 2>&1"


if DEV_REST_KS:

    rule dynamics_turn_steady_rest:
        # the default set's further realizations at the same speeds, one process
        input:
            tables=[turn_table(DEV_SET, k) for k in DEV_REST_KS],
            geometry=PAIR_JSON,
            rig=DYN_RIG,
            code=code("dynamics.cli:steady-turn"),
            warm=DYN_WARM,
        output:
            json=[band_steady(DEV_SET, f, k) for f in BAND_BASE_FREQS for k in DEV_REST_KS],
            h5=[band_steady(DEV_SET, f, k, ".h5") for f in BAND_BASE_FREQS for k in DEV_REST_KS],
        params:
            p=cfg_params("dynamics.cli:steady-turn", "dynamics", **dyn_preload([DYN_MODEL])),
            cases=" ".join(f"{DEV_SET}_r{k}" for k in DEV_REST_KS),
            freqs=" ".join(BAND_BASE_FREQS),
        priority: priority("dynamics_turn_steady_rest")
        threads: 1
        resources:
            mem_mb=1000,
            runtime=60,
        log:
            f"{RESULTS}/logs/dynamics/turn/{DEV_SET}/steady_rest.log",
        shell:
            "{PY:q} -m dynamics steady-turn --params {params.p:q} --turn-table {input.tables:q}"
            " --geometry {input.geometry:q} --rig {input.rig:q} --frequency-Hz {params.freqs}"
            " --case {params.cases} --out-json {output.json:q} --out-h5 {output.h5:q}"
            " --no-progress > {log:q} 2>&1"


if BAND_EXTRA_FREQS:

    rule dynamics_turn_steady_more:
        # the default set's other steady speeds: one process per speed, every realization
        input:
            tables=[turn_table(DEV_SET, k) for k in range(1, DEV_REALIZATIONS + 1)],
            geometry=PAIR_JSON,
            rig=DYN_RIG,
            code=code("dynamics.cli:steady-turn"),
            warm=DYN_WARM,
        output:
            json=[band_steady(DEV_SET, "{dynfreq}", k) for k in range(1, DEV_REALIZATIONS + 1)],
            h5=[band_steady(DEV_SET, "{dynfreq}", k, ".h5") for k in range(1, DEV_REALIZATIONS + 1)],
        wildcard_constraints:
            dynfreq="|".join(re.escape(f) for f in BAND_EXTRA_FREQS),
        params:
            p=cfg_params("dynamics.cli:steady-turn", "dynamics", **dyn_preload([DYN_MODEL])),
            cases=" ".join(f"{DEV_SET}_r{k}" for k in range(1, DEV_REALIZATIONS + 1)),
        threads: 1
        resources:
            mem_mb=1000,
            runtime=60,
        log:
            f"{RESULTS}/logs/dynamics/turn/{DEV_SET}/steady_{{dynfreq}}Hz_all.log",
        shell:
            "{PY:q} -m dynamics steady-turn --params {params.p:q} --turn-table {input.tables:q}"
            " --geometry {input.geometry:q} --rig {input.rig:q} --frequency-Hz {wildcards.dynfreq}"
            " --case {params.cases} --out-json {output.json:q} --out-h5 {output.h5:q}"
            " --no-progress > {log:q} 2>&1"


rule dynamics_turn_survey:
    input:
        table=lambda wc: turn_table(wc.devset, wc.realization),
        geometry=PAIR_JSON,
        rig=DYN_RIG,
        code=code("dynamics.cli:survey"),
        warm=DYN_WARM,
    output:
        h5=temp(f"{BAND_DIR}/{{devset}}/survey_{{dyncase}}_r{{realization}}.h5"),
        kv=f"{BAND_DIR}/{{devset}}/kv_{{dyncase}}_r{{realization}}.csv",
    params:
        p=cfg_params(
            "dynamics.cli:survey",
            "dynamics",
            mesh_model=lambda wc: wc.dyncase,
            **dyn_preload([DYN_MODEL]),
        ),
    priority: priority("dynamics_turn_survey")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/dynamics/turn/{{devset}}/survey_{{dyncase}}_r{{realization}}.log",
    shell:
        "{PY:q} -m dynamics survey --params {params.p:q} --turn-table {input.table:q}"
        " --geometry {input.geometry:q} --rig {input.rig:q}"
        " --case {wildcards.devset}_r{wildcards.realization} --out-h5 {output.h5:q}"
        " --out-kv {output.kv:q} --no-progress > {log:q} 2>&1"


rule analysis_band:
    input:
        unpack(band_inputs),
        code=code("report.cli:band"),
    output:
        steady=f"{BAND_ANALYSIS}/{{devset}}/kv_band_steady.csv",
        realizations=f"{BAND_ANALYSIS}/{{devset}}/kv_realizations.csv",
        survey=f"{BAND_ANALYSIS}/{{devset}}/kv_band_survey.csv",
    params:
        p=cfg_params("report.cli:band", "dynamics"),
        surveys=lambda wc, input: optional("--surveys", input.surveys)
        if "surveys" in input.keys()
        else "",
        survey_nominal=lambda wc, input: optional("--survey-nominal", [input.survey_nominal])
        if "survey_nominal" in input.keys()
        else "",
    priority: priority("analysis_band")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/band_{{devset}}.log",
    shell:
        "{PY:q} -m report band --params {params.p:q} --devset {wildcards.devset}"
        " --steady {input.steady:q} --nominal {input.nominal:q} --tables {input.tables:q}"
        " --ltca {input.ltca:q} --fem-gauges {input.fem_gauges:q} --pair {input.pair:q}"
        " --quasi-static-Hz {BAND_QS} {params.surveys} {params.survey_nominal}"
        " --out-steady {output.steady:q} --out-realizations {output.realizations:q}"
        " --out-survey {output.survey:q} > {log:q} 2>&1"


rule analysis_orders:
    input:
        h5=lambda wc: [band_steady(wc.devset, wc.dynfreq, k, ".h5") for k in range(1, band_realizations(wc.devset) + 1)],
        modal=MODAL_CSV,
        pair=PAIR_JSON,
        code=code("report.cli:orders"),
    output:
        csv=f"{BAND_ANALYSIS}/{{devset}}/orders_{{dynfreq}}Hz.csv",
        png=f"{BAND_ANALYSIS}/{{devset}}/orders_{{dynfreq}}Hz.png",
    params:
        p=cfg_params("report.cli:orders", "dynamics"),
    priority: priority("analysis_orders")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/orders_{{devset}}_{{dynfreq}}Hz.log",
    shell:
        "{PY:q} -m report orders --params {params.p:q} --h5 {input.h5:q} --modal {input.modal:q}"
        " --pair {input.pair:q} --out-csv {output.csv:q} --out-png {output.png:q} > {log:q} 2>&1"


rule analysis_band_figure:
    input:
        bands=[f"{BAND_ANALYSIS}/{d}/kv_band_steady.csv" for d in BAND_DEVSETS],
        survey=f"{BAND_ANALYSIS}/{BAND_DEVSET}/kv_band_survey.csv",
        nominal=f"{DYN_DIR}/kv_{DYN_MODEL}.csv",
        published=PUBLISHED_FILE,
        code=code("report.cli:band-figure"),
    output:
        f"{BAND_ANALYSIS}/kv_band.png",
    params:
        bands=lambda wc, input: labelled(BAND_DEVSETS, input.bands),
    priority: priority("analysis_band_figure")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/band_figure.log",
    shell:
        "{PY:q} -m report band-figure --bands {params.bands} --survey {input.survey:q}"
        " --nominal {input.nominal:q} --published {input.published:q} --out {output:q}"
        " > {log:q} 2>&1"

# Rules of the analysis and report stage (report/, analysis.* and report.* config).
# Figures go to results/analysis/, the summary to results/summary.md; all figures are
# marked for `snakemake --report results/report.html` (category "Analysis").
#
# The report opens on its global description, report/landing.rst, which shows the
# landing page that rule report_summary writes from the same sections as summary.md
# (results/report/summary_landing.html: the answer, predicted vs measured, the K_V figure).
#
# Each Poincare map is its own job (wildcards), so maps run in parallel and only new values
# run when a list grows; the steady runs behind the maps and the sensitivity surveys are
# in rules/dynamics.smk. Paths, config values and helpers: rules/common.smk.




report: "../report/landing.rst"


# ------------------------------------------------------------------ K_V, contact loss, ISO


rule analysis_kv:
    input:
        code=code("report.cli:kv"),
        kv=expand(f"{DYN_DIR}/kv_{{case}}.csv", case=DYN_CASES),
        survey=expand(f"{DYN_DIR}/survey_{{case}}.h5", case=DYN_CASES),
        steady=[steady_h5(f) for f in DYN_STEADY_FREQS],
        pair=PAIR_JSON,
        rig=DYN_RIG,
        band=KV_BAND,
    output:
        fig=report(
            f"{ANALYSIS_DIR}/kv/kv_survey.png",
            category="Analysis",
            subcategory="Overload factor K_V",
            caption="../report/captions/analysis_kv.rst",
        ),
        steady=f"{ANALYSIS_DIR}/kv/kv_steady.csv",
        contact=f"{ANALYSIS_DIR}/kv/contact_loss.csv",
        iso=f"{ANALYSIS_DIR}/kv/iso6336.json",
    params:
        p=cfg_params("report.cli:kv", "analysis"),
        torque=cfg_value("report.cli:kv", "dynamics.torque_Nm"),
        kv=lambda wc, input: labelled(DYN_CASES, input.kv),
        survey=lambda wc, input: labelled(DYN_CASES, input.survey),
        band=lambda wc, input: ("--band " + labelled([BAND_DEVSET], input.band)) if input.band else "",
    priority: priority("analysis_kv")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/kv.log",
    shell:
        "{PY:q} -m report kv --params {params.p:q} --kv {params.kv} --survey {params.survey}"
        " --steady {input.steady:q} --pair {input.pair:q} --rig {input.rig:q}"
        " --torque-Nm {params.torque} {params.band} --out-fig {output.fig:q} --out-steady {output.steady:q}"
        " --out-contact {output.contact:q} --out-iso {output.iso:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ FRF and stabilization


rule analysis_frf:
    input:
        code=code("report.cli:frf"),
        survey=f"{DYN_DIR}/survey_{{case}}.h5",
        modal=MODAL_CSV,
    output:
        frf=report(
            f"{ANALYSIS_DIR}/frf/frf_{{case}}.png",
            category="Analysis",
            subcategory="FRF and stabilization",
            caption="../report/captions/analysis_frf.rst",
            labels={"figure": "FRF", "mesh model": "{case}"},
        ),
        stab=report(
            f"{ANALYSIS_DIR}/frf/stabilization_{{case}}.png",
            category="Analysis",
            subcategory="FRF and stabilization",
            caption="../report/captions/analysis_stabilization.rst",
            labels={"figure": "stabilization diagram", "mesh model": "{case}"},
        ),
        table=f"{ANALYSIS_DIR}/frf/frf_{{case}}.csv",
        modes=f"{ANALYSIS_DIR}/frf/modes_{{case}}.csv",
    wildcard_constraints:
        case="[a-z]+",
    params:
        p=cfg_params("report.cli:frf", "analysis"),
    priority: priority("analysis_frf")
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/frf_{{case}}.log",
    shell:
        "{PY:q} -m report frf --params {params.p:q} --survey {input.survey:q} --modal {input.modal:q}"
        " --case {wildcards.case} --fig-frf {output.frf:q} --fig-stab {output.stab:q}"
        " --out-frf {output.table:q} --out-modes {output.modes:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ waterfall


rule analysis_waterfall:
    input:
        code=code("report.cli:waterfall"),
        survey=f"{DYN_DIR}/survey_{{case}}.h5",
        modal=MODAL_CSV,
    output:
        fig=report(
            f"{ANALYSIS_DIR}/waterfall/waterfall_{{case}}.png",
            category="Analysis",
            subcategory="Waterfall",
            caption="../report/captions/analysis_waterfall.rst",
            labels={"mesh model": "{case}"},
        ),
    wildcard_constraints:
        case="[a-z]+",
    params:
        p=cfg_params("report.cli:waterfall", "analysis"),
    priority: priority("analysis_waterfall")
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/waterfall_{{case}}.log",
    shell:
        "{PY:q} -m report waterfall --params {params.p:q} --survey {input.survey:q}"
        " --modal {input.modal:q} --case {wildcards.case} --out-fig {output.fig:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ Poincare maps
# the report's case (analysis.poincare.mesh_model), then the other cases


rule analysis_poincare_map:
    input:
        code=code("report.cli:poincare"),
        h5=f"{POINCARE_DIR}/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.h5",
    output:
        fig=report(
            f"{POINCARE_DIR}/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.png",
            category="Analysis",
            subcategory="Poincare maps",
            caption="../report/captions/analysis_poincare.rst",
            labels={"mesh frequency, Hz": "{freq}", "damping ratio": "{zeta}", "initial TE, um": "{x0}"},
        ),
        csv=f"{POINCARE_DIR}/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.csv",
        json=f"{POINCARE_DIR}/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.json",
    wildcard_constraints:
        freq=r"peak|[0-9.]+",
        zeta=r"[0-9.eE+-]+",
        x0=r"[0-9.eE+-]+",
    params:
        p=cfg_params("report.cli:poincare", "analysis"),
    group:
        "poincare"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.log",
    shell:
        "{PY:q} -m report poincare --params {params.p:q} --steady {input.h5:q}"
        " --label 'initial TE {wildcards.x0} um' --out-fig {output.fig:q} --out-csv {output.csv:q}"
        " --out-json {output.json:q}"
        " > {log:q} 2>&1"


rule dynamics_poincare_case_map:
    input:
        code=code("report.cli:poincare"),
        h5=f"{POINCARE_DIR}/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.h5",
    output:
        fig=f"{POINCARE_DIR}/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.png",
        csv=f"{POINCARE_DIR}/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.csv",
        json=f"{POINCARE_DIR}/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.json",
    wildcard_constraints:
        pfreq=r"peak|[0-9.]+",
        pzeta=r"[0-9.eE+-]+",
        px0=r"[0-9.eE+-]+",
    params:
        p=cfg_params("report.cli:poincare", "analysis"),
    group:
        "poincare"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/poincare_{{dyncase}}_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.log",
    shell:
        "{PY:q} -m report poincare --params {params.p:q} --steady {input.h5:q}"
        " --label '{wildcards.dyncase}, initial TE {wildcards.px0} um' --out-fig {output.fig:q}"
        " --out-csv {output.csv:q} --out-json {output.json:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ sensitivity


rule analysis_sensitivity_figure:
    input:
        code=code("report.cli:sensitivity"),
        kv=sens_figure_kv,
    output:
        fig=report(
            f"{ANALYSIS_DIR}/sensitivity/{{param}}.png",
            category="Analysis",
            subcategory="Sensitivity",
            caption="../report/captions/analysis_sensitivity.rst",
            labels={"parameter": "{param}"},
        ),
        csv=f"{ANALYSIS_DIR}/sensitivity/{{param}}.csv",
    wildcard_constraints:
        param="|".join(SENS_PARAMS),
    params:
        kv=lambda wc, input: labelled(
            [num(v) for v in config["analysis"]["sensitivity"][wc.param]], input.kv
        ),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/sensitivity_{{param}}.log",
    shell:
        "{PY:q} -m report sensitivity --param {wildcards.param} --kv {params.kv}"
        " --out-fig {output.fig:q} --out-csv {output.csv:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ gauges


rule analysis_gauges:
    input:
        code=code("report.cli:gauges"),
        fem=f"{RESULTS}/fem/{gauges_file.name(GAUGES_TORQUE)}",
        summary=FEM_SUMMARY_JSON,
        steady=endurance_steady_h5,
        pair=PAIR_JSON,
        user=[p for p in GAUGES_MEASURED if p],
    output:
        fig=report(
            f"{ANALYSIS_DIR}/gauges/gauges.png",
            category="Analysis",
            subcategory="Strain gauges",
            caption="../report/captions/analysis_gauges.rst",
        ),
        json=f"{ANALYSIS_DIR}/gauges/gauges.json",
    params:
        p=cfg_params("report.cli:gauges", "analysis"),
        user=GAUGES_MEASURED_ARGS,
    priority: priority("analysis_gauges")
    threads: 1
    resources:
        mem_mb=gauges_mem_mb,
        runtime=gauges_runtime,
    log:
        f"{RESULTS}/logs/analysis/gauges.log",
    shell:
        "{PY:q} -m report gauges --params {params.p:q} --fem-gauges {input.fem:q}"
        " --fem-summary {input.summary:q} --steady {input.steady:q} --pair {input.pair:q}"
        " {params.user} --out-json {output.json:q} --out-fig {output.fig:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ summary


rule report_summary:
    input:
        code=code("report.cli:summary"),
        published=SUMMARY_PUBLISHED,
        modal=MODAL_CSV,
        fem=FEM_SUMMARY_JSON,
        gauges=f"{ANALYSIS_DIR}/gauges/gauges.json",
        steady=f"{ANALYSIS_DIR}/kv/kv_steady.csv",
        iso=f"{ANALYSIS_DIR}/kv/iso6336.json",
        campbell=f"{DYN_DIR}/campbell_crossings.csv",
        pair=PAIR_JSON,
        # the studies' sections in summary_studies.md only (the `studies` target)
        poincare=lambda wc: summary_studies(wc, [p.replace(".png", ".json") for p in POINCARE_MAPS]),
        sens=lambda wc: summary_studies(
            wc, [f"{ANALYSIS_DIR}/sensitivity/{p}.csv" for p in SENS_FIGURE_PARAMS]
        ),
        kv=expand(f"{DYN_DIR}/kv_{{case}}.csv", case=DYN_CASES),
        modes=expand(f"{ANALYSIS_DIR}/frf/modes_{{case}}.csv", case=DYN_CASES),
        periodic=f"{DYN_DIR}/kv_periodic_linear.csv",
        stiffness=f"{RESULTS}/fem/stiffness_reference.json",
        stiffness_fe=SUMMARY_FE_LTCA,
        comparison=lambda wc: f"{DYN_DIR}/{SUMMARY_COMPARISON[wc.summary]}.json",
        kv_fig=f"{ANALYSIS_DIR}/kv/kv_survey.png",
        gauges_fig=f"{ANALYSIS_DIR}/gauges/gauges.png",
        band=[f"{BAND_ANALYSIS}/{d}/kv_band_steady.csv" for d in BAND_DEVSETS],
        # read beside each band table (the measured value's rank among the realizations)
        band_realizations=[f"{BAND_ANALYSIS}/{d}/kv_realizations.csv" for d in BAND_DEVSETS],
        # the unknowns study's section once `snakemake unknowns` has written it
        unknowns=UNK_SUMMARY_DONE,
    output:
        md=f"{RESULTS}/{{summary}}.md",
        landing=f"{RESULTS}/report/{{summary}}_landing.html",
        caption=f"{RESULTS}/report/{{summary}}_kv_caption.rst",
    wildcard_constraints:
        summary="|".join(SUMMARY_COMPARISON),
    params:
        values=cfg_values("report.cli:summary"),
        kv=lambda wc, input: labelled(DYN_CASES, input.kv),
        modes=lambda wc, input: labelled(DYN_CASES, input.modes),
        sens=lambda wc, input: labelled(SENS_FIGURE_PARAMS, input.sens) if input.sens else "",
        fe_ltca=lambda wc, input: optional("--fe-ltca", input.stiffness_fe),
        band=lambda wc, input: (
            "--band " + labelled(BAND_DEVSETS, input.band) if BAND_DEVSETS else ""
        ),
        unknowns=lambda wc, input: optional("--unknowns", input.unknowns),
    priority: priority("report_summary")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/report/{{summary}}.log",
    shell:
        "{PY:q} -m report summary --published {input.published:q} --modal {input.modal:q}"
        " --fem-summary {input.fem:q} --gauges {input.gauges:q} --steady-kv {input.steady:q}"
        " --iso {input.iso:q} --campbell {input.campbell:q} --pair {input.pair:q}"
        " --poincare {input.poincare:q} --sensitivity {params.sens}"
        " --kv {params.kv} --frf-modes {params.modes} --periodic {input.periodic:q}"
        " --stiffness-reference {input.stiffness:q} {params.fe_ltca}"
        " --case-comparison {input.comparison:q} --values {params.values:q}"
        " --kv-figure {input.kv_fig:q} --gauges-figure {input.gauges_fig:q}"
        " --out-landing {output.landing:q} --out-caption {output.caption:q}"
        " {params.band} {params.unknowns} --out {output.md:q} > {log:q} 2>&1"

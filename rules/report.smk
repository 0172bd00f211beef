# Rules of the analysis and report stage (report/, analysis.* and report.* config).
# Figures go to results/analysis/, the summary to results/summary.md; all figures are
# marked for `snakemake --report results/report.html` (category "Analysis").
#
# Each Poincare map is its own pair of jobs (wildcards), so maps run in parallel and only
# new values run when a list grows; the sensitivity surveys are in rules/dynamics.smk.

_rp_DYN = f"{RESULTS}/dynamics"
_rp_OUT = f"{RESULTS}/analysis"
_rp_FEM_SUMMARY = f"{RESULTS}/fem/summary.json"
_rp_PAIR = f"{RESULTS}/geometry/pair.json"
_rp_MODAL = f"{_rp_DYN}/modal.csv"


def _rp_steady_h5(f):
    return f"{_rp_DYN}/{steady_file.name(float(f), suffix='.h5')}"


def _rp_endurance_steady(wc=None):
    """Steady run closest to the published endurance speed (6533 Hz) for the gauge prediction."""
    return _rp_steady_h5(min(map(float, _DYN_STEADY), key=lambda f: abs(f - 6533.3)))


# ------------------------------------------------------------------ K_V, contact loss, ISO


rule analysis_kv:
    input:
        code=code("report.cli:kv"),
        kv=expand(f"{_rp_DYN}/kv_{{case}}.csv", case=_DYN_CASES),
        survey=expand(f"{_rp_DYN}/survey_{{case}}.h5", case=_DYN_CASES),
        steady=[_rp_steady_h5(f) for f in _DYN_STEADY],
        pair=_rp_PAIR,
        rig=_DYN_RIG,
    output:
        fig=report(
            f"{_rp_OUT}/kv/kv_survey.png",
            category="Analysis",
            subcategory="Overload factor K_V",
            caption="../report/captions/analysis_kv.rst",
        ),
        steady=f"{_rp_OUT}/kv/kv_steady.csv",
        contact=f"{_rp_OUT}/kv/contact_loss.csv",
        iso=f"{_rp_OUT}/kv/iso6336.json",
    params:
        p=cfg_params("report.cli:kv", "analysis"),
        torque=cfg_value("report.cli:kv", "dynamics.torque_Nm"),
        kv=lambda wc, input: labelled(_DYN_CASES, input.kv),
        survey=lambda wc, input: labelled(_DYN_CASES, input.survey),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/kv.log",
    shell:
        "{PY:q} -m report kv --params {params.p:q} --kv {params.kv} --survey {params.survey}"
        " --steady {input.steady:q} --pair {input.pair:q} --rig {input.rig:q}"
        " --torque-Nm {params.torque} --out-fig {output.fig:q} --out-steady {output.steady:q}"
        " --out-contact {output.contact:q} --out-iso {output.iso:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ FRF and stabilization


rule analysis_frf:
    input:
        code=code("report.cli:frf"),
        survey=f"{_rp_DYN}/survey_{{case}}.h5",
        modal=_rp_MODAL,
    output:
        frf=report(
            f"{_rp_OUT}/frf/frf_{{case}}.png",
            category="Analysis",
            subcategory="FRF and stabilization",
            caption="../report/captions/analysis_frf.rst",
            labels={"figure": "FRF", "mesh model": "{case}"},
        ),
        stab=report(
            f"{_rp_OUT}/frf/stabilization_{{case}}.png",
            category="Analysis",
            subcategory="FRF and stabilization",
            caption="../report/captions/analysis_stabilization.rst",
            labels={"figure": "stabilization diagram", "mesh model": "{case}"},
        ),
        table=f"{_rp_OUT}/frf/frf_{{case}}.csv",
        modes=f"{_rp_OUT}/frf/modes_{{case}}.csv",
    wildcard_constraints:
        case="[a-z]+",
    params:
        p=cfg_params("report.cli:frf", "analysis"),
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
        survey=f"{_rp_DYN}/survey_{{case}}.h5",
        modal=_rp_MODAL,
    output:
        fig=report(
            f"{_rp_OUT}/waterfall/waterfall_{{case}}.png",
            category="Analysis",
            subcategory="Waterfall",
            caption="../report/captions/analysis_waterfall.rst",
            labels={"mesh model": "{case}"},
        ),
    wildcard_constraints:
        case="[a-z]+",
    params:
        p=cfg_params("report.cli:waterfall", "analysis"),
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
_rp_PC_RULES = ("analysis_poincare_run", "analysis_poincare_map", "report_summary")
_rp_PC_FREQS = (["peak"] if dag_key("analysis.poincare.include_peak", *_rp_PC_RULES) else []) + [
    num(f) for f in dag_key("analysis.poincare.mesh_frequencies_Hz", *_rp_PC_RULES)
]
_rp_PC_MAPS = [
    f"{_rp_OUT}/poincare/poincare_{f}Hz_zeta{num(z)}_x{num(x)}um.png"
    for f in _rp_PC_FREQS
    for z in dag_key("analysis.poincare.mesh_damping_ratios", *_rp_PC_RULES)
    for x in dag_key("analysis.poincare.initial_dte_um", *_rp_PC_RULES)
]


def _rp_poincare_kv(wc):
    # the automatic peak needs the linear survey's K_V table; fixed frequencies need nothing
    return [f"{_rp_DYN}/kv_linear.csv"] if wc.freq == "peak" else []


rule analysis_poincare_run:
    input:
        code=code("report.cli:poincare-run"),
        ltca=_DYN_LTCA,
        force_approach=[_DYN_FA] if _DYN_FA else [],
        pair=_DYN_PAIR,
        rig=_DYN_RIG,
        kv=_rp_poincare_kv,
    output:
        h5=f"{_rp_OUT}/poincare/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.h5",
        json=f"{_rp_OUT}/poincare/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.json",
    wildcard_constraints:
        freq=r"peak|[0-9.]+",
        zeta=r"[0-9.eE+-]+",
        x0=r"[0-9.eE+-]+",
    params:
        a=cfg_params("report.cli:poincare-run", "analysis"),
        d=cfg_params(
            "report.cli:poincare-run",
            "dynamics",
            **_dyn_preload([dag_key("analysis.poincare.mesh_model", "analysis_poincare_run")]),
        ),
        kv=lambda wc, input: optional("--kv", input.kv),
        fa=lambda wc, input: optional("--force-approach", input.force_approach),
    group:
        "poincare"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/analysis/poincare_run_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.log",
    shell:
        "{PY:q} -m report poincare-run --params {params.a:q} --dynamics-params {params.d:q}"
        " --frequency {wildcards.freq} {params.kv} --zeta {wildcards.zeta} --x0 {wildcards.x0}"
        " --geometry {input.pair:q} --rig {input.rig:q} --ltca {input.ltca:q}"
        " {params.fa} --out-h5 {output.h5:q}"
        " --out-json {output.json:q} > {log:q} 2>&1"


rule analysis_poincare_map:
    input:
        code=code("report.cli:poincare"),
        h5=f"{_rp_OUT}/poincare/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.h5",
    output:
        fig=report(
            f"{_rp_OUT}/poincare/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.png",
            category="Analysis",
            subcategory="Poincare maps",
            caption="../report/captions/analysis_poincare.rst",
            labels={"mesh frequency, Hz": "{freq}", "damping ratio": "{zeta}", "initial TE, um": "{x0}"},
        ),
        csv=f"{_rp_OUT}/poincare/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.csv",
        json=f"{_rp_OUT}/poincare/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.json",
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


# ------------------------------------------------------------------ sensitivity
_rp_SENS_RULES = ("analysis_sensitivity_survey", "analysis_sensitivity_figure", "report_summary")
_rp_SENS_ON = (
    [p for p in SENS_PARAMS if dag_key(f"analysis.sensitivity.{p}", *_rp_SENS_RULES)]
    if dag_key("analysis.sensitivity.enabled", *_rp_SENS_RULES)
    else []
)
# a value equal to the dynamics section's own is the baseline survey (rules/dynamics.smk)
_rp_SENS_BASE = {
    p: dag_key(f"dynamics.{p}", "analysis_sensitivity_survey", "analysis_sensitivity_figure")
    for p in SENS_PARAMS
}


def _rp_sens_kv(wc):
    base = _rp_SENS_BASE[wc.param]
    return [
        f"{_rp_DYN}/sensitivity/kv_baseline_0.csv"
        if base is not None and float(v) == float(base)
        else f"{_rp_DYN}/sensitivity/kv_{wc.param}_{num(v)}.csv"
        for v in config["analysis"]["sensitivity"][wc.param]
    ]


rule analysis_sensitivity_figure:
    input:
        code=code("report.cli:sensitivity"),
        kv=_rp_sens_kv,
    output:
        fig=report(
            f"{_rp_OUT}/sensitivity/{{param}}.png",
            category="Analysis",
            subcategory="Sensitivity",
            caption="../report/captions/analysis_sensitivity.rst",
            labels={"parameter": "{param}"},
        ),
        csv=f"{_rp_OUT}/sensitivity/{{param}}.csv",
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
# the FE gauge table at that torque (a torque fem.torques_Nm lacks runs the FE there)
_rp_G_TORQUE = dag_key(
    "analysis.gauges.torque_Nm", "analysis_gauges", "fem_sweep_chunk", "fem_gather", "fem_gauges"
)
_rp_G_USER = [
    dag_key(f"analysis.gauges.{k}", "analysis_gauges")
    for k in ("measured_speed_csv", "measured_reference_csv")
]


def _rp_gauges_mem_mb(wc, input):
    """The job peaks at ~2x the records' CSV size above its base (README): declared with 2x."""
    import os

    return 1000 + int(4.0 * sum(os.path.getsize(f) for f in input.user) / 1e6)


def _rp_gauges_runtime(wc, input):
    """~1 s per MB of records (3.4 min for 209 MB on a loaded node), declared with 5x (min)."""
    import os

    return 5 + int(5.0 * sum(os.path.getsize(f) for f in input.user) / 1e6 / 60.0)


rule analysis_gauges:
    input:
        code=code("report.cli:gauges"),
        fem=f"{RESULTS}/fem/{gauges_file.name(_rp_G_TORQUE)}",
        summary=_rp_FEM_SUMMARY,
        steady=_rp_endurance_steady,
        pair=_rp_PAIR,
        user=[p for p in _rp_G_USER if p],
    output:
        fig=report(
            f"{_rp_OUT}/gauges/gauges.png",
            category="Analysis",
            subcategory="Strain gauges",
            caption="../report/captions/analysis_gauges.rst",
        ),
        json=f"{_rp_OUT}/gauges/gauges.json",
    params:
        p=cfg_params("report.cli:gauges", "analysis"),
        user=(
            optional("--measured-speed", _rp_G_USER[:1])
            + " "
            + optional("--measured-reference", _rp_G_USER[1:])
            if all(_rp_G_USER)
            else ""
        ),
    threads: 1
    resources:
        mem_mb=_rp_gauges_mem_mb,
        runtime=_rp_gauges_runtime,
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
        published=dag_key("report.published_file", "report_summary"),
        modal=_rp_MODAL,
        fem=_rp_FEM_SUMMARY,
        gauges=f"{_rp_OUT}/gauges/gauges.json",
        steady=f"{_rp_OUT}/kv/kv_steady.csv",
        iso=f"{_rp_OUT}/kv/iso6336.json",
        campbell=f"{_rp_DYN}/campbell_crossings.csv",
        pair=_rp_PAIR,
        poincare=[p.replace(".png", ".json") for p in _rp_PC_MAPS],
        sens=[f"{_rp_OUT}/sensitivity/{p}.csv" for p in _rp_SENS_ON],
        kv=expand(f"{_rp_DYN}/kv_{{case}}.csv", case=_DYN_CASES),
        modes=expand(f"{_rp_OUT}/frf/modes_{{case}}.csv", case=_DYN_CASES),
        periodic=f"{_rp_DYN}/kv_periodic_linear.csv",
        stiffness=f"{RESULTS}/fem/stiffness_reference.json",
        stiffness_fe=[  # the FE table at the reference's (nominal) torque, if swept
            f"{RESULTS}/fem/ltca_{num(t)}Nm.csv"
            for t in dag_key("fem.torques_Nm", "report_summary")
            if float(t) == float(dag_key("fem.nominal_torque_Nm", "report_summary"))
        ][:1],
        comparison=f"{_rp_DYN}/case_comparison.json",
    output:
        md=f"{RESULTS}/summary.md",
    params:
        kv=lambda wc, input: labelled(_DYN_CASES, input.kv),
        modes=lambda wc, input: labelled(_DYN_CASES, input.modes),
        sens=lambda wc, input: labelled(_rp_SENS_ON, input.sens),
        fe_ltca=lambda wc, input: optional("--fe-ltca", input.stiffness_fe),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/report/summary.log",
    shell:
        "{PY:q} -m report summary --published {input.published:q} --modal {input.modal:q}"
        " --fem-summary {input.fem:q} --gauges {input.gauges:q} --steady-kv {input.steady:q}"
        " --iso {input.iso:q} --campbell {input.campbell:q} --pair {input.pair:q}"
        " --poincare {input.poincare:q} --sensitivity {params.sens}"
        " --kv {params.kv} --frf-modes {params.modes} --periodic {input.periodic:q}"
        " --stiffness-reference {input.stiffness:q} {params.fe_ltca}"
        " --case-comparison {input.comparison:q} --out {output.md:q} > {log:q} 2>&1"


REPORT_TARGETS = (
    [
        f"{_rp_OUT}/kv/kv_survey.png",
        f"{_rp_OUT}/gauges/gauges.png",
        f"{RESULTS}/summary.md",
    ]
    + expand(f"{_rp_OUT}/frf/stabilization_{{case}}.png", case=_DYN_CASES)
    + expand(f"{_rp_OUT}/waterfall/waterfall_{{case}}.png", case=_DYN_CASES)
    + _rp_PC_MAPS
    + [f"{_rp_OUT}/sensitivity/{p}.png" for p in _rp_SENS_ON]
)
ALL_TARGETS.extend(REPORT_TARGETS)

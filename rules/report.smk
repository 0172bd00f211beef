# Rules of the analysis and report stage (owned by the report helper: report/, analysis.* and
# report.* config). Figures go to results/analysis/, the summary to results/summary.md; all
# figures are marked for `snakemake --report results/report.html` (category "Analysis").
#
# Jobs that need new time integrations (Poincare maps, sensitivity surveys) call the
# integrator's CLI (`python -m dynamics steady|survey`) with the dynamics section overridden;
# each map and each sensitivity value is its own job (wildcards), so they run in parallel and
# only new values run when a list grows.

_rp_AN = config["analysis"]
_rp_REP = config["report"]
_rp_DYN = f"{RESULTS}/dynamics"
_rp_OUT = f"{RESULTS}/analysis"
_rp_CASES = list(config["dynamics"].get("cases", ["linear", "nonlinear"]))
_rp_SENS_PARAMS = ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")


def _rp_sub(*keys):
    """Only the analysis keys a rule uses, as JSON (other keys' changes must not rerun it)."""
    return as_json({k: _rp_AN[k] for k in keys})


def _rp_num(x):
    """Wildcard label of a number: 0.05 -> '0.05', 150.0 -> '150', 6533.3 -> '6533.3'."""
    return f"{float(x):g}"


# ------------------------------------------------------------------ upstream file contracts
# The dynamics stage's steady-state runs (results/dynamics/steady_{f}Hz.h5) at its configured
# speeds; until its schema exists, the endurance speed of the paper.
def _rp_steady_frequencies():
    steady = config["dynamics"].get("steady", {})
    return [float(f) for f in steady.get("mesh_frequencies_Hz", [6533])]


def _rp_steady_h5(f):
    return f"{_rp_DYN}/steady_{_rp_num(f)}Hz.h5"


def _rp_endurance_steady(wc=None):
    """Steady run closest to the published endurance speed (6533 Hz) for the gauge prediction."""
    fs = _rp_steady_frequencies()
    return _rp_steady_h5(min(fs, key=lambda f: abs(f - 6533.3)))


_rp_FEM_GAUGES = f"{RESULTS}/fem/gauges_{_rp_num(_rp_AN['gauges']['torque_Nm'])}Nm.csv"
_rp_FEM_SUMMARY = f"{RESULTS}/fem/summary.json"
_rp_PAIR = f"{RESULTS}/geometry/pair.json"
_rp_MODAL = f"{_rp_DYN}/modal.csv"


def _rp_dynamics_run_inputs(wc=None):
    """Inputs of a `python -m dynamics survey|steady` run: the same as the dynamics rules use."""
    return {
        "rig": config["dynamics"]["rig_file"],
        "ltca": (config["dynamics"].get("mesh_tables") or {}).get("ltca")
        or f"{RESULTS}/fem/ltca_{_rp_num(config['dynamics']['torque_Nm'])}Nm.csv",
        "force_approach": f"{RESULTS}/fem/force_approach.csv",
        "pair": _rp_PAIR,
    }


# the integrator's inputs, as in rules/dynamics.smk
_rp_RUN_ARGS = (
    "--geometry {input.pair:q} --rig {input.rig:q} --ltca {input.ltca:q}"
    " --force-approach {input.force_approach:q} --no-progress"
)


def _rp_dyn_params(overrides, survey=None):
    """The dynamics section with some keys overridden, as JSON for --params."""
    import copy

    d = copy.deepcopy(config["dynamics"])
    d.update(overrides)
    if survey:
        d.setdefault("survey", {})
        d["survey"] = dict(d["survey"], **survey)
    return as_json(d)


# ------------------------------------------------------------------ K_V, contact loss, ISO


rule analysis_kv:
    input:
        src=src("report"),
        kv=expand(f"{_rp_DYN}/kv_{{case}}.csv", case=_rp_CASES),
        survey=expand(f"{_rp_DYN}/survey_{{case}}.h5", case=_rp_CASES),
        steady=[_rp_steady_h5(f) for f in _rp_steady_frequencies()],
        pair=_rp_PAIR,
        rig=config["dynamics"]["rig_file"],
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
        p=lambda wc: _rp_sub(
            "kv_window_periods", "steady_skip_fraction", "contact_loss_merge_Hz", "iso6336", "gauges"
        ),
        torque=config["dynamics"]["torque_Nm"],
        kv=lambda wc, input: " ".join(f"{c}={k}" for c, k in zip(_rp_CASES, input.kv)),
        survey=lambda wc, input: " ".join(f"{c}={k}" for c, k in zip(_rp_CASES, input.survey)),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/kv.log",
    shell:
        "{PY} -m report kv --params {params.p:q} --kv {params.kv} --survey {params.survey}"
        " --steady {input.steady} --pair {input.pair:q} --rig {input.rig:q}"
        " --torque-Nm {params.torque} --out-fig {output.fig:q} --out-steady {output.steady:q}"
        " --out-contact {output.contact:q} --out-iso {output.iso:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ FRF and stabilization


rule analysis_frf:
    input:
        src=src("report"),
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
        p=lambda wc: _rp_sub("frf"),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/frf_{{case}}.log",
    shell:
        "{PY} -m report frf --params {params.p:q} --survey {input.survey:q} --modal {input.modal:q}"
        " --case {wildcards.case} --fig-frf {output.frf:q} --fig-stab {output.stab:q}"
        " --out-frf {output.table:q} --out-modes {output.modes:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ waterfall


rule analysis_waterfall:
    input:
        src=src("report"),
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
        p=lambda wc: _rp_sub("waterfall"),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
    log:
        f"{RESULTS}/logs/analysis/waterfall_{{case}}.log",
    shell:
        "{PY} -m report waterfall --params {params.p:q} --survey {input.survey:q}"
        " --modal {input.modal:q} --case {wildcards.case} --out-fig {output.fig:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ Poincare maps
_rp_PC = _rp_AN["poincare"]
_rp_PC_FREQS = (["peak"] if _rp_PC["include_peak"] else []) + [_rp_num(f) for f in _rp_PC["mesh_frequencies_Hz"]]
_rp_PC_MAPS = [
    f"{_rp_OUT}/poincare/poincare_{f}Hz_zeta{_rp_num(z)}_x{_rp_num(x)}um.png"
    for f in _rp_PC_FREQS
    for z in _rp_PC["mesh_damping_ratios"]
    for x in _rp_PC["initial_dte_um"]
]


def _rp_poincare_kv(wc):
    # the automatic peak needs the linear survey's K_V table; fixed frequencies need nothing
    return [f"{_rp_DYN}/kv_linear.csv"] if wc.freq == "peak" else []


rule analysis_poincare_run:
    input:
        unpack(_rp_dynamics_run_inputs),
        src=src("dynamics"),
        kv=_rp_poincare_kv,
    output:
        h5=f"{_rp_OUT}/poincare/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.h5",
        json=f"{_rp_OUT}/poincare/steady_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.json",
    wildcard_constraints:
        freq=r"peak|[0-9.]+",
        zeta=r"[0-9.eE+-]+",
        x0=r"[0-9.eE+-]+",
    params:
        a=lambda wc: _rp_sub("poincare"),
        # the damping and mesh model are set per map: the base values must not trigger reruns
        d=lambda wc: as_json(
            dict(
                config["dynamics"],
                mesh_damping_ratio=float(wc.zeta),
                mesh_model=_rp_PC["mesh_model"],
            )
        ),
        kv=lambda wc, input: f"--kv {input.kv[0]}" if input.kv else "",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/analysis/poincare_run_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.log",
    shell:
        "{PY} -m report poincare-run --params {params.a:q} --dynamics-params {params.d:q}"
        " --frequency {wildcards.freq} {params.kv} --zeta {wildcards.zeta} --x0 {wildcards.x0}"
        " --geometry {input.pair:q} --rig {input.rig:q} --ltca {input.ltca:q}"
        " --force-approach {input.force_approach:q} --out-h5 {output.h5:q}"
        " --out-json {output.json:q} > {log:q} 2>&1"


rule analysis_poincare_map:
    input:
        src=src("report"),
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
        p=lambda wc: _rp_sub("poincare"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/poincare_{{freq}}Hz_zeta{{zeta}}_x{{x0}}um.log",
    shell:
        "{PY} -m report poincare --params {params.p:q} --steady {input.h5:q}"
        " --label 'initial TE {wildcards.x0} um' --out-fig {output.fig:q} --out-csv {output.csv:q}"
        " --out-json {output.json:q}"
        " > {log:q} 2>&1"


# ------------------------------------------------------------------ sensitivity
_rp_SENS = _rp_AN["sensitivity"]
_rp_SENS_ON = [p for p in _rp_SENS_PARAMS if _rp_SENS[p]] if _rp_SENS["enabled"] else []


rule analysis_sensitivity_survey:
    input:
        unpack(_rp_dynamics_run_inputs),
        src=src("dynamics"),
    output:
        h5=temp(f"{_rp_DYN}/sensitivity/survey_{{param}}_{{value}}.h5"),
        kv=f"{_rp_DYN}/sensitivity/kv_{{param}}_{{value}}.csv",
    wildcard_constraints:
        param="|".join(_rp_SENS_PARAMS + ("baseline",)),
        value=r"[0-9.eE+-]+",
    params:
        p=lambda wc: _rp_dyn_params(
            dict(
                {} if wc.param == "baseline" else {wc.param: float(wc.value)},
                mesh_model=_rp_SENS["mesh_model"],
            ),
            survey={"ramp_duration_s": _rp_SENS["ramp_duration_s"]},
        ),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    log:
        f"{RESULTS}/logs/analysis/sensitivity_{{param}}_{{value}}.log",
    shell:
        "{PY} -m dynamics survey --params {params.p:q} " + _rp_RUN_ARGS +
        " --case {wildcards.param}_{wildcards.value} --out-h5 {output.h5:q}"
        " --out-kv {output.kv:q} > {log:q} 2>&1"


def _rp_sens_kv(wc):
    # A value equal to the dynamics section's own (e.g. damping 0.05, scale 1, 150 N m) is the
    # same survey for every parameter: it runs once, as kv_baseline_0.csv.
    base = config["dynamics"].get(wc.param)
    return [
        f"{_rp_DYN}/sensitivity/kv_baseline_0.csv"
        if base is not None and float(v) == float(base)
        else f"{_rp_DYN}/sensitivity/kv_{wc.param}_{_rp_num(v)}.csv"
        for v in _rp_SENS[wc.param]
    ]


rule analysis_sensitivity_figure:
    input:
        src=src("report"),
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
        param="|".join(_rp_SENS_PARAMS),
    params:
        kv=lambda wc, input: " ".join(
            f"{_rp_num(v)}={k}" for v, k in zip(_rp_SENS[wc.param], input.kv)
        ),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/sensitivity_{{param}}.log",
    shell:
        "{PY} -m report sensitivity --param {wildcards.param} --kv {params.kv}"
        " --out-fig {output.fig:q} --out-csv {output.csv:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ gauges
_rp_G = _rp_AN["gauges"]
import shlex

# [speed, reference] or []: config validation refused half a pair and a missing file
_rp_G_USER = [p for p in (_rp_G["measured_speed_csv"], _rp_G["measured_reference_csv"]) if p]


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
        src=src("report"),
        fem=_rp_FEM_GAUGES,
        summary=_rp_FEM_SUMMARY,
        steady=_rp_endurance_steady,
        pair=_rp_PAIR,
        user=_rp_G_USER,
    output:
        fig=report(
            f"{_rp_OUT}/gauges/gauges.png",
            category="Analysis",
            subcategory="Strain gauges",
            caption="../report/captions/analysis_gauges.rst",
        ),
        json=f"{_rp_OUT}/gauges/gauges.json",
    params:
        p=lambda wc: _rp_sub("gauges"),
        user=lambda wc, input: (
            f"--measured-speed {shlex.quote(input.user[0])} "
            f"--measured-reference {shlex.quote(input.user[1])}"
            if len(input.user) == 2
            else ""
        ),
    threads: 1
    resources:
        mem_mb=_rp_gauges_mem_mb,
        runtime=_rp_gauges_runtime,
    log:
        f"{RESULTS}/logs/analysis/gauges.log",
    shell:
        "{PY} -m report gauges --params {params.p:q} --fem-gauges {input.fem:q}"
        " --fem-summary {input.summary:q} --steady {input.steady:q} --pair {input.pair:q}"
        " {params.user} --out-json {output.json:q} --out-fig {output.fig:q} > {log:q} 2>&1"


# ------------------------------------------------------------------ summary


rule report_summary:
    input:
        src=src("report"),
        published=_rp_REP["published_file"],
        modal=_rp_MODAL,
        fem=_rp_FEM_SUMMARY,
        gauges=f"{_rp_OUT}/gauges/gauges.json",
        steady=f"{_rp_OUT}/kv/kv_steady.csv",
        iso=f"{_rp_OUT}/kv/iso6336.json",
        campbell=f"{_rp_DYN}/campbell_crossings.csv",
        pair=_rp_PAIR,
        poincare=[p.replace(".png", ".json") for p in _rp_PC_MAPS],
        sens=[f"{_rp_OUT}/sensitivity/{p}.csv" for p in _rp_SENS_ON],
        kv=expand(f"{_rp_DYN}/kv_{{case}}.csv", case=_rp_CASES),
        modes=expand(f"{_rp_OUT}/frf/modes_{{case}}.csv", case=_rp_CASES),
        periodic=f"{_rp_DYN}/kv_periodic_linear.csv",
        stiffness=f"{RESULTS}/fem/stiffness_reference.json",
        stiffness_fe=[  # the FE table at the reference's (nominal) torque, if swept
            f"{RESULTS}/fem/ltca_{_rp_num(t)}Nm.csv"
            for t in config["fem"]["torques_Nm"]
            if float(t) == float(config["fem"]["nominal_torque_Nm"])
        ][:1],
        comparison=f"{_rp_DYN}/case_comparison.json",
    output:
        md=f"{RESULTS}/summary.md",
    params:
        kv=lambda wc, input: " ".join(f"{c}={k}" for c, k in zip(_rp_CASES, input.kv)),
        modes=lambda wc, input: " ".join(f"{c}={k}" for c, k in zip(_rp_CASES, input.modes)),
        poincare=lambda wc, input: " ".join(input.poincare),
        sens=lambda wc, input: " ".join(f"{p}={k}" for p, k in zip(_rp_SENS_ON, input.sens)),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/report/summary.log",
    shell:
        "{PY} -m report summary --published {input.published:q} --modal {input.modal:q}"
        " --fem-summary {input.fem:q} --gauges {input.gauges:q} --steady-kv {input.steady:q}"
        " --iso {input.iso:q} --campbell {input.campbell:q} --pair {input.pair:q}"
        " --poincare {params.poincare} --sensitivity {params.sens}"
        " --kv {params.kv} --frf-modes {params.modes} --periodic {input.periodic:q}"
        " --stiffness-reference {input.stiffness:q} --fe-ltca {input.stiffness_fe}"
        " --case-comparison {input.comparison:q} --out {output.md:q} > {log:q} 2>&1"


REPORT_TARGETS = (
    [
        f"{_rp_OUT}/kv/kv_survey.png",
        f"{_rp_OUT}/gauges/gauges.png",
        f"{RESULTS}/summary.md",
    ]
    + expand(f"{_rp_OUT}/frf/stabilization_{{case}}.png", case=_rp_CASES)
    + expand(f"{_rp_OUT}/waterfall/waterfall_{{case}}.png", case=_rp_CASES)
    + _rp_PC_MAPS
    + [f"{_rp_OUT}/sensitivity/{p}.png" for p in _rp_SENS_ON]
)
ALL_TARGETS.extend(REPORT_TARGETS)

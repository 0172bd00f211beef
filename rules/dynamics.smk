# Rules of the dynamics stage's time integration (dynamics/integrator.py, equations.py,
# meshtable.py, runs.py): one job per survey case (dynamics.cases, each a mesh model),
# one per steady mesh frequency, and the sensitivity surveys of the analysis (one job per
# parameter value). Append final outputs to ALL_TARGETS.

# the linear law's FE table is at dynamics.torque_Nm: a new torque runs the FE there
_DYN_TORQUE = dag_key(
    "dynamics.torque_Nm",
    "fem_sweep_chunk",
    "fem_gather",
    "dynamics_survey",
    "dynamics_steady",
    "dynamics_periodic",
    "analysis_sensitivity_survey",
    "analysis_poincare_run",
)
_DYN_LTCA = f"{RESULTS}/fem/ltca_{num(_DYN_TORQUE)}Nm.csv"
_DYN_FA = f"{RESULTS}/fem/force_approach.csv"
_DYN_PAIR = f"{RESULTS}/geometry/pair.json"
_DYN_RIG = dag_key(
    "dynamics.rig_file",
    "dynamics_survey",
    "dynamics_steady",
    "dynamics_periodic",
    "dynamics_modal",
    "dynamics_modal_frf",
    "analysis_sensitivity_survey",
    "analysis_poincare_run",
    "analysis_kv",
)
_DYN_CASES = dag_key(
    "dynamics.cases",
    "dynamics_survey",
    "dynamics_kv_figure",
    "analysis_kv",
    "analysis_frf",
    "analysis_waterfall",
    "report_summary",
)
# (analysis_gauges reads the steady run nearest the endurance speed: only a new nearest
# speed reruns it, so it is not listed)
_DYN_STEADY = [
    num(f)
    for f in dag_key(
        "dynamics.steady.mesh_frequencies_Hz",
        "dynamics_steady",
        "dynamics_kv_figure",
        "analysis_kv",
    )
]


wildcard_constraints:
    dyncase=r"linear|nonlinear",
    dynfreq=r"[0-9]+(\.[0-9]+)?",


def _dyn_tables(mesh_model):
    """FE tables a mesh model needs (linear: the LTCA table at torque_Nm; nonlinear: F(xi, a))."""
    return {"ltca": _DYN_LTCA} if mesh_model == "linear" else {"fa": _DYN_FA}


def _dyn_table_args(input):
    args = []
    if "ltca" in input.keys():
        args.append(optional("--ltca", [input.ltca]))
    if "fa" in input.keys():
        args.append(optional("--force-approach", [input.fa]))
    return " ".join(args)


rule dynamics_survey:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.runs:survey"),
    output:
        h5=f"{RESULTS}/dynamics/survey_{{dyncase}}.h5",
        kv=f"{RESULTS}/dynamics/kv_{{dyncase}}.csv",
    params:
        p=cfg_params("dynamics.runs:survey", "dynamics", mesh_model=lambda wc: wc.dyncase),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/dynamics/survey_{{dyncase}}.log",
    shell:
        "{PY:q} -m dynamics survey --params {params.p:q} {params.tables}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --case {wildcards.dyncase}"
        " --out-h5 {output.h5:q} --out-kv {output.kv:q} > {log:q} 2>&1"


_DYN_STEADY_MODEL = dag_key("dynamics.mesh_model", "dynamics_steady")


rule dynamics_steady:
    input:
        unpack(lambda wc: _dyn_tables(_DYN_STEADY_MODEL)),
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.runs:steady"),
    output:
        json=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.json",
        h5=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.h5",
    params:
        p=cfg_params("dynamics.runs:steady", "dynamics"),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/dynamics/steady_{{dynfreq}}Hz.log",
    shell:
        "{PY:q} -m dynamics steady --params {params.p:q} {params.tables}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --frequency-Hz {wildcards.dynfreq}"
        " --out-json {output.json:q} --out-h5 {output.h5:q} > {log:q} 2>&1"


rule dynamics_periodic:
    input:
        ltca=_DYN_LTCA,
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.runs:periodic"),
    output:
        f"{RESULTS}/dynamics/kv_periodic_linear.csv",
    params:
        p=cfg_params("dynamics.runs:periodic", "dynamics"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/dynamics/periodic.log",
    shell:
        "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"
        " {PY:q} -m dynamics periodic --params {params.p:q} --ltca {input.ltca:q}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --out-csv {output:q} --no-progress"
        " > {log:q} 2>&1"


rule dynamics_kv_figure:
    input:
        kv=expand(f"{RESULTS}/dynamics/kv_{{c}}.csv", c=_DYN_CASES),
        periodic=f"{RESULTS}/dynamics/kv_periodic_linear.csv",
        steady=expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY),
        published="data/published_results.yaml",
        code=code("dynamics.runs:kv-figure"),
    output:
        report(
            f"{RESULTS}/dynamics/kv_survey.png",
            category="Rig dynamics",
            caption="../report/captions/dynamics_kv.rst",
        ),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/kv_figure.log",
    shell:
        "{PY:q} -m dynamics kv-figure --kv {input.kv:q} --steady {input.steady:q}"
        " --periodic {input.periodic:q} --published {input.published:q} --out {output:q}"
        " > {log:q} 2>&1"


# ------------------------------------------------------------------ sensitivity surveys
# One survey per value of each analysis.sensitivity parameter: the dynamics section with
# that parameter set, the sensitivity's mesh model and ramp. A value equal to the dynamics
# section's own is the same survey for every parameter: it runs once, as baseline_0.
SENS_PARAMS = ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")


def _sens_value(wc, data):
    if wc.param != "baseline":
        data[wc.param] = float(wc.value)


rule analysis_sensitivity_survey:
    input:
        ltca=_DYN_LTCA,
        force_approach=_DYN_FA,
        pair=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.runs:survey"),
    output:
        h5=temp(f"{RESULTS}/dynamics/sensitivity/survey_{{param}}_{{value}}.h5"),
        kv=f"{RESULTS}/dynamics/sensitivity/kv_{{param}}_{{value}}.csv",
    wildcard_constraints:
        param="|".join(SENS_PARAMS + ("baseline",)),
        value=r"[0-9.eE+-]+",
    params:
        p=cfg_params(
            "dynamics.runs:survey",
            "dynamics",
            adjust=_sens_value,
            mesh_model=cfg_key("analysis.sensitivity.mesh_model"),
            survey__ramp_duration_s=cfg_key("analysis.sensitivity.ramp_duration_s"),
        ),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    log:
        f"{RESULTS}/logs/analysis/sensitivity_{{param}}_{{value}}.log",
    shell:
        "{PY:q} -m dynamics survey --params {params.p:q} --geometry {input.pair:q}"
        " --rig {input.rig:q} --ltca {input.ltca:q} --force-approach {input.force_approach:q}"
        " --no-progress --case {wildcards.param}_{wildcards.value} --out-h5 {output.h5:q}"
        " --out-kv {output.kv:q} > {log:q} 2>&1"


ALL_TARGETS.extend(
    expand(f"{RESULTS}/dynamics/survey_{{c}}.h5", c=_DYN_CASES)
    + expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY)
    + [f"{RESULTS}/dynamics/kv_survey.png", f"{RESULTS}/dynamics/kv_periodic_linear.csv"]
)

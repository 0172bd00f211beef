# Rules of the dynamics stage's time integration (dynamics/setup.py, runs.py, compare.py,
# through dynamics/cli.py): one job per survey case (dynamics.cases, each a mesh
# model), one per steady mesh frequency and case, the harmonic-balance curves, the
# sensitivity surveys of the analysis (one job per parameter value and case), and the
# comparison of the cases (published model vs this model) for the summary. Append final
# outputs to ALL_TARGETS.

SENS_PARAMS = ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")
_DYN_LINEAR_LAWS = ("linear", "paper")  # the laws on the LTCA table (nonlinear: F(xi, a))
_DYN = config["dynamics"]
_DYN_SENS = config["analysis"]["sensitivity"]
_DYN_PC = config["analysis"]["poincare"]


def _dyn_laws_rules(linear):
    """The rules with a job on a linear-law table (``linear``) or on the force-approach law.

    Computed from the current cases: a config key that changes one of these tables' paths
    reruns exactly them (rules without such a job are not listed).
    """
    uses = (lambda m: m in _DYN_LINEAR_LAWS) if linear else (lambda m: m not in _DYN_LINEAR_LAWS)
    cases, model = _DYN["cases"], _DYN["mesh_model"]
    sens = [c for c in _DYN_SENS["cases"] if c != _DYN_SENS["mesh_model"]]
    rules = ["analysis_sensitivity_survey", "analysis_poincare_run"]  # both tables
    rules += ["dynamics_periodic"] if linear else []
    rules += ["dynamics_survey"] if any(map(uses, cases)) else []
    rules += ["dynamics_steady"] if uses(model) else []
    rules += ["dynamics_steady_case"] if any(map(uses, cases)) else []
    # the non-own sensitivity cases take the force-approach law too (preload sensitivity)
    rules += ["dynamics_sensitivity_case"] if (not linear and sens) or any(map(uses, sens)) else []
    pc = [c for c in cases if c != _DYN_PC["mesh_model"]]
    rules += ["dynamics_poincare_case_run"] if any(map(uses, pc)) else []
    return rules


def _dyn_preload(cases, case_of=None, adjust=None):
    """``cfg_params`` arguments passing each job only its own preload.

    The paper law runs under dynamics.paper_preload, the other laws under dynamics.preload
    (dynamics/setup.py, case_preload). The command reads both keys; each job gets its own
    law's value in both (the other is unused there), so a new paper preload reruns the paper
    jobs only. ``cases``: the mesh models of the rule's jobs; ``case_of(wc)``: a job's.
    """
    cases = set(cases)
    if "paper" not in cases:
        return {"adjust": adjust, "paper_preload": cfg_key("dynamics.preload")}
    if cases == {"paper"}:
        return {"adjust": adjust, "preload": cfg_key("dynamics.paper_preload")}

    def one(wc, data):
        if adjust is not None:
            adjust(wc, data)
        if case_of(wc) == "paper":
            data["preload"] = data["paper_preload"]
        else:
            data["paper_preload"] = data["preload"]

    return {"adjust": one}


_DYN_LTCA_RULES = _dyn_laws_rules(True)
_DYN_FA_RULES = _dyn_laws_rules(False)
# dynamics.mesh_tables: tables from outside replace the FE stage's (which then does not run
# for the dynamics); force_approach null with an outside ltca table = no force-approach law.
_DYN_MT_FA = dag_key("dynamics.mesh_tables.force_approach", *_DYN_FA_RULES)
_DYN_MT_LTCA = dag_key(
    "dynamics.mesh_tables.ltca", *_DYN_LTCA_RULES, *(_DYN_FA_RULES if not _DYN_MT_FA else [])
)
if _DYN_MT_LTCA:
    _DYN_LTCA = _DYN_MT_LTCA
else:
    # the linear laws' FE table is at dynamics.torque_Nm: a new torque runs the FE there
    _DYN_TORQUE = dag_key("dynamics.torque_Nm", "fem_sweep_chunk", "fem_gather", *_DYN_LTCA_RULES)
    _DYN_LTCA = f"{RESULTS}/fem/{ltca_file.name(_DYN_TORQUE)}"
_DYN_FA = _DYN_MT_FA if _DYN_MT_LTCA else (_DYN_MT_FA or f"{RESULTS}/fem/force_approach.csv")
_DYN_PAIR = f"{RESULTS}/geometry/pair.json"
_DYN_RIG = dag_key(
    "dynamics.rig_file",
    "dynamics_survey",
    "dynamics_steady",
    "dynamics_steady_case",
    "dynamics_periodic",
    "dynamics_modal",
    "dynamics_modal_frf",
    "analysis_sensitivity_survey",
    "dynamics_sensitivity_case",
    "analysis_poincare_run",
    "dynamics_poincare_case_run",
    "analysis_kv",
)
_DYN_CASES = dag_key(
    "dynamics.cases",
    "dynamics_survey",
    "dynamics_steady_case",
    "dynamics_kv_figure",
    "dynamics_case_comparison",
    "dynamics_poincare_case_run",
    "dynamics_poincare_case_map",
    "analysis_kv",
    "analysis_frf",
    "analysis_waterfall",
    "report_summary",
)
# a case other than dynamics.mesh_model runs at every steady speed (steady_{case}_{f}Hz.json)
_DYN_MODEL = dag_key(
    "dynamics.mesh_model", "dynamics_steady", "dynamics_steady_case", "dynamics_case_comparison"
)
# (analysis_gauges and the case comparison read the steady run nearest the endurance speed:
# only a new nearest speed reruns them, so they are not listed)
_DYN_STEADY = [
    num(f)
    for f in dag_key(
        "dynamics.steady.mesh_frequencies_Hz",
        "dynamics_steady",
        "dynamics_kv_figure",
        "analysis_kv",
        *(["dynamics_steady_case"] if any(c != _DYN_MODEL for c in _DYN_CASES) else []),
    )
]
# the laws linear in the compression have a harmonic-balance curve (linear always: the
# report's; paper when it is a case)
_DYN_PERIODIC = ["linear"] + [c for c in _DYN_CASES if c == "paper"]
_DYN_QS = num(
    dag_key("dynamics.quasi_static_Hz", "dynamics_steady_case", "dynamics_case_comparison")
)
_DYN_ENDURANCE = min(_DYN_STEADY, key=lambda f: abs(float(f) - 6533.3))


wildcard_constraints:
    dyncase=r"linear|nonlinear|paper",
    dynfreq=r"[0-9]+(\.[0-9]+)?",


def _dyn_tables(mesh_model):
    """Tables a mesh model needs (linear, paper: the LTCA table at torque_Nm; nonlinear: F(xi, a))."""
    return {"ltca": _DYN_LTCA} if mesh_model in _DYN_LINEAR_LAWS else {"fa": _DYN_FA}


def _dyn_steady_json(case, f):
    """A case's steady run at ``f``: the mesh_model's is steady_{f}Hz.json (the report's)."""
    return f"{RESULTS}/dynamics/{steady_file.name(f, None if case == _DYN_MODEL else case)}"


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
        code=code("dynamics.cli:survey"),
    output:
        h5=f"{RESULTS}/dynamics/survey_{{dyncase}}.h5",
        kv=f"{RESULTS}/dynamics/kv_{{dyncase}}.csv",
    params:
        p=cfg_params(
            "dynamics.cli:survey",
            "dynamics",
            mesh_model=lambda wc: wc.dyncase,
            **_dyn_preload(_DYN_CASES, lambda wc: wc.dyncase),
        ),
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


rule dynamics_steady:
    input:
        unpack(lambda wc: _dyn_tables(_DYN_MODEL)),
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.cli:steady"),
    output:
        json=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.json",
        h5=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.h5",
    params:
        p=cfg_params("dynamics.cli:steady", "dynamics", **_dyn_preload([_DYN_MODEL])),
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


rule dynamics_steady_case:
    # the cases other than dynamics.mesh_model at the steady speeds and every case at the
    # quasi-static check speed (dynamics.quasi_static_Hz)
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.cli:steady"),
    output:
        json=f"{RESULTS}/dynamics/steady_{{dyncase}}_{{dynfreq}}Hz.json",
    params:
        p=cfg_params(
            "dynamics.cli:steady",
            "dynamics",
            mesh_model=lambda wc: wc.dyncase,
            **_dyn_preload(_DYN_CASES, lambda wc: wc.dyncase),
        ),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/dynamics/steady_{{dyncase}}_{{dynfreq}}Hz.log",
    shell:
        "{PY:q} -m dynamics steady --params {params.p:q} {params.tables}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --frequency-Hz {wildcards.dynfreq}"
        " --case {wildcards.dyncase} --out-json {output.json:q} --no-progress > {log:q} 2>&1"


rule dynamics_periodic:
    input:
        ltca=_DYN_LTCA,
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.cli:periodic"),
    output:
        f"{RESULTS}/dynamics/kv_periodic_{{pcase}}.csv",
    wildcard_constraints:
        pcase=r"linear|paper",
    params:
        p=cfg_params(
            "dynamics.cli:periodic", "dynamics", **_dyn_preload(_DYN_PERIODIC, lambda wc: wc.pcase)
        ),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/dynamics/periodic_{{pcase}}.log",
    shell:
        "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"
        " {PY:q} -m dynamics periodic --params {params.p:q} --ltca {input.ltca:q}"
        " --case {wildcards.pcase} --geometry {input.geometry:q} --rig {input.rig:q}"
        " --out-csv {output:q} --no-progress > {log:q} 2>&1"


# ------------------------------------------------------------------ case comparison
# Sensitivity surveys of the cases in analysis.sensitivity.cases: the report's figures' case
# (analysis.sensitivity.mesh_model) is analysis_sensitivity_survey (sensitivity/kv_*.csv),
# the others run here (sensitivity/{case}/kv_*.csv); both with the sensitivity's ramp.
_DYN_SENS_CASES = (
    list(dag_key("analysis.sensitivity.cases", "dynamics_sensitivity_case", "dynamics_case_comparison"))
    if dag_key("analysis.sensitivity.enabled", "dynamics_sensitivity_case", "dynamics_case_comparison")
    else []
)
_DYN_SENS_OWN = dag_key(
    "analysis.sensitivity.mesh_model",
    *(["dynamics_sensitivity_case"] if _DYN_SENS_CASES else []),
    *(["dynamics_case_comparison"] if _DYN_SENS_CASES else []),
)
# a new value of a parameter is a new survey of every case (the comparison reads them)
_DYN_SENS_VALUES = {
    p: dag_key(
        f"analysis.sensitivity.{p}",
        *(["dynamics_sensitivity_case"] if set(_DYN_SENS_CASES) - {_DYN_SENS_OWN} else []),
        *(["dynamics_case_comparison"] if _DYN_SENS_CASES else []),
    )
    for p in SENS_PARAMS
}


def _dyn_sens_kv(case, param):
    base = _DYN[param]
    own = case == _DYN_SENS_OWN
    folder = f"{RESULTS}/dynamics/sensitivity" + ("" if own else f"/{case}")
    out = []
    for v in _DYN_SENS_VALUES[param]:
        if base is not None and float(v) == float(base):
            out.append(f"{folder}/kv_baseline_0.csv")
        else:
            out.append(f"{folder}/kv_{param}_{num(v)}.csv")
    return out


def _sens_case_value(wc, data):
    if wc.sparam != "baseline":
        data[wc.sparam] = float(wc.svalue)


rule dynamics_sensitivity_case:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        fa_all=[_DYN_FA] if _DYN_FA else [],
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.cli:survey"),
    output:
        h5=temp(f"{RESULTS}/dynamics/sensitivity/{{dyncase}}/survey_{{sparam}}_{{svalue}}.h5"),
        kv=f"{RESULTS}/dynamics/sensitivity/{{dyncase}}/kv_{{sparam}}_{{svalue}}.csv",
    wildcard_constraints:
        sparam="|".join(SENS_PARAMS + ("baseline",)),
        svalue=r"[0-9.eE+-]+",
    params:
        p=cfg_params(
            "dynamics.cli:survey",
            "dynamics",
            mesh_model=lambda wc: wc.dyncase,
            survey__ramp_duration_s=cfg_key("analysis.sensitivity.ramp_duration_s"),
            **_dyn_preload(
                [c for c in _DYN_SENS_CASES if c != _DYN_SENS_OWN],
                lambda wc: wc.dyncase,
                adjust=_sens_case_value,
            ),
        ),
        # the preload sensitivity needs the force-approach law at the other torques
        tables=lambda wc, input: " ".join(
            [optional("--ltca", [input.ltca]) if "ltca" in input.keys() else ""]
            + [optional("--force-approach", dict.fromkeys(list(input.fa_all)))]
        ),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    log:
        f"{RESULTS}/logs/dynamics/sensitivity_{{dyncase}}_{{sparam}}_{{svalue}}.log",
    shell:
        "{PY:q} -m dynamics survey --params {params.p:q} {params.tables}"
        " --geometry {input.geometry:q} --rig {input.rig:q} --no-progress"
        " --case {wildcards.dyncase}_{wildcards.sparam}_{wildcards.svalue}"
        " --out-h5 {output.h5:q} --out-kv {output.kv:q} > {log:q} 2>&1"


# Poincare maps of the cases other than analysis.poincare.mesh_model (whose maps are the
# report's, results/analysis/poincare/poincare_*.png): the same grid per case, in
# results/analysis/poincare/{case}/.
_DYN_PC_RULES = ("dynamics_poincare_case_run", "dynamics_poincare_case_map")
_DYN_PC_CASES = [
    c for c in _DYN_CASES if c != dag_key("analysis.poincare.mesh_model", *_DYN_PC_RULES)
]
_DYN_PC_FREQS = (["peak"] if dag_key("analysis.poincare.include_peak", *_DYN_PC_RULES) else []) + [
    num(f) for f in dag_key("analysis.poincare.mesh_frequencies_Hz", *_DYN_PC_RULES)
]
_DYN_PC_MAPS = [
    f"{RESULTS}/analysis/poincare/{c}/poincare_{f}Hz_zeta{num(z)}_x{num(x)}um.png"
    for c in _DYN_PC_CASES
    for f in _DYN_PC_FREQS
    for z in dag_key("analysis.poincare.mesh_damping_ratios", *_DYN_PC_RULES)
    for x in dag_key("analysis.poincare.initial_dte_um", *_DYN_PC_RULES)
]


rule dynamics_poincare_case_run:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        code=code("report.cli:poincare-run"),
        geometry=_DYN_PAIR,
        rig=_DYN_RIG,
        kv=lambda wc: [f"{RESULTS}/dynamics/kv_{wc.dyncase}.csv"] if wc.pfreq == "peak" else [],
    output:
        h5=f"{RESULTS}/analysis/poincare/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.h5",
        json=f"{RESULTS}/analysis/poincare/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.json",
    wildcard_constraints:
        pfreq=r"peak|[0-9.]+",
        pzeta=r"[0-9.eE+-]+",
        px0=r"[0-9.eE+-]+",
    params:
        a=cfg_params(
            "report.cli:poincare-run", "analysis", poincare__mesh_model=lambda wc: wc.dyncase
        ),
        d=cfg_params(
            "report.cli:poincare-run",
            "dynamics",
            **_dyn_preload(_DYN_PC_CASES, lambda wc: wc.dyncase),
        ),
        kv=lambda wc, input: optional("--kv", input.kv),
        tables=lambda wc, input: _dyn_table_args(input),
    group:
        "poincare"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/analysis/poincare_run_{{dyncase}}_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.log",
    shell:
        "{PY:q} -m report poincare-run --params {params.a:q} --dynamics-params {params.d:q}"
        " --frequency {wildcards.pfreq} {params.kv} --zeta {wildcards.pzeta} --x0 {wildcards.px0}"
        " --geometry {input.geometry:q} --rig {input.rig:q} {params.tables}"
        " --out-h5 {output.h5:q} --out-json {output.json:q} > {log:q} 2>&1"


rule dynamics_poincare_case_map:
    input:
        code=code("report.cli:poincare"),
        h5=f"{RESULTS}/analysis/poincare/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.h5",
    output:
        fig=f"{RESULTS}/analysis/poincare/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.png",
        csv=f"{RESULTS}/analysis/poincare/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.csv",
        json=f"{RESULTS}/analysis/poincare/{{dyncase}}/poincare_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.json",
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


def _dyn_compare_inputs(wc=None):
    d = {
        "kv": [f"{RESULTS}/dynamics/kv_{c}.csv" for c in _DYN_CASES],
        "endurance": [_dyn_steady_json(c, _DYN_ENDURANCE) for c in _DYN_CASES],
        "quasi": [f"{RESULTS}/dynamics/steady_{c}_{_DYN_QS}Hz.json" for c in _DYN_CASES],
        "modal": f"{RESULTS}/dynamics/modal.csv",
        "published": "data/published_results.yaml",
    }
    for c in _DYN_SENS_CASES:
        for param in SENS_PARAMS:
            if _DYN_SENS_VALUES[param]:
                d[f"sens_{c}_{param}"] = _dyn_sens_kv(c, param)
    return d


def _dyn_compare_sens_args(input):
    args = []
    for c in _DYN_SENS_CASES:
        for param in SENS_PARAMS:
            key = f"sens_{c}_{param}"
            if key in input.keys():
                pairs = labelled([num(v) for v in _DYN_SENS_VALUES[param]], input[key])
                args.append(f"--sensitivity {c} {param} {pairs}")
    return " ".join(args)


# each case's preload as a label: the paper law's is dynamics.paper_preload (only the keys
# of the cases compared are params)
_DYN_PRELOAD_ARGS = " ".join(
    f"{c}={{params.paper_preload}}" if c == "paper" else f"{c}={{params.preload}}"
    for c in _DYN_CASES
)
_DYN_PRELOAD_PARAMS = {
    name: cfg_value("dynamics.cli:compare", f"dynamics.{name}")
    for name, used in (
        ("preload", any(c != "paper" for c in _DYN_CASES)),
        ("paper_preload", "paper" in _DYN_CASES),
    )
    if used
}


rule dynamics_case_comparison:
    input:
        unpack(_dyn_compare_inputs),
        code=code("dynamics.cli:compare"),
    output:
        f"{RESULTS}/dynamics/case_comparison.json",
    params:
        kv=lambda wc, input: labelled(_DYN_CASES, input.kv),
        endurance=lambda wc, input: labelled(_DYN_CASES, input.endurance),
        quasi=lambda wc, input: labelled(_DYN_CASES, input.quasi),
        sens=lambda wc, input: _dyn_compare_sens_args(input),
        **_DYN_PRELOAD_PARAMS,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/case_comparison.log",
    shell:
        "{PY:q} -m dynamics compare --kv {params.kv} --endurance {params.endurance}"
        " --quasi-static {params.quasi} {params.sens} --modal {input.modal:q}"
        " --published {input.published:q} --preloads " + _DYN_PRELOAD_ARGS
        + " --out {output:q} > {log:q} 2>&1"


rule dynamics_kv_figure:
    input:
        kv=expand(f"{RESULTS}/dynamics/kv_{{c}}.csv", c=_DYN_CASES),
        periodic=f"{RESULTS}/dynamics/kv_periodic_linear.csv",
        steady=expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY),
        published="data/published_results.yaml",
        code=code("dynamics.cli:kv-figure"),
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
# section's own is the same survey for every parameter: it runs once, as baseline_0. This is
# the report's figures' case (analysis.sensitivity.mesh_model); the others' are below.
def _sens_value(wc, data):
    if wc.param != "baseline":
        data[wc.param] = float(wc.value)


rule analysis_sensitivity_survey:
    input:
        ltca=_DYN_LTCA,
        force_approach=[_DYN_FA] if _DYN_FA else [],
        pair=_DYN_PAIR,
        rig=_DYN_RIG,
        code=code("dynamics.cli:survey"),
    output:
        h5=temp(f"{RESULTS}/dynamics/sensitivity/survey_{{param}}_{{value}}.h5"),
        kv=f"{RESULTS}/dynamics/sensitivity/kv_{{param}}_{{value}}.csv",
    wildcard_constraints:
        param="|".join(SENS_PARAMS + ("baseline",)),
        value=r"[0-9.eE+-]+",
    params:
        fa=lambda wc, input: optional("--force-approach", input.force_approach),
        p=cfg_params(
            "dynamics.cli:survey",
            "dynamics",
            mesh_model=cfg_key("analysis.sensitivity.mesh_model"),
            survey__ramp_duration_s=cfg_key("analysis.sensitivity.ramp_duration_s"),
            **_dyn_preload([_DYN_SENS_OWN], adjust=_sens_value),
        ),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    log:
        f"{RESULTS}/logs/analysis/sensitivity_{{param}}_{{value}}.log",
    shell:
        "{PY:q} -m dynamics survey --params {params.p:q} --geometry {input.pair:q}"
        " --rig {input.rig:q} --ltca {input.ltca:q} {params.fa}"
        " --no-progress --case {wildcards.param}_{wildcards.value} --out-h5 {output.h5:q}"
        " --out-kv {output.kv:q} > {log:q} 2>&1"


ALL_TARGETS.extend(
    expand(f"{RESULTS}/dynamics/survey_{{c}}.h5", c=_DYN_CASES)
    + expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY)
    + [_dyn_steady_json(c, f) for c in _DYN_CASES for f in _DYN_STEADY]
    + [f"{RESULTS}/dynamics/kv_survey.png"]
    + expand(f"{RESULTS}/dynamics/kv_periodic_{{c}}.csv", c=_DYN_PERIODIC)
    + [f"{RESULTS}/dynamics/case_comparison.json"]
    + _DYN_PC_MAPS
)

# Rules of the dynamics stage's time integration (dynamics/integrator.py, equations.py,
# meshtable.py, runs.py, compare.py). One job per survey case (dynamics.cases, each a mesh
# model), one per steady mesh frequency and case, the harmonic-balance curves, and the
# comparison of the cases (published model vs this model) for the summary.

_DYN = config["dynamics"]
# dynamics.mesh_tables: tables from outside replace the FE stage's (which then does not run
# for the dynamics); force_approach null with an outside ltca table = no force-approach law.
_DYN_MT = _DYN.get("mesh_tables") or {}
_DYN_LTCA = _DYN_MT.get("ltca") or f"{RESULTS}/fem/ltca_{float(_DYN['torque_Nm']):g}Nm.csv"
_DYN_FA = (
    _DYN_MT.get("force_approach")
    if _DYN_MT.get("ltca")
    else (_DYN_MT.get("force_approach") or f"{RESULTS}/fem/force_approach.csv")
)
_DYN_STEADY = [f"{float(f):g}" for f in _DYN["steady"]["mesh_frequencies_Hz"]]
_DYN_CASES = list(_DYN["cases"])
# the laws linear in the compression have a harmonic-balance curve (linear always: the report's)
_DYN_PERIODIC = ["linear"] + [c for c in _DYN_CASES if c == "paper"]
_DYN_QS = f"{float(_DYN['quasi_static_Hz']):g}"
_DYN_ENDURANCE = min(_DYN_STEADY, key=lambda f: abs(float(f) - 6533.3))


wildcard_constraints:
    dyncase=r"linear|nonlinear|paper",
    dynfreq=r"[0-9]+(\.[0-9]+)?",


def _dyn_tables(mesh_model):
    """Tables a mesh model needs (linear, paper: the LTCA table at torque_Nm; nonlinear: F(xi, a))."""
    return {"ltca": _DYN_LTCA} if mesh_model in ("linear", "paper") else {"fa": _DYN_FA}


def _dyn_steady_json(case, f):
    """A case's steady run at ``f``: the mesh_model's is steady_{f}Hz.json (the report's)."""
    if case == _DYN["mesh_model"]:
        return f"{RESULTS}/dynamics/steady_{f}Hz.json"
    return f"{RESULTS}/dynamics/steady_{case}_{f}Hz.json"


def _dyn_table_args(input):
    args = []
    if "ltca" in input.keys():
        args.append(f"--ltca {input.ltca}")
    if "fa" in input.keys():
        args.append(f"--force-approach {input.fa}")
    return " ".join(args)


rule dynamics_survey:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        h5=f"{RESULTS}/dynamics/survey_{{dyncase}}.h5",
        kv=f"{RESULTS}/dynamics/kv_{{dyncase}}.csv",
    params:
        p=lambda wc: as_json({**config["dynamics"], "mesh_model": wc.dyncase}),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/dynamics/survey_{{dyncase}}.log",
    shell:
        "{PY} -m dynamics survey --params {params.p:q} {params.tables}"
        " --geometry {input.geometry} --rig {input.rig} --case {wildcards.dyncase}"
        " --out-h5 {output.h5} --out-kv {output.kv} > {log} 2>&1"


rule dynamics_steady:
    input:
        unpack(lambda wc: _dyn_tables(config["dynamics"]["mesh_model"])),
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        json=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.json",
        h5=f"{RESULTS}/dynamics/steady_{{dynfreq}}Hz.h5",
    params:
        p=lambda wc: as_json(config["dynamics"]),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/dynamics/steady_{{dynfreq}}Hz.log",
    shell:
        "{PY} -m dynamics steady --params {params.p:q} {params.tables}"
        " --geometry {input.geometry} --rig {input.rig} --frequency-Hz {wildcards.dynfreq}"
        " --out-json {output.json} --out-h5 {output.h5} > {log} 2>&1"


rule dynamics_steady_case:
    # the cases other than dynamics.mesh_model at the steady speeds and every case at the
    # quasi-static check speed (quasistatic_{case}.json)
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        json=f"{RESULTS}/dynamics/steady_{{dyncase}}_{{dynfreq}}Hz.json",
    params:
        p=lambda wc: as_json({**config["dynamics"], "mesh_model": wc.dyncase}),
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/dynamics/steady_{{dyncase}}_{{dynfreq}}Hz.log",
    shell:
        "{PY} -m dynamics steady --params {params.p:q} {params.tables}"
        " --geometry {input.geometry} --rig {input.rig} --frequency-Hz {wildcards.dynfreq}"
        " --case {wildcards.dyncase} --out-json {output.json} --no-progress > {log} 2>&1"


rule dynamics_periodic:
    input:
        ltca=_DYN_LTCA,
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        f"{RESULTS}/dynamics/kv_periodic_{{pcase}}.csv",
    wildcard_constraints:
        pcase=r"linear|paper",
    params:
        p=lambda wc: as_json(config["dynamics"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/dynamics/periodic_{{pcase}}.log",
    shell:
        "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"
        " {PY} -m dynamics periodic --params {params.p:q} --ltca {input.ltca} --case {wildcards.pcase}"
        " --geometry {input.geometry} --rig {input.rig} --out-csv {output} --no-progress"
        " > {log} 2>&1"


# ------------------------------------------------------------------ case comparison
# Sensitivity surveys of the cases in analysis.sensitivity.cases: the report's figures' case
# (analysis.sensitivity.mesh_model) runs in rules/report.smk (sensitivity/kv_*.csv), the
# others here (sensitivity/{case}/kv_*.csv); both 5 s ramps.
_DYN_SENS = config["analysis"]["sensitivity"]
_DYN_SENS_PARAMS = ("mesh_damping_ratio", "te_amplitude_scale", "torque_Nm")
_DYN_SENS_CASES = list(_DYN_SENS["cases"]) if _DYN_SENS["enabled"] else []


def _dyn_sens_kv(case, param):
    base = _DYN.get(param)
    own = case == _DYN_SENS["mesh_model"]
    folder = f"{RESULTS}/dynamics/sensitivity" + ("" if own else f"/{case}")
    out = []
    for v in _DYN_SENS[param]:
        if base is not None and float(v) == float(base):
            out.append(f"{folder}/kv_baseline_0.csv")
        else:
            out.append(f"{folder}/kv_{param}_{float(v):g}.csv")
    return out


rule dynamics_sensitivity_case:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        fa_all=[_DYN_FA] if _DYN_FA else [],
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        h5=temp(f"{RESULTS}/dynamics/sensitivity/{{dyncase}}/survey_{{sparam}}_{{svalue}}.h5"),
        kv=f"{RESULTS}/dynamics/sensitivity/{{dyncase}}/kv_{{sparam}}_{{svalue}}.csv",
    wildcard_constraints:
        sparam="|".join(_DYN_SENS_PARAMS + ("baseline",)),
        svalue=r"[0-9.eE+-]+",
    params:
        p=lambda wc: as_json(
            {
                **config["dynamics"],
                **({} if wc.sparam == "baseline" else {wc.sparam: float(wc.svalue)}),
                "mesh_model": wc.dyncase,
                "survey": dict(
                    config["dynamics"]["survey"], ramp_duration_s=_DYN_SENS["ramp_duration_s"]
                ),
            }
        ),
        # the preload sensitivity needs the force-approach law at the other torques
        tables=lambda wc, input: " ".join(
            [f"--ltca {input.ltca}" if "ltca" in input.keys() else ""]
            + [f"--force-approach {p}" for p in dict.fromkeys(list(input.fa_all))]
        ),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    log:
        f"{RESULTS}/logs/dynamics/sensitivity_{{dyncase}}_{{sparam}}_{{svalue}}.log",
    shell:
        "{PY} -m dynamics survey --params {params.p:q} {params.tables}"
        " --geometry {input.geometry} --rig {input.rig} --no-progress"
        " --case {wildcards.dyncase}_{wildcards.sparam}_{wildcards.svalue}"
        " --out-h5 {output.h5} --out-kv {output.kv} > {log} 2>&1"


# Poincare maps of the cases other than analysis.poincare.mesh_model (whose maps are the
# report's, results/analysis/poincare/poincare_*.png): the same grid per case, in
# results/analysis/poincare/{case}/.
_DYN_PC = config["analysis"]["poincare"]
_DYN_PC_CASES = [c for c in _DYN_CASES if c != _DYN_PC["mesh_model"]]
_DYN_PC_FREQS = (["peak"] if _DYN_PC["include_peak"] else []) + [
    f"{float(f):g}" for f in _DYN_PC["mesh_frequencies_Hz"]
]
_DYN_PC_MAPS = [
    f"{RESULTS}/analysis/poincare/{c}/poincare_{f}Hz_zeta{float(z):g}_x{float(x):g}um.png"
    for c in _DYN_PC_CASES
    for f in _DYN_PC_FREQS
    for z in _DYN_PC["mesh_damping_ratios"]
    for x in _DYN_PC["initial_dte_um"]
]


rule dynamics_poincare_case_run:
    input:
        unpack(lambda wc: _dyn_tables(wc.dyncase)),
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
        kv=lambda wc: [f"{RESULTS}/dynamics/kv_{wc.dyncase}.csv"] if wc.pfreq == "peak" else [],
    output:
        h5=f"{RESULTS}/analysis/poincare/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.h5",
        json=f"{RESULTS}/analysis/poincare/{{dyncase}}/steady_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.json",
    wildcard_constraints:
        pfreq=r"peak|[0-9.]+",
        pzeta=r"[0-9.eE+-]+",
        px0=r"[0-9.eE+-]+",
    params:
        a=lambda wc: as_json({"poincare": dict(_DYN_PC, mesh_model=wc.dyncase)}),
        d=lambda wc: as_json(dict(config["dynamics"], mesh_model=wc.dyncase)),
        kv=lambda wc, input: f"--kv {input.kv[0]}" if input.kv else "",
        tables=lambda wc, input: _dyn_table_args(input),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        f"{RESULTS}/logs/analysis/poincare_run_{{dyncase}}_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.log",
    shell:
        "{PY} -m report poincare-run --params {params.a:q} --dynamics-params {params.d:q}"
        " --frequency {wildcards.pfreq} {params.kv} --zeta {wildcards.pzeta} --x0 {wildcards.px0}"
        " --geometry {input.geometry} --rig {input.rig} {params.tables}"
        " --out-h5 {output.h5} --out-json {output.json} > {log} 2>&1"


rule dynamics_poincare_case_map:
    input:
        src=src("report"),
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
        p=lambda wc: as_json({"poincare": _DYN_PC}),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/analysis/poincare_{{dyncase}}_{{pfreq}}Hz_zeta{{pzeta}}_x{{px0}}um.log",
    shell:
        "{PY} -m report poincare --params {params.p:q} --steady {input.h5}"
        " --label '{wildcards.dyncase}, initial TE {wildcards.px0} um' --out-fig {output.fig}"
        " --out-csv {output.csv} --out-json {output.json} > {log} 2>&1"


def _dyn_compare_inputs(wc=None):
    d = {
        "kv": [f"{RESULTS}/dynamics/kv_{c}.csv" for c in _DYN_CASES],
        "endurance": [_dyn_steady_json(c, _DYN_ENDURANCE) for c in _DYN_CASES],
        "quasi": [f"{RESULTS}/dynamics/steady_{c}_{_DYN_QS}Hz.json" for c in _DYN_CASES],
        "modal": f"{RESULTS}/dynamics/modal.csv",
        "published": "data/published_results.yaml",
        "src": src("dynamics"),
    }
    for c in _DYN_SENS_CASES:
        for param in _DYN_SENS_PARAMS:
            if _DYN_SENS[param]:
                d[f"sens_{c}_{param}"] = _dyn_sens_kv(c, param)
    return d


def _dyn_compare_sens_args(input):
    args = []
    for c in _DYN_SENS_CASES:
        for param in _DYN_SENS_PARAMS:
            key = f"sens_{c}_{param}"
            if key in input.keys():
                pairs = " ".join(
                    f"{float(v):g}={p}" for v, p in zip(_DYN_SENS[param], input[key])
                )
                args.append(f"--sensitivity {c} {param} {pairs}")
    return " ".join(args)


rule dynamics_case_comparison:
    input:
        unpack(_dyn_compare_inputs),
    output:
        f"{RESULTS}/dynamics/case_comparison.json",
    params:
        kv=lambda wc, input: " ".join(f"{c}={p}" for c, p in zip(_DYN_CASES, input.kv)),
        endurance=lambda wc, input: " ".join(
            f"{c}={p}" for c, p in zip(_DYN_CASES, input.endurance)
        ),
        quasi=lambda wc, input: " ".join(f"{c}={p}" for c, p in zip(_DYN_CASES, input.quasi)),
        sens=lambda wc, input: _dyn_compare_sens_args(input),
        preloads=" ".join(
            f"{c}={_DYN.get('paper_preload', 'pair') if c == 'paper' else _DYN['preload']}"
            for c in _DYN_CASES
        ),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/case_comparison.log",
    shell:
        "{PY} -m dynamics compare --kv {params.kv} --endurance {params.endurance}"
        " --quasi-static {params.quasi} {params.sens} --modal {input.modal}"
        " --published {input.published} --preloads {params.preloads} --out {output} > {log} 2>&1"


rule dynamics_kv_figure:
    input:
        kv=expand(f"{RESULTS}/dynamics/kv_{{c}}.csv", c=_DYN["cases"]),
        periodic=f"{RESULTS}/dynamics/kv_periodic_linear.csv",
        steady=expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY),
        published="data/published_results.yaml",
        src=src("dynamics"),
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
        "{PY} -m dynamics kv-figure --kv {input.kv} --steady {input.steady}"
        " --periodic {input.periodic} --published {input.published} --out {output} > {log} 2>&1"


ALL_TARGETS.extend(
    expand(f"{RESULTS}/dynamics/survey_{{c}}.h5", c=_DYN["cases"])
    + expand(f"{RESULTS}/dynamics/steady_{{f}}Hz.json", f=_DYN_STEADY)
    + [_dyn_steady_json(c, f) for c in _DYN_CASES for f in _DYN_STEADY]
    + [f"{RESULTS}/dynamics/kv_survey.png"]
    + expand(f"{RESULTS}/dynamics/kv_periodic_{{c}}.csv", c=_DYN_PERIODIC)
    + [f"{RESULTS}/dynamics/case_comparison.json"]
    + _DYN_PC_MAPS
)

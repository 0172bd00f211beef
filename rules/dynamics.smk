# Rules of the dynamics stage's time integration (owned by the integrator helper:
# dynamics/integrator.py, equations.py, meshtable.py, runs.py). One job per survey case
# (dynamics.cases, each a mesh model) and one per steady mesh frequency.

_DYN = config["dynamics"]
_DYN_LTCA = f"{RESULTS}/fem/ltca_{float(_DYN['torque_Nm']):g}Nm.csv"
_DYN_FA = f"{RESULTS}/fem/force_approach.csv"
_DYN_STEADY = [f"{float(f):g}" for f in _DYN["steady"]["mesh_frequencies_Hz"]]


wildcard_constraints:
    dyncase=r"linear|nonlinear",
    dynfreq=r"[0-9]+(\.[0-9]+)?",


def _dyn_tables(mesh_model):
    """FE tables a mesh model needs (linear: the LTCA table at torque_Nm; nonlinear: F(xi, a))."""
    return {"ltca": _DYN_LTCA} if mesh_model == "linear" else {"fa": _DYN_FA}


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


rule dynamics_periodic:
    input:
        ltca=_DYN_LTCA,
        geometry=f"{RESULTS}/geometry/pair.json",
        rig=_DYN["rig_file"],
        src=src("dynamics"),
    output:
        f"{RESULTS}/dynamics/kv_periodic_linear.csv",
    params:
        p=lambda wc: as_json(config["dynamics"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/dynamics/periodic.log",
    shell:
        "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"
        " {PY} -m dynamics periodic --params {params.p:q} --ltca {input.ltca}"
        " --geometry {input.geometry} --rig {input.rig} --out-csv {output} --no-progress"
        " > {log} 2>&1"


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
    + [f"{RESULTS}/dynamics/kv_survey.png", f"{RESULTS}/dynamics/kv_periodic_linear.csv"]
)

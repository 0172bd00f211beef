# Rules of the rig model's modal analysis (dynamics/rig.py, modal.py, campbell.py,
# through dynamics/cli.py).
# Included by the Snakefile after rules/dynamics.smk.

_MODAL_FE = dag_key("dynamics.modal.use_fe_tables", "dynamics_modal", "dynamics_campbell")
# null (the default): every torque the FE stage tabulates.
_MODAL_TORQUES = dag_key("dynamics.modal.fe_torques_Nm", "dynamics_modal") if _MODAL_FE else []
if _MODAL_FE and _MODAL_TORQUES is None:
    _MODAL_TORQUES = dag_key("fem.torques_Nm", "dynamics_modal")
if _MODAL_FE:
    _fem_torques = {num(t) for t in config["fem"]["torques_Nm"]}
    _missing = [t for t in _MODAL_TORQUES if num(t) not in _fem_torques]
    if _missing:
        raise SystemExit(
            f"config.yaml: dynamics.modal.fe_torques_Nm has {_missing}, not in fem.torques_Nm = "
            f"{config['fem']['torques_Nm']}: the FE stage writes no ltca table for them "
            "(add them there, or set dynamics.modal.use_fe_tables: false)"
        )
_MODAL_EXTERNAL = dag_key("dynamics.mesh_tables.ltca", "dynamics_modal") if _MODAL_FE else None


def _modal_fe_tables(wildcards):
    """The FE mesh tables whose min/midrange/max stiffness become extra modal cases."""
    if not _MODAL_FE:
        return []
    if _MODAL_EXTERNAL:
        # a table from outside replaces the FE stage's for the whole dynamics stage
        return [_MODAL_EXTERNAL]
    return [f"{RESULTS}/fem/ltca_{num(t)}Nm.csv" for t in _MODAL_TORQUES]


def _modal_pair(wildcards):
    # With the FE tables on, the geometry exists anyway; else use dynamics.modal.teeth.
    return [f"{RESULTS}/geometry/pair.json"] if _MODAL_FE else []


rule dynamics_modal:
    input:
        code=code("dynamics.cli:modal-table"),
        rig=_DYN_RIG,
        published="data/published_results.yaml",
        ltca=_modal_fe_tables,
    output:
        csv=f"{RESULTS}/dynamics/modal.csv",
        shapes=f"{RESULTS}/dynamics/mode_shapes.csv",
        summary=f"{RESULTS}/dynamics/modal_summary.json",
        fig=report(
            f"{RESULTS}/dynamics/modal_shapes.png",
            category="Rig dynamics",
            caption="../report/captions/modal_shapes.rst",
        ),
        sweep=report(
            f"{RESULTS}/dynamics/modal_stiffness_sweep.png",
            category="Rig dynamics",
            caption="../report/captions/modal_stiffness_sweep.rst",
        ),
    params:
        p=cfg_params("dynamics.cli:modal-table", "dynamics"),
        ltca=lambda wc, input: optional("--ltca", input.ltca),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/modal.log",
    shell:
        "{PY:q} -m dynamics modal-table --params {params.p:q} --rig {input.rig:q}"
        " {params.ltca} --out {output.csv:q} --shapes-out {output.shapes:q}"
        " --summary-out {output.summary:q} --published {input.published:q}"
        " --figure {output.fig:q} --sweep-figure {output.sweep:q} > {log:q} 2>&1"


rule dynamics_campbell:
    input:
        code=code("dynamics.cli:campbell"),
        modal=f"{RESULTS}/dynamics/modal.csv",
        pair=_modal_pair,
    output:
        csv=f"{RESULTS}/dynamics/campbell_crossings.csv",
        fig=report(
            f"{RESULTS}/dynamics/modal_campbell.png",
            category="Rig dynamics",
            caption="../report/captions/modal_campbell.rst",
        ),
    params:
        p=cfg_params("dynamics.cli:campbell", "dynamics"),
        f_start=cfg_value("dynamics.cli:campbell", "dynamics.survey.mesh_frequency_start_Hz"),
        f_end=cfg_value("dynamics.cli:campbell", "dynamics.survey.mesh_frequency_end_Hz"),
        pair=lambda wc, input: optional("--pair", input.pair),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/campbell.log",
    shell:
        "{PY:q} -m dynamics campbell --params {params.p:q} --modal {input.modal:q}"
        " --f-start {params.f_start} --f-end {params.f_end} {params.pair}"
        " --out {output.csv:q} --figure {output.fig:q} > {log:q} 2>&1"


rule dynamics_modal_frf:
    input:
        code=code("dynamics.cli:modal-frf"),
        rig=_DYN_RIG,
    output:
        csv=f"{RESULTS}/dynamics/modal_frf.csv",
        fig=report(
            f"{RESULTS}/dynamics/modal_frf.png",
            category="Rig dynamics",
            caption="../report/captions/modal_frf.rst",
        ),
    params:
        p=cfg_params("dynamics.cli:modal-frf", "dynamics"),
        f_start=cfg_value("dynamics.cli:modal-frf", "dynamics.survey.mesh_frequency_start_Hz"),
        f_end=cfg_value("dynamics.cli:modal-frf", "dynamics.survey.mesh_frequency_end_Hz"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/modal_frf.log",
    shell:
        "{PY:q} -m dynamics modal-frf --params {params.p:q} --rig {input.rig:q}"
        " --f-min 10 --f-max {params.f_end} --points 4000"
        " --survey-start {params.f_start} --survey-end {params.f_end}"
        " --out {output.csv:q} --figure {output.fig:q} > {log:q} 2>&1"


ALL_TARGETS.extend(
    [
        f"{RESULTS}/dynamics/modal.csv",
        f"{RESULTS}/dynamics/mode_shapes.csv",
        f"{RESULTS}/dynamics/modal_summary.json",
        f"{RESULTS}/dynamics/modal_shapes.png",
        f"{RESULTS}/dynamics/modal_stiffness_sweep.png",
        f"{RESULTS}/dynamics/campbell_crossings.csv",
        f"{RESULTS}/dynamics/modal_campbell.png",
        f"{RESULTS}/dynamics/modal_frf.csv",
        f"{RESULTS}/dynamics/modal_frf.png",
    ]
)

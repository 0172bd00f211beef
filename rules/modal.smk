import shlex

# Rules of the rig model's modal analysis (owned by the rig helper: dynamics/rig.py,
# modal.py, campbell.py). Included by the Snakefile after rules/dynamics.smk.

_MODAL = config["dynamics"]["modal"]
# The survey range belongs to the integrator's keys (dynamics.survey); fall back to the
# published 1400-9800 Hz until those keys exist.
_SURVEY = config["dynamics"].get("survey", {})


def _torque_label(t):
    # Same spelling as rules/fem.smk (FEM_TORQUES), so the file names match.
    return f"{float(t):g}"


# null (the default): every torque the FE stage tabulates.
_MODAL_TORQUES = (
    config["fem"]["torques_Nm"] if _MODAL["fe_torques_Nm"] is None else _MODAL["fe_torques_Nm"]
)
if _MODAL["use_fe_tables"]:
    _fem_torques = {_torque_label(t) for t in config["fem"]["torques_Nm"]}
    _missing = [t for t in _MODAL_TORQUES if _torque_label(t) not in _fem_torques]
    if _missing:
        raise SystemExit(
            f"config.yaml: dynamics.modal.fe_torques_Nm has {_missing}, not in fem.torques_Nm = "
            f"{config['fem']['torques_Nm']}: the FE stage writes no ltca table for them "
            "(add them there, or set dynamics.modal.use_fe_tables: false)"
        )


def _modal_fe_tables(wildcards):
    """The FE mesh tables whose min/midrange/max stiffness become extra modal cases."""
    if not _MODAL["use_fe_tables"]:
        return []
    external = (config["dynamics"].get("mesh_tables") or {}).get("ltca")
    if external:
        # a table from outside replaces the FE stage's for the whole dynamics stage
        return [external]
    return [f"{RESULTS}/fem/ltca_{_torque_label(t)}Nm.csv" for t in _MODAL_TORQUES]


def _modal_pair(wildcards):
    # With the FE tables on, the geometry exists anyway; else use dynamics.modal.teeth.
    return [f"{RESULTS}/geometry/pair.json"] if _MODAL["use_fe_tables"] else []


def _optional(flag, paths):
    """``flag path...`` (shell-quoted) when there are paths, else nothing."""
    paths = list(paths)
    return " ".join([flag] + [shlex.quote(p) for p in paths]) if paths else ""


rule dynamics_modal:
    input:
        src=src("dynamics"),
        rig=config["dynamics"]["rig_file"],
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
        p=lambda wc: as_json({"rig_file": config["dynamics"]["rig_file"], "modal": _MODAL}),
        ltca=lambda wc, input: _optional("--ltca", input.ltca),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/modal.log",
    shell:
        "{PY} -m dynamics modal-table --params {params.p:q} --rig {input.rig:q}"
        " {params.ltca} --out {output.csv:q} --shapes-out {output.shapes:q}"
        " --summary-out {output.summary:q} --published {input.published:q}"
        " --figure {output.fig:q} --sweep-figure {output.sweep:q} > {log:q} 2>&1"


rule dynamics_campbell:
    input:
        src=src("dynamics"),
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
        p=lambda wc: as_json({"rig_file": config["dynamics"]["rig_file"], "modal": _MODAL}),
        f_start=_SURVEY.get("mesh_frequency_start_Hz", 1400.0),
        f_end=_SURVEY.get("mesh_frequency_end_Hz", 9800.0),
        pair=lambda wc, input: _optional("--pair", input.pair),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/campbell.log",
    shell:
        "{PY} -m dynamics campbell --params {params.p:q} --modal {input.modal:q}"
        " --f-start {params.f_start} --f-end {params.f_end} {params.pair}"
        " --out {output.csv:q} --figure {output.fig:q} > {log:q} 2>&1"


rule dynamics_modal_frf:
    input:
        src=src("dynamics"),
        rig=config["dynamics"]["rig_file"],
    output:
        csv=f"{RESULTS}/dynamics/modal_frf.csv",
        fig=report(
            f"{RESULTS}/dynamics/modal_frf.png",
            category="Rig dynamics",
            caption="../report/captions/modal_frf.rst",
        ),
    params:
        p=lambda wc: as_json({"rig_file": config["dynamics"]["rig_file"], "modal": _MODAL}),
        f_start=_SURVEY.get("mesh_frequency_start_Hz", 1400.0),
        f_end=_SURVEY.get("mesh_frequency_end_Hz", 9800.0),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/dynamics/modal_frf.log",
    shell:
        "{PY} -m dynamics modal-frf --params {params.p:q} --rig {input.rig:q}"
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

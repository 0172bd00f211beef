# Rules of the rig model's modal analysis (dynamics/rig.py, modal.py, campbell.py,
# through dynamics/cli.py). Paths, config values and helpers: rules/common.smk.


rule dynamics_modal:
    input:
        code=code("dynamics.cli:modal-table"),
        rig=DYN_RIG,
        published=PUBLISHED_FILE,
        ltca=modal_fe_tables,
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
    priority: priority("dynamics_modal")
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
        modal=MODAL_CSV,
        pair=modal_pair,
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
    priority: priority("dynamics_campbell")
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
        rig=DYN_RIG,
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
    priority: priority("dynamics_modal_frf")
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

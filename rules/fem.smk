# Rules of the fem stage (owned by that stage). Append final outputs to ALL_TARGETS.
#
# condense (mesh + one factorisation per body) -> sweep chunks per torque ->
# gather per torque -> gauges per torque -> summary; plus force-approach law,
# tip-relief calibration and figures, all reusing results/fem/compliance.npz.

FEM_PAIR = "results/geometry/pair.json"
FEM_TORQUES = [f"{float(t):g}" for t in config["fem"]["torques_Nm"]]
FEM_CHUNKS = int(config["fem"]["position_chunks"])
# the tip-relief calibration runs only when a target stiffness is set (null = off)
FEM_CALIBRATE = config["fem"]["calibration"]["target_k_midrange_MN_per_m"] is not None
FEM_CALIBRATION = ["results/fem/calibration.json"] if FEM_CALIBRATE else []


wildcard_constraints:
    torque=r"[0-9]+(\.[0-9]+)?",
    chunk=r"[0-9]+",
    nchunks=r"[0-9]+",


rule fem_condense:
    input:
        pair=FEM_PAIR,
        src=src("fem"),
    output:
        "results/fem/compliance.npz",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    log:
        "results/logs/fem/condense.log",
    shell:
        "{PY} -m fem condense --params {params.p:q} --pair {input.pair} --out {output} > {log} 2>&1"


rule fem_sweep_chunk:
    input:
        pair=FEM_PAIR,
        model="results/fem/compliance.npz",
        src=src("fem"),
    output:
        "results/fem/chunks/ltca_{torque}Nm_{chunk}of{nchunks}.npz",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    log:
        "results/logs/fem/sweep_{torque}Nm_{chunk}of{nchunks}.log",
    shell:
        "{PY} -m fem sweep --params {params.p:q} --pair {input.pair} --model {input.model} "
        "--torque {wildcards.torque} --chunk {wildcards.chunk} --chunks {wildcards.nchunks} "
        "--out {output} > {log} 2>&1"


rule fem_gather:
    input:
        pair=FEM_PAIR,
        chunks=lambda wc: expand(
            "results/fem/chunks/ltca_{torque}Nm_{chunk}of{n}.npz",
            torque=wc.torque,
            chunk=range(FEM_CHUNKS),
            n=FEM_CHUNKS,
        ),
        src=src("fem"),
    output:
        csv="results/fem/ltca_{torque}Nm.csv",
        npz="results/fem/ltca_{torque}Nm.npz",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/fem/gather_{torque}Nm.log",
    shell:
        "{PY} -m fem gather --params {params.p:q} --pair {input.pair} --chunks {input.chunks} "
        "--out-csv {output.csv} --out-npz {output.npz} > {log} 2>&1"


rule fem_gauges:
    input:
        pair=FEM_PAIR,
        ltca="results/fem/ltca_{torque}Nm.npz",
        src=src("fem"),
    output:
        "results/fem/gauges_{torque}Nm.csv",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/fem/gauges_{torque}Nm.log",
    shell:
        "{PY} -m fem gauges --params {params.p:q} --pair {input.pair} --ltca {input.ltca} "
        "--out {output} > {log} 2>&1"


rule fem_force_approach:
    input:
        pair=FEM_PAIR,
        model="results/fem/compliance.npz",
        src=src("fem"),
    output:
        "results/fem/force_approach.csv",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    log:
        "results/logs/fem/force_approach.log",
    shell:
        "{PY} -m fem force-approach --params {params.p:q} --pair {input.pair} "
        "--model {input.model} --out {output} > {log} 2>&1"


rule fem_calibrate:
    input:
        pair=FEM_PAIR,
        model="results/fem/compliance.npz",
        src=src("fem"),
    output:
        csv="results/fem/calibration.csv",
        json="results/fem/calibration.json",
        png=report(
            "results/fem/calibration.png",
            category="FE contact",
            caption="../report/captions/fem_calibration.rst",
        ),
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        "results/logs/fem/calibrate.log",
    shell:
        "{PY} -m fem calibrate --params {params.p:q} --pair {input.pair} --model {input.model} "
        "--out-csv {output.csv} --out-json {output.json} --out-png {output.png} > {log} 2>&1"


rule fem_summary:
    input:
        pair=FEM_PAIR,
        model="results/fem/compliance.npz",
        ltca=expand("results/fem/ltca_{torque}Nm.npz", torque=FEM_TORQUES),
        gauges=expand("results/fem/gauges_{torque}Nm.csv", torque=FEM_TORQUES),
        calibration=FEM_CALIBRATION,
        fa="results/fem/force_approach.csv",
        te="results/geometry/unloaded_te.csv",
        src=src("fem"),
    output:
        "results/fem/summary.json",
    params:
        p=lambda wc: as_json(config["fem"]),
        cal=lambda wc, input: f"--calibration {input.calibration}" if FEM_CALIBRATE else "",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/fem/summary.log",
    shell:
        "{PY} -m fem summary --params {params.p:q} --pair {input.pair} --model {input.model} "
        "--ltca {input.ltca} --gauges {input.gauges} {params.cal} "
        "--unloaded-te {input.te} --out {output} > {log} 2>&1"


rule fem_stiffness_reference:
    input:
        pair=FEM_PAIR,
        src=src("fem"),
        iso="report/iso6336.py",
    output:
        csv="results/fem/stiffness_reference.csv",
        json="results/fem/stiffness_reference.json",
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/fem/stiffness_reference.log",
    shell:
        "{PY} -m fem preview --params {params.p:q} --pair {input.pair} "
        "--out-csv {output.csv} --out-json {output.json} > {log} 2>&1"


FEM_FIGURES = ["fem_meshes", "fem_pressure", "fem_stiffness_te", "fem_load_share", "fem_gauges"]


rule fem_figures:
    input:
        pair=FEM_PAIR,
        model="results/fem/compliance.npz",
        ltca=expand("results/fem/ltca_{torque}Nm.npz", torque=FEM_TORQUES),
        gauges=expand("results/fem/gauges_{torque}Nm.csv", torque=FEM_TORQUES),
        reference="results/fem/stiffness_reference.csv",
        src=src("fem"),
    output:
        [
            report(
                f"results/fem/figures/{name}.png",
                category="FE contact",
                caption=f"../report/captions/{name}.rst",
            )
            for name in FEM_FIGURES
        ],
    params:
        p=lambda wc: as_json(config["fem"]),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    log:
        "results/logs/fem/figures.log",
    shell:
        "{PY} -m fem figures --params {params.p:q} --pair {input.pair} --model {input.model} "
        "--ltca {input.ltca} --gauges {input.gauges} --reference {input.reference} "
        "--out-dir results/fem/figures > {log} 2>&1"


ALL_TARGETS += [
    "results/fem/summary.json",
    "results/fem/force_approach.csv",
    "results/fem/stiffness_reference.json",
    *FEM_CALIBRATION,
    *expand("results/fem/ltca_{torque}Nm.csv", torque=FEM_TORQUES),
    *[f"results/fem/figures/{name}.png" for name in FEM_FIGURES],
]

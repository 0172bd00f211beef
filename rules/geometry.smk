# Rules of the geometry stage. Paths and helpers: rules/common.smk.
#
# geometry_build writes the pair (pair.json, profiles, unloaded TE, polygons);
# geometry_figure reads only the `figure` subsection, so a figure-only change reruns the
# figure and nothing else.


rule geometry_build:
    input:
        code=code("geometry.__main__:build"),
    output:
        **GEOMETRY_OUTPUTS,
    params:
        p=cfg_params("geometry.__main__:build", "geometry"),
        out_dir=GEOM,
    group:
        "geometry"
    priority: priority("geometry_build")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/geometry_build.log",
    shell:
        "{PY:q} -m geometry build --params {params.p:q} --out-dir {params.out_dir:q} > {log:q} 2>&1"


rule geometry_figure:
    input:
        pair=GEOMETRY_OUTPUTS["pair"],
        code=code("geometry.__main__:figure"),
    output:
        report(
            f"{GEOM}/tooth_pair.png",
            category="Geometry",
            caption="../report/captions/geometry_tooth_pair.rst",
        ),
    params:
        p=cfg_params("geometry.__main__:figure", "geometry"),
    group:
        "geometry"
    priority: priority("geometry_figure")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/geometry_figure.log",
    shell:
        "{PY:q} -m geometry figure --params {params.p:q} --pair {input.pair:q} --out {output:q}"
        " > {log:q} 2>&1"


rule geometry_deviations:
    # the first batch of realizations of a set, one job (rules/common.smk, DEV_FIRST)
    input:
        pair=GEOMETRY_OUTPUTS["pair"],
        tables=dev_inputs,
        code=code("geometry.__main__:deviations"),
    output:
        [f"{DEV_DIR}/{{devset}}_r{k}.csv" for k in DEV_FIRST_KS],
    params:
        p=cfg_params("geometry.__main__:deviations", "geometry"),
        ks=" ".join(map(str, DEV_FIRST_KS)),
    priority: priority("geometry_deviations")
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        f"{RESULTS}/logs/geometry/deviations_{{devset}}_first.log",
    shell:
        "{PY:q} -m geometry deviations --params {params.p:q} --pair {input.pair:q} "
        "--devset {wildcards.devset} --realization {params.ks} --out {output:q}"
        " > {log:q} 2>&1"


if DEV_REST_KS:

    rule geometry_deviations_rest:
        # the default set's further realizations, one job
        input:
            pair=GEOMETRY_OUTPUTS["pair"],
            code=code("geometry.__main__:deviations"),
        output:
            [deviations_csv(DEV_SET, k) for k in DEV_REST_KS],
        params:
            p=cfg_params("geometry.__main__:deviations", "geometry"),
            ks=" ".join(map(str, DEV_REST_KS)),
        priority: priority("geometry_deviations_rest")
        threads: 1
        resources:
            mem_mb=500,
            runtime=5,
        log:
            f"{RESULTS}/logs/geometry/deviations_{DEV_SET}_rest.log",
        shell:
            "{PY:q} -m geometry deviations --params {params.p:q} --pair {input.pair:q} "
            f"--devset {DEV_SET} --realization {{params.ks}} --out {{output:q}}"
            " > {log:q} 2>&1"

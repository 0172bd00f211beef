# Rules of the geometry stage. Append final outputs to ALL_TARGETS.
#
# geometry_build writes the pair (pair.json, profiles, unloaded TE, polygons);
# geometry_figure reads only the `figure` subsection, so a figure-only change reruns the
# figure and nothing else.

GEOM = f"{RESULTS}/geometry"
GEOMETRY_OUTPUTS = {
    "pair": f"{GEOM}/pair.json",
    "profile_a": f"{GEOM}/profile_a.csv",
    "profile_b": f"{GEOM}/profile_b.csv",
    "unloaded_te": f"{GEOM}/unloaded_te.csv",
    "tooth_a": f"{GEOM}/tooth_a.wkt",
    "tooth_b": f"{GEOM}/tooth_b.wkt",
    "sector_a": f"{GEOM}/sector_a.wkt",
    "sector_b": f"{GEOM}/sector_b.wkt",
}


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
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/geometry_figure.log",
    shell:
        "{PY:q} -m geometry figure --params {params.p:q} --pair {input.pair:q} --out {output:q}"
        " > {log:q} 2>&1"


ALL_TARGETS.extend(list(GEOMETRY_OUTPUTS.values()) + [f"{GEOM}/tooth_pair.png"])

# Rules of the geometry stage (owned by that stage). Append final outputs to ALL_TARGETS.
#
# geometry_build writes the pair (pair.json, profiles, unloaded TE, polygons) from the
# geometry section without its `figure` subsection; geometry_figure gets only that
# subsection, so a figure-only change reruns the figure and nothing else. figure.py is
# kept out of the build's inputs for the same reason.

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
        src=[f for f in src("geometry") if not f.endswith("figure.py")],
    output:
        **GEOMETRY_OUTPUTS,
    params:
        p=lambda wc: as_json({k: v for k, v in config["geometry"].items() if k != "figure"}),
        out_dir=GEOM,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/geometry_build.log",
    shell:
        "{PY} -m geometry build --params {params.p:q} --out-dir {params.out_dir} > {log} 2>&1"


rule geometry_figure:
    input:
        pair=GEOMETRY_OUTPUTS["pair"],
        src=src("geometry"),
    output:
        report(
            f"{GEOM}/tooth_pair.png",
            category="Geometry",
            caption="../report/captions/geometry_tooth_pair.rst",
        ),
    params:
        p=lambda wc: as_json({"figure": config["geometry"]["figure"]}),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/geometry_figure.log",
    shell:
        "{PY} -m geometry figure --params {params.p:q} --pair {input.pair} --out {output} > {log} 2>&1"


ALL_TARGETS.extend(list(GEOMETRY_OUTPUTS.values()) + [f"{GEOM}/tooth_pair.png"])

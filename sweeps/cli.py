"""Command line of the sweeps stage: ``python -m sweeps {plan,point,collect} --help``.

``plan`` lists the points of every design of a config file (ids, overrides) after
validating each point's merged config; ``point`` runs one point through the
stages (``--params``: the point's merged config as JSON, sections geometry, fem,
dynamics); ``collect`` writes a design's summary.csv and figure.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import yaml

from pipeline import cli
from pipeline import config as cfg
from pipeline.config import ConfigError

#: Config keys each subcommand reads (pipeline/params.py). A point's --params is its own
#: merged config (base config plus the point's overrides), built by sweeps.design.
PARAMS = {
    "point": {
        "run": "_point",
        "keys": ["geometry", "-geometry.figure", "fem", "-fem.figures", "dynamics"],
        "runs": [
            "geometry.__main__:build",
            "fem.cli:condense",
            "fem.cli:sweep",
            "fem.cli:gather",
            "fem.cli:gauges",
            "fem.cli:summary",
            "fem.cli:force-approach",
            "dynamics.cli:steady",
        ],
    },
    "collect": {"run": "_collect", "keys": ["sweeps.designs"]},
    # the unknowns study (sweeps/study.py): --params is the point's merged config
    "study-fe": {
        "run": "_study_fe",
        "keys": ["geometry", "-geometry.figure", "-geometry.deviations", "fem", "-fem.figures"],
        "runs": ["geometry.__main__:build", "fem.cli:condense"],
    },
    "study-point": {
        "run": "_study_point",
        "keys": [
            "geometry",
            "-geometry.figure",
            "fem",
            "-fem.figures",
            "dynamics",
            "analysis.gauges",
            "analysis.uncertainty.modes",
            "analysis.uncertainty.deviation_realizations",
        ],
    },
}


def _point_params(text: str) -> dict[str, Any]:
    """``--params`` of ``point``: a mapping of config sections, validated in full."""
    if text.startswith("@"):
        data = yaml.safe_load(Path(text[1:]).read_text()) or {}
    else:
        data = json.loads(text)
    if not isinstance(data, dict):
        raise ConfigError(
            f"--params of 'sweeps point' must be a mapping, got {type(data).__name__}"
        )
    data = {k: v for k, v in data.items() if k != "sweeps"}
    return cfg.validate(data)


def _plan(args: argparse.Namespace) -> int:
    from sweeps.design import plan

    config = cfg.load(args.config)
    for name, design in plan(config).items():
        print(f"design {name}: {len(design.points)} points")
        for pid, p in design.points.items():
            print(f"  {pid}  {json.dumps(p.overrides)}")
    return 0


def _point(args: argparse.Namespace) -> int:
    from pipeline.atomic import write_json
    from sweeps.design import job_sections
    from sweeps.point import StageError, run_point

    config = _point_params(args.params)
    overrides = json.loads(args.overrides) if args.overrides else {}
    label = f"sweep {args.design}/{args.point}"
    out = Path(args.out)
    try:
        res = run_point(config, out.parent, args.dynamics, label)
    except StageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    record = {
        "design": args.design,
        "point": args.point,
        "overrides": overrides,
        **res,
        "config": job_sections(config, args.dynamics),
    }
    write_json(out, record)
    return 0


def _collect(args: argparse.Namespace) -> int:
    from sweeps.collect import collect

    section = cli.parse_params(args.params, "sweeps")
    designs = {d["name"]: d for d in section["designs"]}
    if args.design not in designs:
        raise ConfigError(f"design {args.design!r} is not in --params (has {sorted(designs)})")
    collect(designs[args.design], args.points, args.out_csv, args.out_png)
    return 0


def _study_fe(args: argparse.Namespace) -> int:
    import os

    from pipeline.atomic import write_json
    from sweeps.point import StageError
    from sweeps.study import run_fe

    config = _point_params(args.params)
    out = Path(args.out)
    # one BLAS thread in the stage processes, as the job declares (threaded BLAS on a
    # shared machine costs several times the CPU)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    try:
        files = run_fe(config, out.parent, f"unknowns {out.parent.name}")
    except StageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    write_json(out, {"files": files, "config": {k: config[k] for k in ("geometry", "fem")}})
    return 0


def _study_point(args: argparse.Namespace) -> int:
    from threadpoolctl import threadpool_limits

    from pipeline.atomic import write_json
    from sweeps.point import StageError
    from sweeps.study import run_outputs

    data = json.loads(Path(args.params[1:]).read_text() if args.params.startswith("@")
                      else args.params)  # fmt: skip
    analysis = data.pop("analysis")
    # the study's points vary the deviations' grade on purpose (sweeps.unknowns.study_base):
    # the ISO 6336 overlay's grade, which the config check holds equal to it, is no output here
    data["analysis"] = {"iso6336": {"grade_differs_from_deviations": True}}
    config = _point_params(json.dumps(data))
    config["analysis"] = analysis
    fe = json.loads(Path(args.fe).read_text())["files"]
    out = Path(args.out)
    try:
        # one BLAS thread, as the job declares: threaded BLAS made the harmonic balance
        # take 7x the CPU on the shared machine
        with threadpool_limits(1):
            res = run_outputs(config, fe, out.parent, f"unknowns {args.point}")
    except StageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    record = {"point": args.point, "overrides": json.loads(args.overrides), "fe": args.fe, **res}
    write_json(out, record)
    print(f"unknowns {args.point}: {json.dumps(res['timings_s'])}", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sweeps", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan", help="list every design's points (validates each point's config)")
    p.add_argument("--config", default="config.yaml", help="config file (default config.yaml)")
    p.set_defaults(func=_plan)
    q = sub.add_parser("point", help="run one point: geometry, fem (and dynamics) -> point.json")
    q.add_argument(
        "--params",
        required=True,
        help="the point's merged config (JSON or @FILE): sections geometry, fem (, dynamics)",
    )
    q.add_argument("--design", required=True, help="design name (stored in point.json)")
    q.add_argument("--point", required=True, help="point id (stored in point.json)")
    q.add_argument("--overrides", default=None, help="the point's overrides as JSON (stored)")
    q.add_argument("--dynamics", action="store_true", help="also run steady dynamics runs")
    q.add_argument("--out", required=True, help="point.json; stage outputs go beside it")
    q.set_defaults(func=_point)
    c = sub.add_parser("collect", help="summary.csv and summary.png of one design")
    cli.add_params_argument(c, "sweeps")
    c.add_argument("--design", required=True, help="design name")
    c.add_argument("--points", nargs="+", required=True, help="point.json files")
    c.add_argument("--out-csv", required=True)
    c.add_argument("--out-png", required=True)
    c.set_defaults(func=_collect)
    f = sub.add_parser("study-fe", help="unknowns study: one FE job (geometry, LTCA, gauges)")
    f.add_argument("--params", required=True, help="the point's merged config (JSON or @FILE)")
    f.add_argument("--out", required=True, help="fe.json; the stage outputs go beside it")
    f.set_defaults(func=_study_fe)
    s = sub.add_parser("study-point", help="unknowns study: the outputs of one point")
    s.add_argument("--params", required=True, help="merged dynamics (+ analysis) sections, JSON")
    s.add_argument("--fe", required=True, help="the fe.json of the point's FE job")
    s.add_argument("--point", required=True, help="point id (stored in point.json)")
    s.add_argument("--overrides", required=True, help="the point's unknowns as JSON (stored)")
    s.add_argument("--out", required=True, help="point.json; run outputs go beside it")
    s.set_defaults(func=_study_point)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

"""Command line of the geometry stage: ``python -m geometry {build,figure} --help``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pipeline.process import exit_now, start_stage

if __name__ == "__main__":
    # before the commands' modules load (the package has loaded NumPy already: its BLAS
    # thread count comes from the workflow)
    start_stage()

from pipeline import cli, params  # noqa: E402
from pipeline.config import ConfigError  # noqa: E402

#: Config keys each subcommand reads; the rules pass exactly these (pipeline/params.py).
PARAMS = {
    "build": {"run": "_build", "keys": ["geometry", "-geometry.figure", "-geometry.deviations"]},
    "figure": {"run": "_figure", "keys": ["geometry.figure"]},
    "deviations": {
        "run": "_deviations",
        "keys": ["geometry.deviations.seed", "geometry.deviations.table"],
    },
}


def _build(args: argparse.Namespace) -> int:
    from geometry.gear import build_pair, strip_figure
    from geometry.outputs import write_all

    geo = strip_figure(params.parse(args.params, "geometry.__main__:build", "geometry"))
    summary = write_all(build_pair(geo), args.out_dir)
    print(
        f"geometry: base radius {summary['base_radius_mm']:.4f} mm, contact ratio "
        f"{summary['transverse_contact_ratio']:.4f}, e0 peak-to-peak "
        f"{summary['unloaded_te']['peak_to_peak_um']:.3f} um -> {args.out_dir}",
        file=sys.stderr,
    )
    return 0


def _figure(args: argparse.Namespace) -> int:
    from geometry.figure import tooth_pair_figure
    from geometry.gear import pair_from_json
    from pipeline.atomic import savefig

    fig_params = params.parse(args.params, "geometry.__main__:figure", "geometry")["figure"]
    fig = tooth_pair_figure(pair_from_json(args.pair), fig_params)
    for out in args.out:
        savefig(fig, out, dpi=fig_params["dpi"])
    return 0


def _deviations(args: argparse.Namespace) -> int:
    from formats import deviations as deviations_file
    from formats.table import ContractError
    from geometry.deviations import realize
    from geometry.gear import pair_from_json

    if len(args.realization) != len(args.out):
        raise ConfigError(
            f"{len(args.realization)} --realization numbers but {len(args.out)} --out files:"
            " give one file per realization, in the same order"
        )
    dev = params.parse(args.params, "geometry.__main__:deviations", "geometry")["deviations"]
    pair = pair_from_json(args.pair)
    sets = []
    for k in args.realization:  # every set drawn (and checked) before any file is written
        try:
            sets.append(realize(pair, dev, args.devset, k))
        except (ValueError, ContractError) as exc:
            raise ConfigError(str(exc)) from None
    for k, out, devs in zip(args.realization, args.out, sets, strict=True):
        deviations_file.write(out, devs)
        for g in ("a", "b"):
            d = devs[g]
            print(
                f"{args.devset} r{k} gear {g}: max single pitch "
                f"{abs(d.single_pitch_m).max() * 1e6:.2f} um, cumulative "
                f"{d.cumulative_pitch_m * 1e6:.2f} um, run-out {2 * d.eccentricity_m * 1e6:.2f} um",
                file=sys.stderr,
            )
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m geometry", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("build", help="write pair.json, profiles, unloaded TE and polygons")
    cli.add_params_argument(p, "geometry")
    p.add_argument("--out-dir", type=Path, default=Path("results/geometry"), help="output folder")
    p.set_defaults(func=_build)
    f = sub.add_parser(
        "figure",
        help="tooth pair with the relief magnified; --params takes the geometry section "
        "(only its 'figure' subsection is used)",
    )
    cli.add_params_argument(f, "geometry")
    f.add_argument(
        "--pair", type=Path, default=Path("results/geometry/pair.json"), help="pair.json"
    )
    f.add_argument(
        "--out", type=Path, nargs="+", required=True, help="figure file(s): .png/.svg/.pdf"
    )
    f.set_defaults(func=_figure)
    d = sub.add_parser(
        "deviations",
        help="tooth deviations of both gears: a draw within an ISO 1328-1 class or the measured "
        "tables",
    )
    cli.add_params_argument(d, "geometry")
    d.add_argument(
        "--pair", type=Path, default=Path("results/geometry/pair.json"), help="pair.json"
    )
    d.add_argument("--devset", required=True, help="grade1 .. grade11, or measured")
    d.add_argument(
        "--realization", type=int, nargs="+", required=True, help="realization(s), from 1"
    )
    d.add_argument(
        "--out", type=Path, nargs="+", required=True, help="deviation table CSV per realization"
    )
    d.set_defaults(func=_deviations)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    exit_now(main())

"""The unknowns study's analysis: ``python -m report.unknowns_cli study --help``.

Reads the study's point.json files (sweeps/study.py), then writes into ``--out-dir``:
``morris.csv`` (screening on the model runs), ``surrogate_validation.csv`` (held-out
error), ``sobol.csv`` (on the surrogate), ``identified.csv``, ``posterior.csv`` (draws),
``correlations.csv``, ``predictions.csv``, ``prediction_curve.csv``, ``study.json``,
``summary.md`` (its section of the summary), ``sensitivity.png`` and
``identification.png``. Every file is written atomically, the JSON last.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from pipeline.process import exit_now, start_stage

if __name__ == "__main__":
    start_stage()  # before NumPy and the study's modules load

import numpy as np  # noqa: E402

#: Config keys each subcommand reads (pipeline/params.py).
PARAMS = {
    "study": {
        "run": "cmd_study",
        "keys": [
            "analysis.unknowns",
            "analysis.uncertainty",
            "analysis.measurements",
            "dynamics.steady.mesh_frequencies_Hz",
        ],
    },
}


def _load(paths: list[str], unknowns) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """Inputs u (n, k), scalar outputs and K_V curves of point.json files, in order."""
    recs = [json.loads(Path(p).read_text()) for p in paths]
    if not recs:
        return np.empty((0, len(unknowns))), {}, np.empty((0, 0))
    u = np.array([[x.quantile(r["overrides"][x.key]) for x in unknowns] for r in recs])
    names = list(recs[0]["outputs"])
    y = {n: np.array([r["outputs"][n] for r in recs]) for n in names}
    curve = np.array([r["curve"]["kv"] for r in recs])
    return u, y, curve


def _frequency_axis(path: str) -> np.ndarray:
    return np.asarray(json.loads(Path(path).read_text())["curve"]["mesh_frequency_Hz"])


def cmd_study(args) -> int:
    from pipeline.config import ConfigError
    from pipeline.params import parse
    from report import unknowns_figures, unknowns_summary
    from report.surrogate import one_thread
    from report.unknowns_study import run_study
    from sweeps.unknowns import parse_unknowns

    t0 = time.perf_counter()
    a = parse(args.params, "report.unknowns_cli:study", "analysis")
    steady = parse(args.dynamics_params, "report.unknowns_cli:study", "dynamics")["steady"]
    unknowns = parse_unknowns(a["unknowns"])
    data = {d: _load(getattr(args, d), unknowns) for d in ("morris", "train", "holdout")}
    names = list(data["morris"][1])
    for m in a["measurements"]:
        if m["output"] not in names:
            raise ConfigError(
                f"config key analysis.measurements: output {m['output']!r} is not an output "
                f"of the study (outputs: {', '.join(names)}; K_V outputs exist at the "
                f"dynamics.steady.mesh_frequencies_Hz {steady['mesh_frequencies_Hz']})"
            )
    freq = _frequency_axis(args.morris[0])
    nominal = {x.key: v for x, v in zip(unknowns, args_nominal(args, unknowns), strict=True)}
    with one_thread():
        study = run_study(unknowns, data, freq, a["uncertainty"], a["measurements"], nominal,
                          Path(args.out_dir))  # fmt: skip
    out = Path(args.out_dir)
    unknowns_figures.sensitivity_figure(study, out / "sensitivity.png")
    unknowns_figures.identification_figure(study, out / "identification.png")
    from pipeline.atomic import write_json, write_text

    write_text(out / "summary.md", "\n".join(unknowns_summary.section(study)) + "\n")
    study["wall_s"] = time.perf_counter() - t0
    write_json(out / "study.json", _finite(study))
    print(f"unknowns study analysed in {study['wall_s']:.1f} s -> {out}", file=sys.stderr)
    return 0


def _finite(x):
    """``x`` with every NaN or infinity replaced by None (JSON has neither); e.g. the
    relative error of an output the held-out runs do not vary."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def args_nominal(args, unknowns) -> list[float]:
    """The config's own value of each unknown (``--nominal`` JSON: key -> value)."""
    nominal = json.loads(args.nominal)
    return [float(nominal[x.key]) if nominal.get(x.key) is not None else x.value(0.5)
            for x in unknowns]  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    from pipeline.cli import add_params_argument
    from pipeline.config import ConfigError

    parser = argparse.ArgumentParser(prog="python -m report.unknowns_cli", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    q = sub.add_parser("study", help="Morris, surrogate, Sobol and identification of the study")
    add_params_argument(q, "analysis")
    q.add_argument("--dynamics-params", required=True, help="the dynamics section (JSON)")
    q.add_argument("--nominal", required=True, help="JSON: unknown key -> the config's value")
    for d in ("morris", "train", "holdout"):
        # no training runs is allowed (analysis.uncertainty.train_points: 0)
        q.add_argument(f"--{d}", nargs="*" if d == "train" else "+", required=True,
                       help=f"point.json files of {d}")  # fmt: skip
    q.add_argument("--out-dir", required=True)
    q.set_defaults(func=cmd_study)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    exit_now(main())

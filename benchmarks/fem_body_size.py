"""Benchmark: mesh stiffness against the size of the FE gear body (convergence in body size).

For free-cut sectors of 5, 9, 15 and 28 teeth (half the gear) and the whole
gear (``fem.body``), at the nominal torque of the default config:

- the single-pair stiffness at the pitch point, no tip relief, friction 0;
- the secant midrange stiffness over a mesh cycle with the config's relief and
  friction (``--positions`` phases).

Writes a CSV and a figure (stiffness against body size). Each body is meshed,
factorised and condensed once; the relief changes only the gaps, so the two
stiffnesses reuse one condensed model (saved and reloaded with each relief).

Usage::

    .venv/bin/python benchmarks/fem_body_size.py [--out-dir results/benchmarks] [--positions 32]
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as python -m fem does (before numpy loads)

from fem.gears import FemSettings, build_model  # noqa: E402
from fem.store import load_model, save_model  # noqa: E402
from fem.sweep import phases, run_positions, single_pair_stiffness, stiffness_stats  # noqa: E402
from geometry.gear import pair_from_params  # noqa: E402
from pipeline.config import section_defaults  # noqa: E402


def _pair(geo: dict, v_max_um: float | None):
    geo = copy.deepcopy(geo)
    if v_max_um is not None:
        for g in ("gear_a", "gear_b"):
            geo.setdefault(g, {}).setdefault("relief", {})["v_max_um"] = v_max_um
    return pair_from_params(geo)


def body_stiffness(
    geo: dict, fem: dict, body: str, n_teeth: int | None, positions: int, workdir: str
) -> dict:
    """Single-pair (pitch, no relief, friction 0) and midrange stiffness of one body, MN/m."""
    fem = copy.deepcopy(fem)
    fem["body"] = body

    def pair_of(v_max_um):
        pair = _pair(geo, v_max_um)
        if n_teeth is not None:  # through the API: the config key stops at 15 teeth
            pair.params["sector_teeth"] = n_teeth
        return pair

    st = FemSettings.from_config(fem)
    t0 = time.perf_counter()
    model = build_model(pair_of(0.0), st)
    t_build = time.perf_counter() - t0
    path = str(Path(workdir) / f"{body}_{n_teeth}.npz")
    save_model(model, path)
    torque = fem["nominal_torque_Nm"]
    st0 = copy.deepcopy(st)
    st0.friction = 0.0
    k1, loaded = single_pair_stiffness(load_model(path, pair_of(0.0), st0), torque)
    relieved = load_model(path, pair_of(None), st)
    res = run_positions(relieved, torque, phases(positions), progress=False)
    mid = stiffness_stats(res, relieved.rb)
    return {
        "body": body,
        "teeth": n_teeth if n_teeth is not None else relieved.pair.a.teeth,
        "dofs_per_body": model.timings["dofs_a"],
        "build_s": t_build,
        "k_single_pitch_MN_per_m": k1 / 1e6,
        "loaded_pairs": loaded,
        "k_midrange_MN_per_m": mid["k_midrange_MN_per_m"],
        "k_min_MN_per_m": mid["k_min_MN_per_m"],
        "k_max_MN_per_m": mid["k_max_MN_per_m"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default="results/benchmarks")
    ap.add_argument("--positions", type=int, default=32)
    ap.add_argument("--sectors", type=int, nargs="*", default=[5, 9, 15, 28])
    args = ap.parse_args()
    fem, geo = section_defaults("fem"), {}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sectors:
            rows.append(body_stiffness(geo, fem, "sector", n, args.positions, tmp))
            print(rows[-1], flush=True)
        rows.append(body_stiffness(geo, fem, "whole", None, args.positions, tmp))
        print(rows[-1], flush=True)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cols = list(rows[0])
    text = ",".join(cols) + "\n"
    for r in rows:
        text += ",".join(f"{r[c]:.6g}" if isinstance(r[c], float) else str(r[c]) for c in cols)
        text += "\n"
    (out / "fem_body_size.csv").write_text(text)
    whole = rows[-1]
    print(f"\n{'body':>10s} {'teeth':>5s} {'DOFs':>7s} {'single':>8s} {'midrange':>9s}  (MN/m)")
    for r in rows:
        print(
            f"{r['body']:>10s} {r['teeth']:5d} {r['dofs_per_body']:7d} "
            f"{r['k_single_pitch_MN_per_m']:8.2f} {r['k_midrange_MN_per_m']:9.2f}  "
            f"({r['k_single_pitch_MN_per_m'] / whole['k_single_pitch_MN_per_m'] - 1:+.1%}, "
            f"{r['k_midrange_MN_per_m'] / whole['k_midrange_MN_per_m'] - 1:+.1%} vs whole)"
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    z = whole["teeth"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    x = [r["teeth"] for r in rows]
    for key, lab, mk in (
        ("k_single_pitch_MN_per_m", "single pair at the pitch point (no relief, friction 0)", "o"),
        ("k_midrange_MN_per_m", "secant midrange (config relief and friction)", "s"),
    ):
        ax.plot(x[:-1], [r[key] for r in rows[:-1]], mk + "-", label=f"sector: {lab}")
        ax.axhline(whole[key], color=ax.lines[-1].get_color(), ls="--", lw=1)
        ax.plot([z], [whole[key]], mk, ms=10, mfc="none", color=ax.lines[-1].get_color())
    ax.set_xlabel(f"teeth in the FE body (sector; {z} = whole gear, dashed)")
    ax.set_ylabel(f"mesh stiffness at {fem['nominal_torque_Nm']:g} N m (MN/m)")
    ax.set_title("Mesh stiffness against FE body size")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "fem_body_size.png", dpi=150)
    print(f"wrote {out / 'fem_body_size.csv'} and {out / 'fem_body_size.png'}")


if __name__ == "__main__":
    main()

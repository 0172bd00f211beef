"""Benchmark: the loaded mesh table over a turn with tooth deviations (``python -m fem turn``),
this tree's batched solver against the row-by-row solver of a baseline commit, in the same
process.

Loads a condensed model (``--model``, default ``results/fem/compliance.npz`` with
``results/geometry/pair.json``), then times ``--repeats`` rounds of: the baseline's
``fem/turn.py`` (read from ``git show {baseline}:fem/turn.py``; every mesh period of every
phase solved alone, three contact solves a row) on realization 1 of class ``--grade``, and
this tree's :func:`fem.turn.turn_tables` on realizations 1..``--realizations`` in one call
(the periods of a phase and the realizations solved as one batch, the tangent from the
converged active set where it holds over +-1 %). Prints the medians, the time per
realization of each and their ratio, whether the tables agree, and how often the active
set changes within +-1 % of the torque (there the tangent is the difference quotient of
two more solves; by how much the set's own tangent differs from it).

Usage::

    .venv/bin/python benchmarks/turn_table.py [--repeats 3] [--realizations 5] [--baseline 7b15490]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as python -m fem does (before numpy loads)

import numpy as np  # noqa: E402

from fem.gears import FemSettings  # noqa: E402
from fem.store import load_model  # noqa: E402
from fem.turn import turn_tables  # noqa: E402
from geometry.deviations import realize  # noqa: E402
from geometry.gear import pair_from_json  # noqa: E402
from pipeline.config import section_defaults  # noqa: E402


def baseline_module(commit: str):
    """``fem/turn.py`` of ``commit`` as a module (it imports this tree's fem.gears)."""
    text = subprocess.run(
        ["git", "show", f"{commit}:fem/turn.py"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    path = Path(tempfile.mkdtemp(prefix="turn-base-")) / "turn_baseline.py"
    path.write_bytes(text)
    spec = importlib.util.spec_from_file_location("turn_baseline", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="results/fem/compliance.npz")
    ap.add_argument("--pair", default="results/geometry/pair.json")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--grade", type=int, default=5)
    ap.add_argument("--realizations", type=int, default=5)
    ap.add_argument("--baseline", default="7b15490", help="commit of the row-by-row solver")
    a = ap.parse_args()
    old = baseline_module(a.baseline)
    fem = section_defaults("fem")
    pair = pair_from_json(a.pair)
    model = load_model(a.model, pair, FemSettings.from_config(fem))
    n_pos, torque = fem["positions_per_period"], fem["nominal_torque_Nm"]
    step = fem["contact"]["tangent_rel_step"]
    dev = section_defaults("geometry")["deviations"]
    devs = [realize(pair, dev, f"grade{a.grade}", k) for k in range(1, a.realizations + 1)]
    t_old, t_new = [], []
    for _ in range(a.repeats):
        t = time.process_time()
        ref = old.turn_table(model, devs[0], torque, n_pos, step, progress=False)
        t_old.append(time.process_time() - t)
        diag: dict = {}
        t = time.process_time()
        new = turn_tables(model, devs, torque, n_pos, step, progress=False, diagnostics=diag)
        t_new.append(time.process_time() - t)
    m_old, m_new = statistics.median(t_old), statistics.median(t_new)
    per_new = m_new / a.realizations
    print(f"CPU s, medians of {a.repeats}; {n_pos} phases x 56 mesh periods per table")
    print(f"baseline {a.baseline}, one realization: {m_old:.2f} s")
    print(
        f"this tree, {a.realizations} realizations in one call: {m_new:.2f} s "
        f"({per_new:.2f} s per realization, set-up of the phases included)"
    )
    print(f"time per realization, this tree / baseline: {per_new / m_old:.3f}")
    same = all(np.array_equal(np.asarray(ref[c]), np.asarray(new[0][c])) for c in ref)
    print(f"tables of realization 1 identical to the digit: {same}")
    holds, klin, kq = diag["set_holds"], diag["k_linear"], diag["k_tangent"]
    rel = np.abs(klin / kq - 1.0)
    print(
        f"active set changes within +-{step:.0%} of the torque in {np.mean(~holds):.1%} of "
        f"{holds.size} rows; there the set's own tangent differs from the quotient by "
        f"median {np.median(rel[~holds]):.2%}, 95 % {np.percentile(rel[~holds], 95):.1%}, "
        f"max {rel[~holds].max():.1%}; elsewhere by at most {rel[holds].max():.0e}"
    )
    print(f"active-set iterations per row: mean {diag['iterations'].mean():.2f}")


if __name__ == "__main__":
    main()

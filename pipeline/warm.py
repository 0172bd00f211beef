"""Warm the integrator's numba caches (``make setup`` runs this once per clone).

The integrator's kernels are compiled with ``cache=True``: the first job after a fresh
clone (or an edit of their source) compiles them, and every job running at the same time
compiles them too. This runs one short survey of each mesh model and one short steady run
on the synthetic mesh tables (no FE needed), so the workflow's jobs only load the cache.

    python -m pipeline.warm
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pipeline import params

ROOT = params.ROOT


def _dynamics_params(cid: str) -> dict:
    from pipeline.config import section_defaults

    return params.select({"dynamics": section_defaults("dynamics")}, params.command(cid).keys)[
        "dynamics"
    ]


def main() -> int:
    """Run the warm-up jobs; print what each took."""
    from dynamics.meshtable import write_synthetic_tables

    py = sys.executable
    with tempfile.TemporaryDirectory(prefix="gear-rig-warm-") as tmp:
        out = Path(tmp)
        ltca, fa = write_synthetic_tables(out)
        subprocess.run(
            [py, "-m", "geometry", "build", "--out-dir", str(out / "geometry")],
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
        common = ["--ltca", str(ltca), "--force-approach", str(fa), "--no-progress",
                  "--geometry", str(out / "geometry" / "pair.json"),
                  "--rig", str(ROOT / "data" / "rig_table4.yaml")]  # fmt: skip
        runs = []
        for model in ("linear", "nonlinear"):
            p = _dynamics_params("dynamics.cli:survey")
            p["mesh_model"] = model
            p["survey"].update(mesh_frequency_start_Hz=6000, mesh_frequency_end_Hz=6500)
            p["survey"]["ramp_duration_s"] = 0.02
            runs.append([py, "-m", "dynamics", "survey", "--params", json.dumps(p), *common,
                         "--case", model, "--out-h5", str(out / f"s_{model}.h5"),
                         "--out-kv", str(out / f"kv_{model}.csv")])  # fmt: skip
        p = _dynamics_params("dynamics.cli:steady")
        p["steady"].update(transient_s=0.005, record_s=0.002)
        runs.append([py, "-m", "dynamics", "steady", "--params", json.dumps(p), *common,
                     "--frequency-Hz", "6533", "--out-json", str(out / "steady.json"),
                     "--out-h5", str(out / "steady.h5")])  # fmt: skip
        for cmd in runs:
            t = time.perf_counter()
            subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
            print(f"warm: dynamics {cmd[3]} {time.perf_counter() - t:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

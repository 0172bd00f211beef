"""Inject each of the five known bugs into a scratch copy of the tree, one at a time,
run the test written for it and report whether it failed (it must).

Usage: python mutation/inject_known_bugs.py SCRATCH_DIR  (a copy of the repository)
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

BUGS = [
    (
        "gauge strain radial instead of hoop",
        "fem/elastic.py",
        "et = np.array([-dy_ / r, dx_ / r])",
        "et = np.array([dx_ / r, dy_ / r])",
        "test_hoop_strain_functional or test_gauge_signal",
    ),
    (
        "FE summary with the pitch radius",
        "fem/summary.py",
        "rb = pair.b.base_radius_m",
        "rb = pair.b.pitch_radius_m",
        "test_fem_summary",
    ),
    (
        "half backlash passed as the full backlash",
        "dynamics/setup.py",
        "        0.5 * backlash,\n        zeta,",
        "        backlash,\n        zeta,",
        "backlash",
    ),
    (
        "mesh-phase ramp term alpha t^2",
        "dynamics/equations.py",
        "return fv[F_XI0] + t * (fv[F_F0] + 0.5 * fv[F_ALPHA] * t)",
        "return fv[F_XI0] + t * (fv[F_F0] + fv[F_ALPHA] * t)",
        "ramp",
    ),
    (
        "H2 in place of H1",
        "report/frf.py",
        "h1 = sxy / sxx",
        "h1 = syy / np.conj(sxy)",
        "test_frf_is_h1",
    ),
]


def main(root: str, tests: list[str]) -> int:
    root_p = Path(root)
    bad = 0
    for name, rel, old, new, key in BUGS:
        path = root_p / rel
        src = path.read_text()
        if src.count(old) != 1:
            print(f"{name}: pattern not found once in {rel}")
            bad += 1
            continue
        path.write_text(src.replace(old, new))
        try:
            env = dict(os.environ, PYTHONPATH=str(root_p), NUMBA_CACHE_DIR=tempfile.mkdtemp())
            r = subprocess.run(
                [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-k", key]
                + tests,
                cwd=root_p,
                env=env,
                capture_output=True,
                text=True,
            )
        finally:
            path.write_text(src)
        tail = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr[-300:]
        verdict = "KILLED" if r.returncode == 1 else "SURVIVED"
        bad += verdict != "KILLED"
        print(f"{verdict:8s} {name} ({rel}): {tail}")
    return bad


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:] or ["tests/test_physics_kills.py"]))

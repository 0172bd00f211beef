"""Example: one steady-state run of the rig and its K_V, checked by harmonic balance.

Writes a synthetic mesh table (a smooth stiffness and transmission-error ripple
in the FE stage's format), runs the rig at a constant mesh frequency of
2000 Hz with the linear mesh law, discards the transient and prints the dynamic
overload factor K_V = peak mesh force / (M / r_b), beside the periodic steady
state that harmonic balance finds without any time stepping. Run from the
repository root:

    python docs/examples/steady_run.py
"""

import json
import tempfile
from pathlib import Path

import numpy as np

from dynamics import runs
from dynamics.harmonic import periodic_response
from dynamics.meshtable import write_synthetic_tables
from pipeline.config import section_defaults

ROOT = Path(__file__).resolve().parents[2]
F_MESH = 2000.0

with tempfile.TemporaryDirectory() as tmp:
    ltca, _ = write_synthetic_tables(tmp, lste_ripple_m=3e-6)
    pair = Path(tmp) / "pair.json"
    pair.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    p = section_defaults("dynamics")
    p["steady"].update(transient_s=0.3, record_s=0.05)
    rig = str(ROOT / "data" / "rig_table4.yaml")
    res = runs.steady(p, str(ltca), None, str(pair), rig, F_MESH, progress=False)
    F0 = res.setup.model.static_force_N
    kv_run = float(np.max(res.solution.mesh_force_N) / F0)
    setup = runs.prepare(p, str(ltca), None, str(pair), rig, F_MESH, 0.0, F_MESH, 1e-6)
    pr = periodic_response(setup.model, F_MESH, n_harmonics=100)
    t = np.linspace(0.0, 1.0 / F_MESH, 2001)
    kv_hb = float(np.max(pr.mesh_force(t)) / setup.model.static_force_N)

print(f"mesh_frequency_Hz = {F_MESH:g}")
print(f"static_force_N = {F0:.1f}")
print(f"kv_time_integration = {kv_run:.4f}")
print(f"kv_harmonic_balance = {kv_hb:.4f}")

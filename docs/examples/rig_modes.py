"""Example: the 17 natural frequencies of the rig from its data file.

Loads ``data/rig_table4.yaml``, sets the test mesh to the paper's 30.8 MN/m and
prints every free-free natural frequency beside the published one, and which
modes carry test-mesh strain energy. Run from the repository root:

    python docs/examples/rig_modes.py
"""

from pathlib import Path

import numpy as np
import yaml

from dynamics.modal import modal_analysis
from dynamics.rig import load_rig

ROOT = Path(__file__).resolve().parents[2]

rig = load_rig(ROOT / "data" / "rig_table4.yaml")
res = modal_analysis(rig, 30.8e6)
published = yaml.safe_load((ROOT / "data" / "published_results.yaml").read_text())
ref = np.asarray(published["natural_frequencies_computed_Hz"]["modes"], dtype=float)

print("mode  computed_Hz  published_Hz  share_of_mesh_energy")
for j, (f, fp, s) in enumerate(zip(res.frequencies_hz, ref, res.mesh_energy_fraction, strict=True)):
    print(f"{j + 1:4d}  {f:11.1f}  {fp:12.0f}  {s:8.3f}")
rel = np.abs(res.frequencies_hz[1:] - ref[1:]) / ref[1:]
print(f"max_relative_deviation = {rel.max():.4f}")
sensitive = np.nonzero(res.mesh_energy_fraction > 1e-3)[0] + 1
print(f"mesh_sensitive_modes = {' '.join(str(j) for j in sensitive)}")

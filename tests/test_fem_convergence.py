"""Mesh convergence of the secant midrange mesh stiffness (default vs refined mesh)."""

from __future__ import annotations

import pytest

from fem.gears import FemSettings, build_model
from fem.sweep import gauge_signal, phases, run_positions, stiffness_stats
from geometry.gear import pair_from_params


def test_midrange_stiffness_converged():
    """Default (0.125 mm) vs refined (0.0625 mm) flank mesh: midrange changes < 1 %.

    Measured: 30.93 vs 30.95 MN/m (0.07 %) with v_max = 90 um, 32 positions; the gauge
    peak-to-peak 445 vs 434 microstrain (2.4 %).
    """
    relief = {"relief": {"v_max_um": 90.0}}
    pair = pair_from_params({"gear_a": relief, "gear_b": relief})
    k = []
    for h in (0.125e-3, 0.0625e-3):
        model = build_model(pair, FemSettings(h_contact_m=h))
        res = run_positions(model, 150.0, phases(32), progress=False)
        st = stiffness_stats(res, model.rb)
        sig = gauge_signal(res, pair.a.teeth, 1)[1][:, 0]
        st["gauge_pp"] = float(sig.max() - sig.min())
        k.append(st)
    assert k[1]["k_midrange_MN_per_m"] == pytest.approx(k[0]["k_midrange_MN_per_m"], rel=0.01)
    assert k[1]["k_min_MN_per_m"] == pytest.approx(k[0]["k_min_MN_per_m"], rel=0.01)
    assert k[1]["k_max_MN_per_m"] == pytest.approx(k[0]["k_max_MN_per_m"], rel=0.01)
    # the gauge reading (a steep strain gradient in the fillet) converges more slowly
    assert k[1]["gauge_pp"] == pytest.approx(k[0]["gauge_pp"], rel=0.05)

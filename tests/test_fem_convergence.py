"""Convergence of the mesh stiffness: element size (default vs refined mesh) and body size
(the default whole gear vs the largest sector, half the gear)."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from fem.gears import FemSettings, build_model
from fem.store import load_model, save_model
from fem.sweep import (
    gauge_signal,
    phases,
    run_positions,
    single_pair_stiffness,
    stiffness_stats,
)
from geometry.gear import pair_from_params


def test_midrange_stiffness_converged():
    """Default (0.125 mm) vs refined (0.0625 mm) flank mesh: midrange changes < 1 %.

    Measured (sector body): 30.93 vs 30.95 MN/m (0.07 %) with v_max = 90 um, 32
    positions; the gauge peak-to-peak 445 vs 434 microstrain (2.4 %).
    """
    relief = {"relief": {"v_max_um": 90.0}}
    pair = pair_from_params({"gear_a": relief, "gear_b": relief, "sector_teeth": 5})
    k = []
    for h in (0.125e-3, 0.0625e-3):
        model = build_model(pair, FemSettings(h_contact_m=h, body="sector"))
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


def _stiffness(body: str, n_teeth: int | None, tmp: Path) -> tuple[float, float]:
    """(single pair at the pitch point: no relief, friction 0; secant midrange), N/m."""

    def pair_of(v_max_um: float):
        r = {"relief": {"v_max_um": v_max_um}}
        pair = pair_from_params({"gear_a": r, "gear_b": r})
        if n_teeth is not None:  # half the gear: beyond the config key's range
            pair.params["sector_teeth"] = n_teeth
        return pair

    st = FemSettings(h_contact_m=0.25e-3, body=body)
    path = tmp / f"{body}.npz"
    save_model(build_model(pair_of(0.0), st), path)
    st0 = FemSettings(h_contact_m=0.25e-3, body=body, friction=0.0)
    k1, loaded = single_pair_stiffness(load_model(path, pair_of(0.0), st0), 150.0)
    assert loaded == 1
    model = load_model(path, pair_of(30.0), st)
    res = run_positions(model, 150.0, phases(16), progress=False)
    return k1, stiffness_stats(res, model.rb)["k_midrange_MN_per_m"] * 1e6


def test_stiffness_converged_in_body_size():
    """The whole gear (default body) against half of it: single-pair and midrange < 1 %.

    A sector of half the gear still has free radial cuts; if the default body
    were not converged in size, removing half of it would show. Measured
    (0.25 mm flank mesh, 16 positions, v_max 30 um): single pair 56.9 (half)
    vs 57.0 MN/m (whole), midrange within 0.2 %. The 5-tooth sector, by
    contrast, is 39 % softer (34.9 MN/m). Runtime ~25 s.
    """
    with tempfile.TemporaryDirectory() as tmp:
        half = _stiffness("sector", 28, Path(tmp))
        whole = _stiffness("whole", None, Path(tmp))
        sector5 = _stiffness("sector", 5, Path(tmp))
    assert half[0] == pytest.approx(whole[0], rel=0.01)
    assert half[1] == pytest.approx(whole[1], rel=0.01)
    # the test can tell: the paper's 5-tooth sector is far outside the band
    assert sector5[0] < 0.8 * whole[0]

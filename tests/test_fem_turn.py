"""The loaded contact over the hunting period with tooth deviations (fem/turn.py).

A coarse 5-tooth sector model (0.35 mm on the flanks, ~6 s to build) keeps these fast:
the checks compare two treatments of the same FE contact, which do not depend on the
mesh size or the body.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fem.gears import FemSettings, build_model, setup_position, solve_position
from fem.sweep import ltca_table, phases, run_positions
from fem.turn import turn_table, turn_tables
from formats import table, turn_law
from geometry.deviations import GearDeviations
from geometry.gear import pair_from_params
from geometry.rack import rotate

POSITIONS = 4
TORQUE = 150.0


@pytest.fixture(scope="module")
def model():
    pair = pair_from_params({})
    return build_model(pair, FemSettings(h_contact_m=0.35e-3, h_coarse_m=3e-3, body="sector"))


def _zero(model):
    return {g: GearDeviations.zero(model.pair.gear(g).teeth) for g in ("a", "b")}


def test_zero_deviations_tile_the_nominal_table_exactly(model, tmp_path):
    """Every row of the turn table equals the nominal sweep's row at its phase, to the digit
    the nominal table holds; the span is lcm(z_a, z_b) = 56 mesh periods."""
    cols = turn_table(model, _zero(model), TORQUE, POSITIONS, progress=False)
    out = tmp_path / turn_law.name(TORQUE, 1)
    turn_law.write(out, cols)
    turn = turn_law.read(out, n_periods=56)
    res = run_positions(model, TORQUE, phases(POSITIONS), progress=False)
    nom_csv = tmp_path / "ltca_150Nm.csv"
    nom_csv.write_text(ltca_table(res, model.rb))
    nom = table.read(nom_csv)
    n = 56
    assert turn["mesh_phase"].size == n * POSITIONS
    for c in ("lste_um", "e0_um", "k_secant_N_per_m", "k_tangent_N_per_m", "pairs_in_contact"):
        assert np.array_equal(turn[c], np.tile(nom[c], n)), c
    for i, j in enumerate(model.pairs):
        assert np.array_equal(
            turn[turn_law.load_share_column(i + 1)], np.tile(nom[f"load_share_pair_{j}"], n)
        )
    assert np.allclose(turn["mesh_phase"] % 1.0, np.tile(nom["mesh_phase"], n))
    # pair 1 of the share columns is FE pair -1: the tooth that entered one period earlier
    assert turn["tooth_a"][0] == 55 and turn["tooth_a"][POSITIONS] == 0


class _Moved:
    """A flank of gear a turned by ``angle`` (rad, counter-clockwise) about a's axis."""

    def __init__(self, surface, angle):
        self._s, self._angle = surface, angle

    def __getattr__(self, name):
        return getattr(self._s, name)

    def point(self, s):
        return rotate(self._s.point(s).T, self._angle).T

    def normal(self, s):
        return rotate(self._s.normal(s).T, self._angle).T

    def tangent(self, s):
        return rotate(self._s.tangent(s).T, self._angle).T


def _moved_solve(model, xi, angles):
    """The FE contact at ``xi`` with gear a's flank of FE pair j turned by ``angles[j]``:
    the gaps come from the exact intersection of the turned flank with gear b's."""
    grids = model.comp["a"].grids
    saved = [g.surface for g in grids]
    try:
        for gi, j in enumerate(model.pairs):
            grids[gi].surface = _Moved(saved[gi], angles[j])
        prob = setup_position(model, xi)
    finally:
        for g, s in zip(grids, saved, strict=True):
            g.surface = s
    return solve_position(model, prob, TORQUE)


def test_single_pitch_deviation_against_the_fe_contact_with_the_tooth_moved(model):
    _check_single_pitch(model)


@pytest.mark.slow
def test_single_pitch_deviation_on_the_whole_gear():
    """The same check on the whole-gear body of the default config (coarse flanks),
    where the rim couples neighbouring teeth (12-30 s on the shared machine)."""
    pair = pair_from_params({})
    _check_single_pitch(build_model(pair, FemSettings(h_contact_m=0.35e-3, h_coarse_m=3e-3)))


def _check_single_pitch(model):
    """Tooth 5 of gear a set back by 8 um: the turn table's loaded TE and load shares match
    the FE contact solved with that flank turned back by 8 um / r about the gear axis
    (gaps from the exact geometry) within 0.05 um and 0.002. The gap shift is exact for an
    involute; on the tip relief a turned flank is not a normal offset, which is the
    largest difference (0.035 um, 0.4 % of the deviation, when the tooth leaves the mesh).
    The deviation matters: the share of the entering set-back tooth drops from 0.13 to
    0.02, and in single contact on it the TE grows by 8 um (1 - 1/z) cos(alpha)."""
    pair = model.pair
    z = pair.a.teeth
    delta = 8e-6
    f = np.zeros(z)
    f[5], f[6] = delta, -delta
    devs = _zero(model)
    devs["a"] = GearDeviations(f, np.zeros(z), np.zeros(z))
    cols = turn_table(model, devs, TORQUE, POSITIONS, progress=False)
    nominal = turn_table(model, _zero(model), TORQUE, POSITIONS, progress=False)
    r_a = pair.a.pitch_radius_m
    pos = devs["a"].position_m
    worst_te = worst_share = 0.0
    single_shift = []
    for n in (3, 4, 5, 6, 30):
        # back = against a's sense of rotation (clockwise: theta_a grows with the phase)
        angles = {j: -pos[(n + j) % z] / r_a for j in model.pairs}
        for i, xi in enumerate(phases(POSITIONS)):
            row = n * POSITIONS + i
            ref = _moved_solve(model, float(xi), angles)
            te = model.rb * ref.q * 1e6
            worst_te = max(worst_te, abs(te - cols["lste_um"][row]))
            total = sum(ref.pair_force_N.values())
            for c, j in enumerate(model.pairs):
                share = ref.pair_force_N[j] / total
                got = cols[turn_law.load_share_column(c + 1)][row]
                worst_share = max(worst_share, abs(share - got))
            if nominal["pairs_in_contact"][row] == 1 and n in (4, 5, 6):
                loaded = [j for j in model.pairs if ref.pair_force_N[j] > 0.99 * total]
                if loaded and (n + loaded[0]) % z == 5:
                    single_shift.append(cols["lste_um"][row] - nominal["lste_um"][row])
    assert worst_te < 0.05
    assert worst_share < 0.002
    assert single_shift, "no single-contact row on the deviated tooth"
    expect = (delta - delta / z) * math.cos(pair.a.pressure_angle_rad) * 1e6
    assert np.allclose(single_shift, expect, rtol=0.05)


def test_measured_table_runs_through_both_commands(model, tmp_path):
    """A measured table (gear a only) -> python -m geometry deviations -> python -m fem turn:
    the deviations file holds the table's values (pitches referred to their mean, the
    run-out's once-per-turn part), the turn table reads back over the hunting period."""
    from fem.store import save_model
    from formats import pair as pair_file
    from geometry.__main__ import main as geometry_main
    from geometry.gear import pair_summary
    from pipeline.params import full_section

    z = model.pair.a.teeth
    k = np.arange(1, z + 1)
    lines = ["tooth,pitch_deviation_um,profile_slope_deviation_um,runout_um"]
    pitch = 0.3 * np.sin(2 * np.pi * k / z) + 0.5 * (-1) ** k
    for t, p in zip(k, pitch, strict=True):
        lines.append(f"{t},{p:.2f},{0.8 * np.cos(t):.2f},{4.0 * np.cos(2 * np.pi * t / z):.2f}")
    csv_a = tmp_path / "gear_a.csv"
    csv_a.write_text("\n".join(lines) + "\n")
    pair_json = tmp_path / "pair.json"
    pair_file.write(pair_json, pair_summary(model.pair))
    geo = full_section(
        "geometry", {"deviations": {"source": "table", "table": {"gear_a_csv": str(csv_a)}}}
    )
    dev_csv = tmp_path / "measured_r1.csv"
    rc = geometry_main(
        [
            "deviations",
            "--params",
            json.dumps(geo),
            "--pair",
            str(pair_json),
            "--devset",
            "measured",
            "--realization",
            "1",
            "--out",
            str(dev_csv),
        ]
    )
    assert rc == 0
    dev = table.read(dev_csv)
    a = dev["gear"] == "a"
    assert np.allclose(dev["single_pitch_deviation_um"][a], pitch.round(2) - pitch.round(2).mean())
    assert np.allclose(np.ptp(dev["runout_um"][a]), 8.0, atol=0.05)
    assert not np.any(dev["single_pitch_deviation_um"][~a])
    model_npz = tmp_path / "compliance.npz"
    save_model(model, model_npz)
    from fem.cli import main as fem_main

    fem = full_section(
        "fem",
        {
            "positions_per_period": 8,
            "body": "sector",
            "mesh": {"h_contact_mm": 0.35, "h_coarse_mm": 3.0},
        },
    )
    out = tmp_path / "turn" / "measured" / turn_law.name(TORQUE, 1)
    rc = fem_main(
        [
            "turn",
            "--params",
            json.dumps(fem),
            "--pair",
            str(pair_json),
            "--model",
            str(model_npz),
            "--deviations",
            str(dev_csv),
            "--torque",
            "150",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    turn = turn_law.read(out, n_periods=56)
    assert turn["mesh_phase"].size == 8 * 56
    # the once-per-turn pitch wave and the eccentricity make a once-per-turn TE of microns
    assert np.ptp(turn["lste_um"]) > 3.0


def test_pure_eccentricity_shifts_every_pair_alike_once_per_turn(model):
    """An eccentric gear a (5 um) is a translation: every pair's gap moves by the same
    amount, so the load shares stay the nominal ones (within 0.001: on the tip relief the
    normals are not quite tangent to the base circle) and the loaded TE changes by the
    line-of-action component of the eccentricity, a once-per-turn wave of amplitude e."""
    z = model.pair.a.teeth
    devs = _zero(model)
    e = 5e-6
    devs["a"] = GearDeviations(np.zeros(z), np.zeros(z), np.zeros(z), e, 0.3)
    cols = turn_table(model, devs, TORQUE, POSITIONS, progress=False)
    nominal = turn_table(model, _zero(model), TORQUE, POSITIONS, progress=False)
    for c in range(len(model.pairs)):
        col = turn_law.load_share_column(c + 1)
        assert np.allclose(cols[col], nominal[col], atol=1e-3)
    d = (cols["lste_um"] - nominal["lste_um"]) * 1e-6
    tau = cols["mesh_phase"]
    c1 = 2 * np.mean(d * np.exp(-2j * np.pi * tau / z))
    assert abs(c1) == pytest.approx(e, rel=0.01)
    assert np.max(np.abs(d - np.real(c1 * np.exp(2j * np.pi * tau / z)))) < 0.02e-6


def test_sets_solved_together_give_each_set_its_own_table(model, monkeypatch):
    """One batch for the ideal pair and an eccentric gear b (cut in three: at most 50
    problems a batch): each table is the one solved alone (the sets share only the
    phases' set-up)."""
    import fem.turn

    monkeypatch.setattr(fem.turn, "BATCH_ROWS", 50)
    z = model.pair.a.teeth
    ecc = _zero(model)
    ecc["b"] = GearDeviations(np.zeros(z), np.zeros(z), np.zeros(z), 6e-6, 1.1)
    both = turn_tables(model, [_zero(model), ecc], TORQUE, POSITIONS, progress=False)
    for devs, cols in zip((_zero(model), ecc), both, strict=True):
        alone = turn_table(model, devs, TORQUE, POSITIONS, progress=False)
        for c in alone:
            assert np.array_equal(alone[c], cols[c]), c
    assert np.ptp(both[1]["lste_um"] - both[0]["lste_um"]) > 5.0

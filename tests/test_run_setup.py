"""dynamics.setup: the run's speed limit, tolerances and ramp warning, by hand.

The speed limit is the rig's fastest shaft at the schedule's top mesh frequency
(motor speed from the test gear's loop ratio and tooth count); the tolerances are
the documented ``rtol x 1 um / r_b`` on the angles and ``x 2 pi f_max`` on the rates.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from dynamics import runs
from dynamics.rig import load_rig, loop_ratios
from dynamics.setup import ATOL_ANGLE_RAD, check_speed
from pipeline.config import ConfigError, section_defaults
from tests.conftest import RIG, ROOT

FE_LTCA = str(ROOT / "tests" / "data" / "fe_ltca_150Nm.csv")


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    p = tmp_path_factory.mktemp("setup") / "pair.json"
    p.write_text(json.dumps({"gears": {"a": {"teeth": 56}}, "backlash_mm": 0.075}))
    return str(p)


def _limit_Hz(rig, teeth: int, max_rpm: float) -> float:
    """Mesh frequency at which the fastest shaft turns at ``max_rpm``, by hand."""
    rho = loop_ratios(rig)
    rho11 = abs(rho[rig.index(rig.test_mesh.a)])
    # mesh frequency = gear 11's speed (rev/s) x teeth; shaft i turns |rho_i / rho_11| as fast
    return max_rpm / 60.0 * teeth * rho11 / float(np.max(np.abs(rho)))


def test_schedule_at_the_speed_limit_is_accepted_and_beyond_it_refused():
    rig = load_rig(RIG)
    ratios = loop_ratios(rig)
    f = _limit_Hz(rig, 56, 18000.0)
    assert 9800.0 < f < 2.0e4  # the default schedule ends at 9800 Hz, inside the limit
    check_speed(rig, ratios, 56, f, 18000.0)  # exactly at the limit: allowed
    with pytest.raises(ConfigError, match=rf"max_speed_rpm = 18000 rpm.*limit is {f:.0f} Hz"):
        check_speed(rig, ratios, 56, f * (1 + 1e-9), 18000.0)


def test_tolerances_are_the_documented_scales(pair):
    p = section_defaults("dynamics")
    setup = runs.prepare(p, FE_LTCA, None, pair, RIG, 1400.0, 0.0, 9800.0, 1e-6)
    n = setup.model.system.n
    assert ATOL_ANGLE_RAD == pytest.approx(1e-5 / 0.0645, rel=1e-12)
    assert np.allclose(setup.atol[:n], 1e-6 * 1e-5 / 0.0645, rtol=1e-12)
    assert np.allclose(setup.atol[n:], setup.atol[:n] * 2 * math.pi * 9800.0, rtol=1e-12)
    assert setup.h_max == pytest.approx(0.5 / 9800.0)


def test_ramp_warning_states_the_inertia_load_and_the_mean_force(pair, capsys):
    p = dict(section_defaults("dynamics"), preload="torque")
    setup = runs.prepare(p, FE_LTCA, None, pair, RIG, 1400.0, 28000.0, 9800.0, 1e-6)
    m = setup.model
    err = capsys.readouterr().err
    took = re.search(r"takes (-?\d+) N of the test mesh's (\d+) N static force", err)
    mean = re.search(r"mean static mesh force during the ramp (-?\d+) N", err)
    assert took and mean, err
    assert int(took.group(1)) == round(m.static_force_N - m.ramp_mesh_force_N)
    assert int(took.group(2)) == round(150.0 / 0.0645)
    assert int(mean.group(1)) == round(m.ramp_mesh_force_N)
    assert m.ramp_mesh_force_N < 0.8 * m.static_force_N


# ------------------------------------------------------------------ build_law


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    from dynamics.meshtable import write_synthetic_tables

    d = tmp_path_factory.mktemp("law")
    ltca, fa = write_synthetic_tables(d)  # ltca_150Nm.csv with both stiffness columns
    at_200 = d / "ltca_200Nm.csv"
    at_200.write_text(ltca.read_text())
    minimal = d / "minimal" / "ltca_150Nm.csv"
    minimal.parent.mkdir()
    rows = [r.split(",") for r in ltca.read_text().splitlines()]
    keep = [rows[0].index(c) for c in ("mesh_phase", "lste_um", "k_tangent_N_per_m")]
    minimal.write_text("\n".join(",".join(r[i] for i in keep) for r in rows) + "\n")
    return {"ltca": str(ltca), "fa": str(fa), "at_200": str(at_200), "minimal": str(minimal)}


def _law_params(model: str, torque: float = 150.0) -> dict:
    return dict(section_defaults("dynamics"), mesh_model=model, torque_Nm=torque)


@pytest.mark.parametrize("model", ["linear", "paper"])
def test_law_from_a_full_table_says_so_and_nothing_more(tables, model):
    from dynamics.setup import build_law

    _, note = build_law(_law_params(model), tables["ltca"], None, 0.0645)
    assert note == f"LTCA table {tables['ltca']}"


def test_paper_law_without_a_secant_column_says_where_its_secant_comes_from(tables):
    from dynamics.setup import build_law

    _, note = build_law(_law_params("paper"), tables["minimal"], None, 0.0645)
    assert (
        note == f"LTCA table {tables['minimal']} (k_secant = F0 / lste: no k_secant_N_per_m column)"
    )
    _, note = build_law(_law_params("linear"), tables["minimal"], None, 0.0645)
    assert note == f"LTCA table {tables['minimal']}"  # it has k_tangent


def test_table_at_another_torque_needs_the_force_approach_law(tables):
    from dynamics.meshtable import MeshTableError
    from dynamics.setup import build_law

    law, note = build_law(_law_params("linear"), tables["at_200"], tables["fa"], 0.0645)
    assert note.startswith("k_tangent and lste at 150 N m from the force-approach law")
    assert law.static_force_N == pytest.approx(150.0 / 0.0645)
    with pytest.raises(MeshTableError, match=r"torque_Nm = 150 has no LTCA table"):
        build_law(_law_params("linear"), tables["at_200"], None, 0.0645)

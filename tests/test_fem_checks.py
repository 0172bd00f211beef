"""Bad fem input gives a clear error before any meshing."""

from __future__ import annotations

import json

import pytest

import fem.gears
from fem import cli
from fem.checks import check_against_geometry, check_config
from geometry.gear import pair_from_params
from geometry.outputs import write_all
from pipeline import config as cfg
from pipeline.config import ConfigError
from pipeline.params import full_section


def fem_section(**over):
    return cfg.validate({"fem": over}, run_stage_checks=False)["fem"]


@pytest.fixture()
def no_meshing(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("meshing started before the input check")

    monkeypatch.setattr(fem.gears, "mesh_gear", boom)
    monkeypatch.setattr(fem.gears, "build_model", boom)


def test_zero_torque_rejected_by_schema():
    with pytest.raises(ConfigError, match=r"fem.torques_Nm.0 = 0"):
        cfg.validate({"fem": {"torques_Nm": [0, 150]}})


def test_zero_torque_rejected_by_check():
    with pytest.raises(ConfigError, match="torques_Nm"):
        check_config({"torques_Nm": [150, 0.0]})


def test_mesh_size_larger_than_tooth(no_meshing):
    pair = pair_from_params({})
    with pytest.raises(ConfigError, match=r"fem.mesh.h_contact_mm = 3.0 .*larger than the tooth"):
        check_against_geometry(fem_section(mesh={"h_contact_mm": 3.0, "h_coarse_mm": 4.0}), pair)


def test_mesh_size_just_too_large_for_the_fillet(no_meshing):
    pair = pair_from_params({})
    with pytest.raises(ConfigError, match=r"must be <= 0.38"):
        check_against_geometry(fem_section(mesh={"h_contact_mm": 0.5}), pair)


def test_sector_too_small_for_the_mesh_cycle(no_meshing):
    pair = pair_from_params({"sector_teeth": 3})
    with pytest.raises(ConfigError, match=r"geometry.sector_teeth = 3 .*fem.body = sector.*>= 4"):
        check_against_geometry(fem_section(body="sector"), pair)
    # the whole gear (default body) does not use the key
    check_against_geometry(fem_section(), pair)


def test_thin_rim_names_the_bore_key_in_mm(no_meshing):
    """Root radius 67.9006 mm, h_coarse 2 mm: the bore may reach 63.9006 mm."""
    pair = pair_from_params({"bore_radius_mm": 65.0})
    with pytest.raises(
        ConfigError,
        match=r"geometry.bore_radius_mm = 65.0 is not allowed: it leaves a rim of 2.9006 mm "
        r"under the root radius 67.9006 mm of gear a; must be <= 63.9006 mm .*h_coarse_mm = 2.0",
    ):
        check_against_geometry(fem_section(), pair)
    # a finer coarse size allows the thinner rim
    check_against_geometry(fem_section(mesh={"h_coarse_mm": 1.0}), pair)


def test_cli_condense_checks_before_meshing(tmp_path, no_meshing, capsys):
    write_all(pair_from_params({"sector_teeth": 3}), tmp_path)
    rc = cli.main(
        [
            "condense",
            "--params",
            json.dumps(full_section("fem", {"body": "sector"})),
            "--pair",
            str(tmp_path / "pair.json"),
            "--out",
            str(tmp_path / "c.npz"),
        ]
    )
    assert rc == 2
    assert "sector_teeth" in capsys.readouterr().err
    rc = cli.main(
        [
            "condense",
            "--params",
            json.dumps(full_section("fem", {"torques_Nm": [0]})),
            "--pair",
            str(tmp_path / "pair.json"),
            "--out",
            str(tmp_path / "c.npz"),
        ]
    )
    assert rc == 2
    assert "torques_Nm" in capsys.readouterr().err
    assert not (tmp_path / "c.npz").exists()

"""Modal analysis of the rig against the published frequencies; Campbell crossings; CLI."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from dynamics.campbell import crossing_rows, crossings
from dynamics.modal import (
    configured_cases,
    fe_cases,
    modal_analysis,
    modal_damping_ratios,
    modal_rows,
    modal_summary,
)
from dynamics.rig import assemble, load_rig, loop_ratios
from formats import modal as modal_file
from formats.pair import teeth_a as teeth_from_pair
from pipeline.config import section_defaults
from pipeline.params import full_section
from tests.conftest import RIG_FILE

ROOT = Path(__file__).resolve().parents[1]
PUBLISHED = yaml.safe_load((ROOT / "data" / "published_results.yaml").read_text())[
    "natural_frequencies_computed_Hz"
]


@pytest.fixture(scope="module")
def rig():
    return load_rig(RIG_FILE)


@pytest.fixture(scope="module")
def nominal(rig):
    return modal_analysis(rig, 30.8e6)


def test_frequencies_match_published(nominal):
    assert PUBLISHED["mesh_stiffness_MN_per_m"] == 30.8
    published = np.array(PUBLISHED["modes"], dtype=float)
    f = nominal.frequencies_hz
    assert f.shape == (17,)
    assert f[0] < 1e-3
    rel = np.abs(f[1:] - published[1:]) / published[1:]
    assert rel.max() < 0.015, dict(zip(range(2, 18), np.round(100 * rel, 2), strict=True))
    assert np.all(np.diff(f) >= 0)


def test_modes_mass_orthonormal(rig, nominal):
    m = assemble(rig, 30.8e6)
    phi = nominal.shapes
    assert np.allclose(phi.T @ m.M @ phi, np.eye(17), atol=1e-10)
    stiff = phi.T @ m.K @ phi
    scale = nominal.omega2.max()
    assert np.allclose(stiff, np.diag(nominal.omega2), atol=1e-9 * scale)


def test_rigid_body_mode_follows_loop_ratios(rig, nominal):
    theta = loop_ratios(rig)
    rigid = nominal.shapes[:, 0]
    scale = rigid[rig.index(1)]
    assert np.allclose(rigid / scale, theta, rtol=1e-6, atol=1e-8)


def test_energy_fraction_is_the_stiffness_sensitivity(rig, nominal):
    # d ln f / d ln k by central difference must equal half the energy fraction.
    h = 1e-4
    k = 30.8e6
    fp = modal_analysis(rig, k * (1 + h)).frequencies_hz[1:]
    fm = modal_analysis(rig, k * (1 - h)).frequencies_hz[1:]
    dlnf = (np.log(fp) - np.log(fm)) / (math.log1p(h) - math.log1p(-h))
    assert dlnf == pytest.approx(nominal.sensitivity[1:], abs=1e-6)
    assert np.all(nominal.mesh_energy_fraction >= 0)
    assert nominal.mesh_energy_fraction[0] == 0.0


def test_published_mesh_sensitive_modes_are_flagged(nominal):
    threshold = section_defaults("dynamics")["modal"]["sensitivity_threshold"]
    flagged = {j + 1 for j in np.flatnonzero(nominal.sensitive(threshold))}
    published = set(PUBLISHED["mesh_sensitive_modes"])
    assert published <= flagged, (sorted(flagged), sorted(published))
    # The flags are not trivially "everything": the rigid-body mode, the motor
    # mode and the slave-gear modes (14-17) carry no test-mesh energy.
    assert not flagged & {1, 2, 3, 7, 12, 14, 15, 16, 17}


def test_modal_damping_matches_state_space(rig, nominal):
    # Projection estimate vs the complex eigenvalues of the damped 34-state system.
    m = assemble(rig, 30.8e6)
    n = rig.n_dof
    minv = np.linalg.inv(m.M)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ m.K, -minv @ m.C]])
    s = np.linalg.eigvals(a)
    s = s[s.imag > 1.0]
    s = s[np.argsort(np.abs(s))]
    zeta_exact = -s.real / np.abs(s)
    zeta = modal_damping_ratios(rig, nominal)
    assert zeta[0] == 0.0
    assert zeta[1:] == pytest.approx(zeta_exact, rel=0.02)


def test_summary_against_published(rig):
    summary = modal_summary(rig, configured_cases([30.8e6])[0], 1e-3, PUBLISHED)
    assert summary["max_abs_relative_error"] < 0.015
    assert summary["published_mesh_sensitive_modes"] == PUBLISHED["mesh_sensitive_modes"]
    assert set(summary["published_mesh_sensitive_modes"]) <= set(summary["mesh_sensitive_modes"])
    other = modal_summary(rig, configured_cases([20e6])[0], 1e-3, PUBLISHED)
    assert "max_abs_relative_error" not in other  # no comparison at another stiffness


def _write_ltca(path: Path, k_values) -> None:
    """A complete LTCA table (the columns and phase grid the runs require too)."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["mesh_phase", "lste_um", "e0_um", "k_secant_N_per_m", "k_tangent_N_per_m"])
        for i, k in enumerate(k_values):
            w.writerow([i / len(k_values), 10.0, 0.0, k, k])


def test_fe_cases_and_rows(tmp_path, rig):
    path = tmp_path / "ltca_150Nm.csv"
    # 16 phases of one mesh period, secant stiffness from 22 (phase 0) to 39.6 MN/m (0.5)
    _write_ltca(path, 30.8e6 - 8.8e6 * np.cos(2 * np.pi * np.arange(16) / 16))
    cases = configured_cases([30.8e6]) + fe_cases([path])
    names = [c.name for c in cases]
    assert names == ["k_30.8MN_per_m", "fe_150Nm_min", "fe_150Nm_midrange", "fe_150Nm_max"]
    assert [c.k_mesh_N_per_m for c in cases[1:]] == pytest.approx([22e6, 30.8e6, 39.6e6])
    rows = modal_rows(rig, cases, 1e-3)
    assert len(rows) == 4 * 17
    f = {(r["case"], r["mode"]): r["frequency_hz"] for r in rows}
    # A stiffer test mesh raises the sensitive mode 5 and leaves mode 15 alone.
    assert f[("fe_150Nm_min", 5)] < f[("k_30.8MN_per_m", 5)] < f[("fe_150Nm_max", 5)]
    assert f[("fe_150Nm_min", 15)] == pytest.approx(f[("fe_150Nm_max", 15)], rel=1e-4)
    bad = tmp_path / "ltca_1Nm.csv"
    bad.write_text("mesh_phase,lste_um\n0,1\n")
    with pytest.raises(ValueError, match="k_secant_N_per_m"):
        fe_cases([bad])
    with pytest.raises(ValueError, match="must be > 0"):
        configured_cases([0.0])


def test_crossings_hand_case():
    cr = crossings([0.0, 1500.0, 3000.0, 5000.0], [1, 2, 3], 1400.0, 2000.0)
    assert cr == [(2, 1500.0, 1, 1500.0), (3, 3000.0, 2, 1500.0), (4, 5000.0, 3, 5000.0 / 3)]


def test_teeth_from_pair(tmp_path):
    p = tmp_path / "pair.json"
    p.write_text(json.dumps({"gears": {"a": {"teeth": 56}, "b": {"teeth": 56}}}))
    assert teeth_from_pair(p) == 56
    p.write_text(json.dumps({"gears": {"a": {}}, "params": {}}))
    with pytest.raises(ValueError, match="no tooth count"):
        teeth_from_pair(p)


def _main(*args: str) -> int:
    from dynamics.__main__ import main

    return main(list(args))


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "dynamics", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_cli_modal_prints_csv():
    proc = _run("modal", "--k-mesh", "30.8e6", "--rig", str(RIG_FILE))
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert list(rows[0]) == ["mode", "frequency_hz", "mesh_energy_fraction"]
    assert [int(r["mode"]) for r in rows] == list(range(1, 18))
    f = np.array([float(r["frequency_hz"]) for r in rows])
    assert f[12] == pytest.approx(2647, rel=0.015)


def test_cli_bad_rig_is_a_clear_error(tmp_path):
    bad = tmp_path / "rig.yaml"
    bad.write_text(RIG_FILE.read_text().replace("role: test", ""))
    proc = _run("modal", "--rig", str(bad))
    assert proc.returncode == 2
    assert "exactly one connection must have role 'test'" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_cli_table_and_campbell(tmp_path, capsys):
    # In process (the subprocess tests above cover the entry point itself).
    ltca = tmp_path / "ltca_150Nm.csv"
    _write_ltca(ltca, 30.8e6 - 8.8e6 * np.cos(2 * np.pi * np.arange(16) / 16))
    out = tmp_path / "modal.csv"
    rc = _main(
        "modal-table",
        "--rig",
        str(RIG_FILE),
        "--ltca",
        str(ltca),
        "--out",
        str(out),
        "--shapes-out",
        str(tmp_path / "shapes.csv"),
        "--figure",
        str(tmp_path / "shapes.png"),
        "--sweep-figure",
        str(tmp_path / "sweep.png"),
    )
    assert rc == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == modal_file.COLUMNS
    assert len(rows) == 4 * 17
    assert {r["mesh_sensitive"] for r in rows} == {"true", "false"}
    assert (tmp_path / "shapes.png").stat().st_size > 10_000
    assert (tmp_path / "sweep.png").stat().st_size > 10_000

    cr_path = tmp_path / "crossings.csv"
    params = json.dumps(
        full_section("dynamics", {"modal": {"campbell_orders": [1, 2], "teeth": 56}})
    )
    rc = _main(
        "campbell",
        "--params",
        params,
        "--modal",
        str(out),
        "--f-start",
        "1400",
        "--f-end",
        "9800",
        "--out",
        str(cr_path),
        "--figure",
        str(tmp_path / "campbell.png"),
    )
    assert rc == 0
    assert (tmp_path / "campbell.png").stat().st_size > 10_000
    with cr_path.open() as fh:
        cr = list(csv.DictReader(fh))
    nominal = [r for r in cr if r["case"] == "k_30.8MN_per_m"]
    # 1x crosses modes 8-17 (1493..4274 Hz), 2x modes 14-17 (3031..4274 Hz).
    assert sorted({int(r["mode"]) for r in nominal if r["order"] == "1"}) == list(range(8, 18))
    assert sorted({int(r["mode"]) for r in nominal if r["order"] == "2"}) == [14, 15, 16, 17]
    for r in cr:
        fm = float(r["mesh_frequency_Hz"])
        assert int(r["order"]) * fm == pytest.approx(float(r["frequency_hz"]))
        assert float(r["shaft_speed_rpm"]) == pytest.approx(60 * fm / 56)
    # the in-process reader and row builder agree with the CLI
    again = crossing_rows(modal_file.read(out), [1, 2], 1400, 9800, 56)
    assert len(again) == len(cr)
    rc_bad = _main(
        "campbell",
        "--modal",
        str(out),
        "--f-start",
        "9800",
        "--f-end",
        "1400",
        "--out",
        str(cr_path),
    )
    assert rc_bad == 2 and "survey range" in capsys.readouterr().err


def test_te_frf_two_gears_against_hand_formula():
    from dynamics.modal import te_frf
    from dynamics.rig import connection_damping, equivalent_mass, rig_from_dict

    data = {
        "elements": [
            {"id": 1, "inertia": 0.01, "kind": "gear", "base_radius_mm": 50.0},
            {"id": 2, "inertia": 0.04, "kind": "gear", "base_radius_mm": 100.0},
        ],
        "connections": [
            {"between": [1, 2], "kind": "mesh", "stiffness": 200.0, "damping_ratio": 0.05,
             "role": "test"},
        ],
    }  # fmt: skip
    rig = rig_from_dict(data)
    k, c, m = 200e6, connection_damping(rig, rig.test_mesh), equivalent_mass(rig, rig.test_mesh)
    f = np.array([100.0, 1000.0, 5000.0, 20000.0])
    w = 2 * np.pi * f
    h, force = te_frf(rig, None, f)
    expected = k / (k + 1j * w * c - w**2 * m)  # the relative coordinate is one oscillator
    assert h == pytest.approx(expected, rel=1e-9)
    assert force == pytest.approx(expected * (1 + 1j * w * c / k) - 1, rel=1e-9)


def test_te_frf_of_the_rig_peaks_at_the_test_mesh_mode(rig, nominal):
    from dynamics.modal import te_frf

    f = np.linspace(20.0, 5000.0, 2000)
    h, _ = te_frf(rig, 30.8e6, f)
    # Largest response at mode 5, the mode with most test-mesh strain energy.
    j = int(np.argmax(nominal.mesh_energy_fraction))
    assert f[np.argmax(np.abs(h))] == pytest.approx(nominal.frequencies_hz[j], rel=0.01)
    assert np.abs(h[-1]) < 0.1  # far above the mesh modes the gears barely follow the TE


def test_cli_modal_frf(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    rc = _main("modal-frf", "--f-min", "100", "--f-max", "3000", "--points", "50",
               "--out", str(out), "--figure", str(tmp_path / "frf.png"),
               "--survey-start", "1400", "--survey-end", "9800")  # fmt: skip
    assert rc == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 50
    assert list(rows[0]) == [
        "frequency_Hz",
        "dte_per_te_abs",
        "dte_per_te_phase_deg",
        "force_per_k_te_abs",
    ]
    assert (tmp_path / "frf.png").stat().st_size > 10_000
    assert _main("modal-frf", "--f-min", "0", "--out", str(out)) == 2
    assert "FRF range" in capsys.readouterr().err

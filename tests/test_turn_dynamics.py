"""Dynamics over the hunting period (dynamics/turn.py): turn mesh tables in the runs.

References: the mesh-periodic run itself (a nominal table tiled over the turn must give
the same run) and the rig's linear frequency response at the shaft orders (an
independent solve of the linearized rig, not the integrator).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from dynamics import runs
from dynamics.meshtable import MeshTableError
from dynamics.turn import gap_deviation_um, random_positions_um, tiled_table
from formats import turn_law
from pipeline.config import section_defaults
from report.band import steady_band
from report.orders import order_amplitudes
from tests.conftest import RIG, ROOT

FE_LTCA = ROOT / "tests" / "data" / "fe_ltca_150Nm.csv"
F0 = 150.0 / 0.0645


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    d = tmp_path_factory.mktemp("turn_pair")
    path = d / "pair.json"
    path.write_text(
        json.dumps({"gears": {"a": {"teeth": 56}, "b": {"teeth": 56}}, "backlash_mm": 0.08})
    )
    return path


def _params(transient_s: float, record_s: float) -> dict:
    p = section_defaults("dynamics")
    p["preload"] = "twist"
    p["steady"].update(transient_s=transient_s, record_s=record_s, rtol=1e-6)
    return p


def test_tiled_nominal_table_reproduces_the_mesh_periodic_run(pair, tmp_path):
    """The FE table tiled 56 times runs exactly as the mesh-periodic law (rtol 1e-6)."""
    turn = tmp_path / turn_law.name(150.0, 1)
    turn_law.write(turn, tiled_table(FE_LTCA, 56, 56))
    p = _params(0.03, 0.02)
    nominal = runs.steady(p, str(FE_LTCA), None, str(pair), RIG, 6533.0, progress=False)
    over = runs.steady(p, None, None, str(pair), RIG, 6533.0, progress=False, turn_table=str(turn))
    assert over.setup.periods == 56 and nominal.setup.periods == 1
    Fa, Fb = nominal.solution.mesh_force_N, over.solution.mesh_force_N
    # two integrations with different step sequences (the turn law's splines are in
    # hunting periods): each force is within ~2.5e-5 F0 of the exact one at the default
    # tolerances (docs/performance.md), so they agree to twice that
    assert np.max(np.abs(Fa - Fb)) < 5e-5 * F0
    np.testing.assert_allclose(over.mesh_frequency_Hz, 6533.0)
    np.testing.assert_allclose(over.rigid_phase, nominal.rigid_phase, rtol=1e-12)
    s = runs.steady_summary(over)
    assert s["kv_turns"] == math.floor(0.02 * 6533.0 / 56)
    # K_V over the whole turns of the record equals the nominal run's over the same samples
    keep = runs.record_mask(over)
    assert s["kv"] == pytest.approx(Fa[keep].max() / F0, rel=2e-5)


def _flat_turn_table(path, amplitudes_um: dict[int, float], k: float = 3.0e7, n: int = 16):
    """Constant stiffness; the unloaded gap varies as sum_q A_q sin(2 pi q xi / 56)."""
    N = 56
    m = np.arange(N * n) / n
    dev = sum(a * np.sin(2 * np.pi * q * m / N) for q, a in amplitudes_um.items())
    tooth = np.floor(m).astype(int) % 56
    turn_law.write(
        path,
        {
            "mesh_phase": m,
            "tooth_a": tooth,
            "tooth_b": tooth,
            "lste_um": F0 / k * 1e6 + dev,
            "e0_um": dev,
            "k_secant_N_per_m": np.full(m.size, k),
            "k_tangent_N_per_m": np.full(m.size, k),
            "pairs_in_contact": np.ones(m.size, int),
            "load_share_pair_1": np.ones(m.size),
        },
    )


def test_runout_mesh_force_matches_the_linear_frequency_response(pair, tmp_path):
    """A once-per-turn run-out (and an order-9 term beside the 1012 Hz mode) at 6533 Hz.

    The integrated mesh force at shaft orders 1 and 9 matches the linear frequency
    response of the rig (M, K, C of the run's model, mesh spring and damper) within 2 %.
    """
    k = 3.0e7
    amps = {1: 10.0, 9: 1.0}
    turn = tmp_path / turn_law.name(150.0, 1)
    _flat_turn_table(turn, amps, k)
    f_mesh = 6533.0
    res = runs.steady(
        _params(0.3, 0.1), None, None, str(pair), RIG, f_mesh, progress=False, turn_table=str(turn)
    )
    keep = runs.record_mask(res)
    phase, F = res.rigid_phase[keep], res.solution.mesh_force_N[keep]
    m = res.setup.model
    P = m.system
    v = np.zeros(P.n)
    for d, r in zip(P.mi, P.mr, strict=True):
        v[int(d)] += float(r)
    # the actual phase runs behind the rigid one by gear 11's mean static twist
    lag = res.solution.mesh_phase[keep] * 56 - phase
    lag = float(np.mean((lag + 28.0) % 56.0 - 28.0))
    for order, a_um in amps.items():
        measured = 2.0 * np.mean(F * np.exp(-2j * np.pi * order * phase / 56))
        w = 2.0 * np.pi * order * f_mesh / 56
        D = -(w**2) * np.diag(m.M) + 1j * w * m.C + m.K + (k + 1j * w * P.c_mesh) * np.outer(v, v)
        E = -1j * a_um * 1e-6 * np.exp(2j * np.pi * order * lag / 56)  # exp(i w t) of a sine
        Q = np.linalg.solve(D, v * k * E)
        reference = (k + 1j * w * P.c_mesh) * (v @ Q) - k * E
        assert abs(measured) == pytest.approx(abs(reference), rel=0.02), order
        assert abs(np.angle(measured / reference)) < 0.02, order
        # the report's order spectrum of the written time history gives the same line
        h5 = tmp_path / "steady.h5"
        runs.write_h5(h5, res)
        _, amp = order_amplitudes(h5, 56, 10)
        assert amp[order] == pytest.approx(abs(reference), rel=0.02), order
    # ~5 N/um at order 1 (an independent linear estimate of the default rig at 7000 rpm)
    assert 4.0 < abs(2.0 * np.mean(F * np.exp(-2j * np.pi * phase / 56))) / 10.0 < 6.0


def test_turn_law_is_built_once_per_table_and_again_when_it_changes(tmp_path):
    """A steady-turn job's speeds share a table's law; a rewritten table gets a new one."""
    import os

    from dynamics.meshtable import linear_law
    from dynamics.turn import turn_law as law_of

    cols = tiled_table(FE_LTCA, 56, 56)
    path = tmp_path / turn_law.name(150.0, 1)
    turn_law.write(path, cols)
    first = law_of(path, 56, linear_law, F0, 1.0)
    assert law_of(path, 56, linear_law, F0, 1.0) is first
    assert law_of(path, 56, linear_law, F0, 2.0) is not first  # another TE scale
    cols["lste_um"] = cols["lste_um"] + 1.0
    turn_law.write(path, cols)
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))
    again = law_of(path, 56, linear_law, F0, 1.0)
    assert again is not first
    xi = np.linspace(0.0, 1.0, 7, endpoint=False)
    assert np.allclose(again.lste(xi) - first.lste(xi), 1e-6, rtol=0, atol=1e-12)


def test_a_turn_table_of_the_wrong_span_is_refused(pair, tmp_path):
    cols = tiled_table(FE_LTCA, 56, 56)
    short = {c: v[: 55 * 64] for c, v in cols.items()}
    turn = tmp_path / turn_law.name(150.0, 1)
    turn_law.write(turn, short)
    with pytest.raises(MeshTableError, match="spans 55 mesh periods.*hunting period is 56"):
        runs.steady(
            _params(0.01, 0.01), None, None, str(pair), RIG, 6533.0, False, turn_table=str(turn)
        )


def test_the_band_widens_with_the_grade(pair, tmp_path):
    """Same draws, tolerances of ISO grades 3, 5, 7 (x sqrt 2 per grade): wider K_V band.

    Synthetic turn tables: the FE table tiled over the turn, tooth positions from single
    pitch deviations and a run-out, weighted by the pairs' load shares.
    """
    widths, medians = [], []
    p = _params(0.05, 0.01)
    for grade in (3, 5, 7):
        scale = math.sqrt(2.0) ** (grade - 5)
        rows = {"realization": [], "mesh_frequency_Hz": [], "kv": [], "kv_gauge": []}
        for k in range(1, 4):
            rng = np.random.default_rng(k)
            cols = tiled_table(FE_LTCA, 56, 56)
            pos = random_positions_um(56, 3.0 * scale, rng)
            dev = gap_deviation_um(cols, 56, pos, 8.0 * scale, rng.uniform(0, 2 * np.pi))
            cols["lste_um"] = cols["lste_um"] + dev
            cols["e0_um"] = cols["e0_um"] + dev
            path = tmp_path / f"grade{grade}" / turn_law.name(150.0, k)
            path.parent.mkdir(exist_ok=True)
            turn_law.write(path, cols)
            res = runs.steady(p, None, None, str(pair), RIG, 6533.0, False, turn_table=str(path))
            rows["realization"].append(k)
            rows["mesh_frequency_Hz"].append(6533.0)
            rows["kv"].append(runs.steady_summary(res)["kv"])
            rows["kv_gauge"].append(np.nan)
        band = steady_band({c: np.asarray(v, float) for c, v in rows.items()}, {}, 5.0, 95.0)
        widths.append(float(band["kv_upper"][0] - band["kv_lower"][0]))
        medians.append(float(band["kv_median"][0]))
    assert widths[0] < widths[1] < widths[2]
    assert medians[0] < medians[1] < medians[2]


def test_band_commands_from_steady_runs_to_the_summary(pair, tmp_path):
    """steady-turn per realization and speed -> report band, orders, band-figure -> summary.

    Two realizations (synthetic deviations), 6533 Hz and the 140 Hz gauge reference; the
    gauge K_V uses a synthetic FE gauge reading. Zero deviations would give the nominal
    K_V (first test); here the band brackets its realizations and the summary places
    the measured 1.36 in it.
    """
    import json as _json

    import yaml

    from dynamics.__main__ import main as dynamics_main
    from formats import gauges as gauges_file
    from report.band import STEADY_COLUMNS, summary_lines
    from report.cli import main as report_main
    from report.synthetic import gauge_shape

    params = _params(0.03, 0.01)
    params["band"] = {**params["band"], "record_turns": 2, "transient_s": 0.03}
    pjson = tmp_path / "p.json"
    pjson.write_text(_json.dumps(params))
    tables = []
    for k in (1, 2):
        rng = np.random.default_rng(k)
        cols = tiled_table(FE_LTCA, 56, 56)
        dev = gap_deviation_um(cols, 56, random_positions_um(56, 3.0, rng), 8.0, 1.0 * k)
        cols["lste_um"] = cols["lste_um"] + dev
        cols["e0_um"] = cols["e0_um"] + dev
        tables.append(tmp_path / turn_law.name(150.0, k))
        turn_law.write(tables[-1], cols)
    # both realizations at both speeds in one process, each run its own JSON and HDF5
    outs = [tmp_path / f"steady_{f}Hz_r{k}" for f in (6533, 140) for k in (1, 2)]
    argv = ["steady-turn", "--params", f"@{pjson}", "--turn-table", *map(str, tables)]
    argv += ["--geometry", str(pair), "--rig", RIG, "--frequency-Hz", "6533", "140"]
    argv += ["--out-json", *[f"{o}.json" for o in outs]]
    argv += ["--out-h5", *[f"{o}.h5" for o in outs], "--no-progress"]
    argv += ["--case", "grade5_r1", "grade5_r2"]
    assert dynamics_main(argv) == 0
    for i, out in enumerate(outs):
        s = _json.loads(Path(f"{out}.json").read_text())
        assert s["kv_turns"] >= 2 and s["hunting_periods"] == 56
        assert s["case"] == f"grade5_r{i % 2 + 1}" and s["transient_s"] == 0.03
        assert s["mesh_frequency_Hz"] == (6533.0 if i < 2 else 140.0)
    with pytest.raises(SystemExit, match="2 --turn-table files at 2 --frequency-Hz but 1"):
        dynamics_main([*argv[: argv.index("--out-json")], "--out-json", "x.json"])
    ang = np.arange(-180.0, 180.0, 0.25)
    fem_gauges = tmp_path / gauges_file.name(150)
    gauges_file.write(fem_gauges, ang, gauge_shape(ang)[:, None])
    nominal = tmp_path / "steady_6533Hz.json"
    nom = _json.loads((tmp_path / "steady_6533Hz_r1.json").read_text())
    nominal.write_text(_json.dumps({**nom, "kv": 1.04}))
    argv = ["band", "--params", f"@{pjson}", "--devset", "grade5"]
    argv += ["--steady", *map(str, sorted(tmp_path.glob("steady_*Hz_r*.json")))]
    argv += ["--nominal", str(nominal), "--tables", *map(str, tables), "--ltca", str(FE_LTCA)]
    argv += ["--fem-gauges", str(fem_gauges), "--pair", str(pair)]
    band_csv = tmp_path / "kv_band_steady.csv"
    argv += [
        "--out-steady",
        str(band_csv),
        "--out-realizations",
        str(tmp_path / "kv_realizations.csv"),
    ]
    argv += ["--out-survey", str(tmp_path / "survey.csv")]
    assert report_main(argv) == 0
    from formats.table import read

    b = read(band_csv, STEADY_COLUMNS)
    assert list(b["mesh_frequency_Hz"]) == [6533.0] and b["realizations"][0] == 2
    kvs = [_json.loads((tmp_path / f"steady_6533Hz_r{k}.json").read_text())["kv"] for k in (1, 2)]
    assert b["kv_min"][0] == pytest.approx(min(kvs)) and b["kv_max"][0] == pytest.approx(max(kvs))
    assert b["kv_lower"][0] <= b["kv_median"][0] <= b["kv_upper"][0]
    assert np.isfinite(b["kv_gauge_median"][0]) and b["kv_gauge_median"][0] > 0.5
    modal = tmp_path / "modal.csv"
    modal.write_text(
        "case,k_mesh_N_per_m,mode,frequency_hz,mesh_energy_fraction,mesh_sensitive\n"
        "fe_150Nm_midrange,5.5e7,1,51.0,0.01,false\nfe_150Nm_midrange,5.5e7,2,1012.0,0.4,true\n"
    )
    argv = ["orders", "--params", f"@{pjson}", "--h5", str(tmp_path / "steady_6533Hz_r1.h5")]
    argv += ["--modal", str(modal), "--pair", str(pair)]
    argv += ["--out-csv", str(tmp_path / "o.csv"), "--out-png", str(tmp_path / "o.png")]
    assert report_main(argv) == 0
    o = read(tmp_path / "o.csv", ("order", "nearest_mode_Hz"))
    assert len(o["order"]) == params["band"]["max_orders"] + 1
    assert o["nearest_mode_Hz"][9] == 1012.0  # order 9 at 6533 Hz = 1050 Hz
    kv_nom = tmp_path / "kv_linear.csv"
    kv_nom.write_text(
        "mesh_frequency_Hz,kv,contact_loss,back_side_impacts\n6000,1.0,0,0\n7000,1.1,0,0\n"
    )
    argv = [
        "band-figure",
        "--bands",
        f"grade5={band_csv}",
        "--survey",
        str(tmp_path / "survey.csv"),
    ]
    argv += ["--nominal", str(kv_nom), "--published", str(ROOT / "data" / "published_results.yaml")]
    argv += ["--out", str(tmp_path / "band.png")]
    assert report_main(argv) == 0 and (tmp_path / "band.png").stat().st_size > 10_000
    pub = yaml.safe_load((ROOT / "data" / "published_results.yaml").read_text())
    lines = summary_lines({"grade5": band_csv}, pub)
    row = next(ln for ln in lines if ln.startswith("| grade5"))
    assert "| 6533 | 2 | 1.040 |" in row
    below = sum(k < 1.36 for k in kvs) * 50
    assert f"{below} % of the realizations below it" in row

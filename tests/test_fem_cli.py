"""The fem command line end to end on a coarse model: files, columns, chunking."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from fem import cli
from formats import fem_summary as fem_summary_file
from formats import force_approach as force_approach_file
from formats import gauges as gauges_file
from formats import ltca as ltca_file
from geometry.gear import pair_from_params
from geometry.outputs import write_all
from pipeline.params import full_section

PARAMS = {
    "torques_Nm": [150, 300],
    "positions_per_period": 16,
    "position_chunks": 2,
    "mesh": {"h_contact_mm": 0.25},
    "force_approach": {"n_loads": 4},
    # a target the whole-gear body reaches with a modest relief (59 MN/m at 20 um,
    # 46 at 120 um); the paper's 30.8 MN/m needs its free-cut sector (README)
    "calibration": {
        "v_max_um": [20, 120],
        "positions_per_period": 16,
        "target_k_midrange_MN_per_m": 50.0,
    },
}


def header(path):
    with open(path) as fh:
        return next(csv.reader(fh))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("fem")
    relief = {"relief": {"v_max_um": 90.0}}
    write_all(pair_from_params({"gear_a": relief, "gear_b": relief}), d / "geometry")
    pair = str(d / "geometry" / "pair.json")
    p = json.dumps(full_section("fem", PARAMS))
    model = str(d / "compliance.npz")

    def call(*args):
        assert cli.main([args[0], "--params", p, "--pair", pair, *args[1:]]) == 0

    call("condense", "--out", model)
    for t in ("150", "300"):
        chunks = []
        for c in range(2):
            out = str(d / f"chunk_{t}_{c}.npz")
            call(
                "sweep",
                "--model",
                model,
                "--torque",
                t,
                "--chunk",
                str(c),
                "--chunks",
                "2",
                "--out",
                out,
            )
            chunks.append(out)
        call(
            "gather",
            "--chunks",
            *chunks,
            "--out-csv",
            str(d / f"ltca_{t}Nm.csv"),
            "--out-npz",
            str(d / f"ltca_{t}Nm.npz"),
        )
        gauges_out = str(d / gauges_file.name(float(t)))
        call("gauges", "--ltca", str(d / f"ltca_{t}Nm.npz"), "--out", gauges_out)
    # one chunk for comparison
    call(
        "sweep",
        "--model",
        model,
        "--torque",
        "150",
        "--chunk",
        "0",
        "--chunks",
        "1",
        "--out",
        str(d / "whole.npz"),
    )
    call("force-approach", "--model", model, "--out", str(d / force_approach_file.NAME))
    call(
        "calibrate",
        "--model",
        model,
        "--out-csv",
        str(d / "calibration.csv"),
        "--out-json",
        str(d / "calibration.json"),
    )
    cal = ["--curve", str(d / "calibration.csv"), "--result", str(d / "calibration.json")]
    png = ["--out-png", str(d / "calibration.png")]
    assert cli.main(["calibration-figure", "--params", p, *cal, *png]) == 0
    ltca = [str(d / f"ltca_{t}Nm.npz") for t in ("150", "300")]
    gauges = [str(d / gauges_file.name(t)) for t in (150, 300)]
    call(
        "summary",
        "--model",
        model,
        "--ltca",
        *ltca,
        "--gauges",
        *gauges,
        "--calibration",
        str(d / "calibration.json"),
        "--out",
        str(d / fem_summary_file.NAME),
    )
    call(
        "figures",
        "--model",
        model,
        "--ltca",
        *ltca,
        "--gauges",
        *gauges,
        "--out-dir",
        str(d / "figures"),
    )
    return d


def test_ltca_columns_and_values(run):
    cols = header(run / "ltca_150Nm.csv")
    n = len(ltca_file.COLUMNS)
    assert tuple(cols[:n]) == ltca_file.COLUMNS
    assert all(c.startswith("load_share_pair_") for c in cols[n:]) and len(cols) > n + 1
    data = np.genfromtxt(run / "ltca_150Nm.csv", delimiter=",", names=True)
    assert data["mesh_phase"].tolist() == pytest.approx(np.arange(16) / 16)
    shares = np.loadtxt(run / "ltca_150Nm.csv", delimiter=",", skiprows=1)[:, 9:]
    assert shares.sum(axis=1) == pytest.approx(1.0)
    assert np.all(data["lste_um"] > data["e0_um"])
    assert data["k_secant_N_per_m"] == pytest.approx(
        150 / (0.06445661**2 * data["hub_rotation_rad"]), rel=1e-5
    )


def test_chunks_equal_one_job(run):
    whole = np.load(run / "whole.npz")
    merged = np.load(run / "ltca_150Nm.npz")
    assert merged["q"] == pytest.approx(whole["q"], rel=1e-12)
    assert merged["gauge_jk"] == pytest.approx(whole["gauge_jk"], rel=1e-10, abs=1e-18)


def test_gauges_force_approach_summary(run):
    path = run / gauges_file.name(150)
    assert header(path) == [gauges_file.ANGLE] + [gauges_file.column(i) for i in range(3)]
    g = gauges_file.read(path)
    assert g[gauges_file.ANGLE].size == 56 * 16
    assert g[gauges_file.ANGLE].min() >= 0 and g[gauges_file.ANGLE].max() < 360
    assert header(run / force_approach_file.NAME) == list(force_approach_file.COLUMNS)
    fa = np.genfromtxt(run / force_approach_file.NAME, delimiter=",", names=True)
    assert fa["mesh_force_N"].max() == pytest.approx(3 * 150 / 0.06445661, rel=1e-6)
    zero = fa[fa["mesh_force_N"] == 0]
    te = np.genfromtxt(run / "ltca_150Nm.csv", delimiter=",", names=True)
    assert zero["approach_um"] == pytest.approx(te["e0_um"], abs=1e-6)
    s = fem_summary_file.read(run / fem_summary_file.NAME)  # every figure finite
    assert sorted(s["torques"]) == ["150", "300"]
    assert s["measured"]["gauge_pp_microstrain"] == 1017
    assert "gauge_pp_relative_difference" in s["measured"]
    # load doubles: the gauge peak-to-peak roughly doubles too
    r = s["torques"]["300"]["gauge_pp_microstrain"] / s["torques"]["150"]["gauge_pp_microstrain"]
    assert 1.7 < r < 2.2
    for name in ("fem_meshes", "fem_pressure", "fem_stiffness_te", "fem_load_share", "fem_gauges"):
        assert (run / "figures" / f"{name}.png").stat().st_size > 1000
    assert (run / "calibration.png").stat().st_size > 1000  # the figure job, from the tables
    cal = json.loads((run / "calibration.json").read_text())
    assert 20 <= cal["v_max_um"] <= 120 and cal["within_5_percent"]


def test_calibration_sweep_and_its_figure_are_separate_jobs():
    """A figure edit reruns the calibration figure, not the FE sweep behind it."""
    from pipeline.params import code

    assert "fem/figures.py" not in code("fem.cli:calibrate")
    assert "fem/calibration.py" in code("fem.cli:calibrate")
    figure = code("fem.cli:calibration-figure")
    assert "fem/figures.py" in figure and "fem/sweep.py" not in figure

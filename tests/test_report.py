"""Report stage: measured-signal path, gauge prediction, summary and the CLI on synthetic data."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formats import fem_summary as fem_summary_file
from formats import gauges as gauges_file
from report.gauges import (
    MeasuredFileError,
    dynamic_gauge_signal,
    measured_kv,
    read_measured_csv,
    turn_peak_to_peak,
)
from report.synthetic import gauge_shape, write_measured_csv, write_tree

ROOT = Path(__file__).resolve().parents[1]


def test_measured_kv_of_synthesised_records(tmp_path):
    ref, spd = tmp_path / "ref.csv", tmp_path / "speed.csv"
    write_measured_csv(ref, 140.0, 1.0, n_turns=1.2, noise_microstrain=2.0, seed=1)
    write_measured_csv(spd, 6533.3, 1.36, n_turns=5.0, noise_microstrain=2.0, seed=2)
    r, s = read_measured_csv(ref), read_measured_csv(spd)
    assert r.sample_rate_Hz == pytest.approx(100_000.0, rel=1e-6)
    assert sorted(r.gauges) == ["gauge_1_microstrain", "gauge_2_microstrain", "gauge_3_microstrain"]
    pp_ref = turn_peak_to_peak(r.time_s, r.gauges["gauge_1_microstrain"], 56 / 140.0)
    assert pp_ref == pytest.approx(1017.0, rel=0.02)
    kv = measured_kv(s, r, 56 / 6533.3, 56 / 140.0)
    assert kv["mean"] == pytest.approx(1.36, rel=0.02)
    for c in r.gauges:
        assert kv[c] == pytest.approx(1.36, rel=0.02)


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _good_rows(n=50, dt=1e-5, start=0.0):
    return "".join(f"{start + i * dt!r},{np.sin(i / 5):.6f}\n" for i in range(n))


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("", "empty file"),
        ("t,gauge_1\n" + _good_rows(), "no 'time_s' column"),
        ("time_s\n" + "".join(f"{i * 1e-5}\n" for i in range(50)), "no gauge column"),
        (
            "time_s,gauge_1\n" + _good_rows(20) + "2.0e-4,abc\n" + _good_rows(30, start=2.1e-4),
            "non-numeric",
        ),
        (
            "time_s,gauge_1\n" + _good_rows(20) + "2.0e-4,nan\n" + _good_rows(30, start=2.1e-4),
            "NaN",
        ),
        ("time_s,gauge_1\n" + _good_rows(20) + _good_rows(30, start=1.0e-4), "not strictly"),
        ("time_s,gauge_1\n" + _good_rows(50, dt=2e-5), "sample rate 50000"),
        ("time_s,gauge_1,gauge_2\n" + _good_rows(50), "rows have 2 values"),
    ],
    ids=["empty", "no-time", "no-gauge", "text", "nan", "non-monotonic", "rate", "columns"],
)
def test_malformed_measured_file_gives_a_clear_error(tmp_path, content, match):
    path = _write(tmp_path / "bad.csv", content)
    with pytest.raises(MeasuredFileError, match=match) as info:
        read_measured_csv(path)
    assert str(path) in str(info.value)


def test_missing_measured_file(tmp_path):
    with pytest.raises(MeasuredFileError, match="does not exist"):
        read_measured_csv(tmp_path / "nope.csv")


def test_dynamic_gauge_scales_with_the_mesh_force():
    angle = np.arange(-180.0, 180.0, 0.1)
    g = gauge_shape(angle)
    f_mesh, fs, z = 6533.3, 200_000.0, 56
    t = np.arange(int(0.02 * fs)) / fs
    # constant force 1.36 x static: the whole mesh-induced signal scales by 1.36
    dyn = dynamic_gauge_signal(angle, g, t, np.full_like(t, 1.36 * 1000.0), 1000.0, f_mesh, z)
    assert dyn.kv_gauge == pytest.approx(1.36, rel=1e-9)
    g_far = np.median(g)
    assert np.allclose(dyn.dynamic_microstrain - g_far, 1.36 * (g - g_far))
    # static force: the signal is unchanged
    same = dynamic_gauge_signal(angle, g, t, np.full_like(t, 1000.0), 1000.0, f_mesh, z)
    assert same.kv_gauge == pytest.approx(1.0)


def _run(*args, cwd=ROOT):
    r = subprocess.run(
        [sys.executable, "-m", "report", *args], cwd=cwd, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    return r


def test_cli_on_a_synthetic_results_tree(tmp_path):
    res = tmp_path / "results"
    write_tree(res, survey_duration_s=0.5)
    d = res / "dynamics"
    out = tmp_path / "out"
    _run(
        "kv",
        "--kv",
        f"linear={d / 'kv_linear.csv'}",
        f"nonlinear={d / 'kv_nonlinear.csv'}",
        "--survey",
        f"linear={d / 'survey_linear.h5'}",
        "--steady",
        str(d / "steady_6533.3Hz.h5"),
        "--torque-Nm",
        "150",
        "--out-fig",
        str(out / "kv.png"),
        "--out-steady",
        str(out / "kv_steady.csv"),
        "--out-contact",
        str(out / "contact.csv"),
    )
    peak = float(_run("peak-frequency", "--kv", str(d / "kv_linear.csv")).stdout)
    assert 4500 < peak < 5500  # the stand-in oscillator's resonance is 5000 Hz
    _run(
        "frf",
        "--survey",
        str(d / "survey_linear.h5"),
        "--modal",
        str(d / "modal.csv"),
        "--fig-frf",
        str(out / "frf.png"),
        "--fig-stab",
        str(out / "stab.png"),
        "--out-modes",
        str(out / "modes.csv"),
    )
    modes = (out / "modes.csv").read_text().splitlines()
    assert any(abs(float(r.split(",")[0]) - 5000) < 100 for r in modes[1:])
    _run(
        "gauges",
        "--fem-gauges",
        str(res / "fem" / gauges_file.name(150)),
        "--steady",
        str(d / "steady_6533.3Hz.h5"),
        "--out-json",
        str(out / "g.json"),
        "--out-fig",
        str(out / "g.png"),
    )
    g = json.loads((out / "g.json").read_text())
    assert g["static"]["fe_pp_microstrain"] == pytest.approx(1022.0, rel=1e-6)
    assert g["dynamic"]["kv_measured"] == 1.36
    _run(
        "summary",
        "--published",
        str(ROOT / "data" / "published_results.yaml"),
        "--modal",
        str(d / "modal.csv"),
        "--fem-summary",
        str(res / "fem" / fem_summary_file.NAME),
        "--gauges",
        str(out / "g.json"),
        "--kv",
        f"linear={d / 'kv_linear.csv'}",
        "--periodic",
        str(d / "kv_periodic_linear.csv"),
        "--out",
        str(out / "summary.md"),
    )
    text = (out / "summary.md").read_text()
    assert "| linear, steady state (harmonic balance, in contact) |" in text
    assert "| linear, steady state (harmonic balance) |" in text  # a dangerous-speed row
    assert "| 17 | 4369.3 | 4326 | +1.0 % |" in text
    assert "| midrange mesh stiffness at 150 N m, MN/m | 31 | 30.8 |" in text
    for name in ("kv.png", "frf.png", "stab.png", "g.png"):
        assert (out / name).stat().st_size > 1000


def test_cli_reports_a_malformed_user_file(tmp_path):
    res = tmp_path / "results"
    write_tree(res, survey_duration_s=0.2)
    bad = _write(tmp_path / "bad.csv", "time_s,gauge_0_microstrain\n0.0,1\n0.0,2\n")
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "report",
            "gauges",
            "--fem-gauges",
            str(res / "fem" / gauges_file.name(150)),
            "--steady",
            str(res / "dynamics" / "steady_6533.3Hz.h5"),
            "--measured-speed",
            str(bad),
            "--measured-reference",
            str(bad),
            "--out-json",
            str(tmp_path / "g.json"),
            "--out-fig",
            str(tmp_path / "g.png"),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert "bad.csv" in r.stderr and "samples" in r.stderr
    assert not (tmp_path / "g.json").exists()


def test_cli_with_user_gauge_files_extracts_the_measured_kv(tmp_path):
    res = tmp_path / "results"
    write_tree(res, survey_duration_s=0.2)
    ref, spd = tmp_path / "ref.csv", tmp_path / "speed.csv"
    write_measured_csv(ref, 140.0, 1.0, n_turns=3.6)  # >= analysis.gauges.min_full_turns
    write_measured_csv(spd, 6533.3, 1.25, n_turns=20.0)
    _run(
        "gauges",
        "--fem-gauges",
        str(res / "fem" / gauges_file.name(150)),
        "--steady",
        str(res / "dynamics" / "steady_6533.3Hz.h5"),
        "--pair",
        str(res / "geometry" / "pair.json"),
        "--measured-speed",
        str(spd),
        "--measured-reference",
        str(ref),
        "--out-json",
        str(tmp_path / "g.json"),
        "--out-fig",
        str(tmp_path / "g.png"),
    )
    g = json.loads((tmp_path / "g.json").read_text())
    assert g["dynamic"]["kv_measured"] == pytest.approx(1.25, rel=0.01)
    assert g["static"]["measured_pp_microstrain"] == pytest.approx(1017.0, rel=0.01)
    assert str(spd) in g["dynamic"]["measured_source"]


def test_kv_peaks_lists_the_resonances_strongest_first():
    from report.summary import kv_peaks

    f = np.linspace(1400, 9800, 800)
    kv = 1 + 0.3 * np.exp(-(((f - 2650) / 30) ** 2)) + 0.1 * np.exp(-(((f - 1500) / 30) ** 2))
    idx = kv_peaks({"mesh_frequency_Hz": f, "kv": kv})
    assert len(idx) == 2
    assert f[idx[0]] == pytest.approx(2650, abs=15)
    assert f[idx[1]] == pytest.approx(1500, abs=15)


def test_summary_with_no_campbell_crossing_in_the_survey_range(tmp_path):
    from report.summary import build_summary

    res = tmp_path / "results"
    write_tree(res, survey_duration_s=0.2)
    cross = res / "dynamics" / "campbell_crossings.csv"
    cross.write_text(cross.read_text().splitlines()[0] + "\n")  # header only
    text = build_summary(
        ROOT / "data" / "published_results.yaml",
        modal=res / "dynamics" / "modal.csv",
        kv={"linear": str(res / "dynamics" / "kv_linear.csv")},
        campbell=cross,
    )
    assert "## Dangerous speeds" in text


def test_prominent_peaks_are_scipys_find_peaks():
    """The survey-peak finder against scipy.signal.find_peaks(prominence=...): random
    walks rounded to make plateaus, every length from 1, several prominences."""
    from scipy.signal import find_peaks

    from report.kv import prominent_peaks

    rng = np.random.default_rng(3)
    for _ in range(1500):
        x = np.round(rng.normal(size=int(rng.integers(1, 300))).cumsum(), int(rng.integers(0, 3)))
        p = float(rng.choice([0.0, 0.01, 0.5, 1.0, 3.0]))
        assert np.array_equal(prominent_peaks(x, p), find_peaks(x, prominence=p)[0])

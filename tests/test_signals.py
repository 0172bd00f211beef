"""Signal processing of the report stage against analytic references."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from dynamics.kv import mesh_phase, peak_frequency, windowed_kv
from report.frf import h1_estimate, identified_modes, identify_poles
from report.kv import separation_bands, separations
from report.poincare import distinct_points, poincare_section
from report.waterfall import waterfall


def _sdof(fn, zeta, fs, e):
    """x'' + 2 zeta wn x' + wn^2 x = wn^2 e, exact for a zero-order-hold input."""
    wn = 2 * np.pi * fn
    b, a, _ = signal.cont2discrete(([wn**2], [1, 2 * zeta * wn, wn**2]), 1 / fs, method="zoh")
    return signal.lfilter(np.ravel(b), np.ravel(a), e)


def _backend(name):
    if name == "sdypy":
        pytest.importorskip("sdypy.EMA")
    return name


@pytest.mark.parametrize("backend", ["sdypy", "own"])
@pytest.mark.parametrize(("fn", "zeta"), [(100.0, 0.02), (260.0, 0.05)])
def test_frf_of_sdof_recovers_frequency_and_damping(fn, zeta, backend):
    fs = 2000.0
    rng = np.random.default_rng(1)
    e = rng.standard_normal(int(300 * fs))  # random excitation
    x = _sdof(fn, zeta, fs, e) + 0.01 * rng.standard_normal(e.size)  # measurement noise
    frf = h1_estimate(e, x, fs, resolution_Hz=0.1)
    # H1 magnitude at the natural frequency of a base-excited SDOF ~ 1 / (2 zeta)
    i = np.argmin(np.abs(frf.frequency_Hz - fn))
    assert abs(np.abs(frf.h1[i]) * 2 * zeta - 1) < 0.05
    poles = identify_poles(frf, 0.2 * fn, 3 * fn, max_order=10, backend=_backend(backend))
    modes = identified_modes(poles)
    assert len(modes) == 1
    assert modes[0].frequency_Hz == pytest.approx(fn, rel=0.02)
    assert modes[0].damping_ratio == pytest.approx(zeta, rel=0.02)


@pytest.mark.parametrize("backend", ["sdypy", "own"])
def test_frf_of_two_modes_finds_both(backend):
    fs = 4000.0
    rng = np.random.default_rng(2)
    e = rng.standard_normal(int(200 * fs))
    x = _sdof(300.0, 0.03, fs, e) + 0.5 * _sdof(700.0, 0.02, fs, e)
    frf = h1_estimate(e, x, fs, resolution_Hz=0.25)
    modes = identified_modes(
        identify_poles(frf, 100.0, 1200.0, max_order=16, backend=_backend(backend))
    )
    found = sorted(m.frequency_Hz for m in modes)
    assert len(found) == 2
    assert found[0] == pytest.approx(300.0, rel=0.02)
    assert found[1] == pytest.approx(700.0, rel=0.02)


def test_h1_refuses_a_segment_longer_than_the_record():
    with pytest.raises(ValueError, match="resolution"):
        h1_estimate(np.ones(100), np.ones(100), 1000.0, resolution_Hz=1.0)


def test_kv_of_a_synthetic_force_with_a_known_peak():
    fs, f_mesh, f_static = 100_000.0, 5000.0, 2325.6
    t = np.arange(int(0.1 * fs) + 1) / fs
    fm = np.full_like(t, f_mesh)
    force = f_static * (1 + 0.1 * np.sin(2 * np.pi * f_mesh * t))
    # one isolated peak of 1.8 x static inside window 12 (20 periods = 4 ms per window)
    k = int(0.05 * fs)
    force[k] = 1.8 * f_static
    c = windowed_kv(mesh_phase(t, fm), fm, force, f_static, periods=20)
    assert len(c.kv) == 25
    assert np.argmax(c.kv) == 12
    assert c.kv.max() == pytest.approx(1.8, rel=1e-12)
    others = np.delete(c.kv, 12)
    assert np.allclose(others, 1.1, atol=2e-3)
    assert np.all(c.contact_loss == 0)


def test_kv_windows_follow_a_ramping_mesh_frequency():
    fs = 50_000.0
    t = np.arange(int(1.0 * fs)) / fs
    fm = 1000.0 + 1000.0 * t  # 1000 -> 2000 Hz: 1500 periods in 1 s
    c = windowed_kv(mesh_phase(t, fm), fm, np.ones_like(t), 1.0, periods=10)
    assert len(c.kv) == 149  # the phase integral stops just short of 1500 periods
    assert c.mesh_frequency_Hz[0] == pytest.approx(1000 + 1000 * 0.005, rel=0.01)


def test_contact_loss_intervals_and_back_side_impacts():
    t = np.linspace(0, 1, 1001)
    fm = 1000 + 1000 * t
    state = np.ones(t.size, np.int8)
    state[100:110] = 0  # 10 samples = 9 ms... separated
    state[500:520] = 0
    state[505:508] = -1  # a back-side impact inside the second separation
    seps = separations(t, fm, state)
    assert len(seps) == 2
    assert seps[0].duration_s == pytest.approx(0.010)
    assert seps[0].state == 0 and seps[1].state == -1
    bands = separation_bands(seps, gap_Hz=20.0)
    assert len(bands) == 2
    assert bands[1][3] == 1
    c = windowed_kv(mesh_phase(t, fm), fm, np.ones_like(t), 1.0, periods=100, contact_state=state)
    assert c.back_side_impacts.sum() == 1
    assert c.contact_loss.max() > 0


def test_peak_frequency_from_a_kv_table():
    f = np.linspace(1400, 9800, 500)
    kv = 1 + np.exp(-(((f - 6200) / 50) ** 2)) + 0.5 * np.exp(-(((f - 3000) / 50) ** 2))
    table = {"mesh_frequency_Hz": f, "kv": kv}
    assert peak_frequency(table) == pytest.approx(6200, abs=10)
    assert peak_frequency(table, f_max_Hz=5000) == pytest.approx(3000, abs=10)


def test_poincare_of_a_periodic_signal_is_one_point():
    fs, f_mesh = 200_000.0, 6533.3
    t = np.arange(int(0.05 * fs)) / fs
    te = 3.0 + np.cos(2 * np.pi * f_mesh * t + 0.3) + 0.2 * np.sin(4 * np.pi * f_mesh * t)
    pm = poincare_section(t, np.full_like(t, f_mesh), te, skip_s=0.01)
    assert len(pm.time_s) > 200
    assert distinct_points(pm) == 1
    # the point is the signal and its analytic derivative at phase 0
    assert np.allclose(pm.te_um, 3.0 + np.cos(0.3), atol=1e-6)
    rate = -2 * np.pi * f_mesh * np.sin(0.3) + 0.2 * 4 * np.pi * f_mesh
    assert np.allclose(pm.te_rate_um_per_s, rate, rtol=2e-3)


def test_poincare_of_a_period_two_signal_is_two_points():
    fs, f_mesh = 200_000.0, 5000.0
    t = np.arange(int(0.05 * fs)) / fs
    te = np.cos(2 * np.pi * f_mesh * t) + 0.5 * np.cos(np.pi * f_mesh * t)  # subharmonic
    pm = poincare_section(t, np.full_like(t, f_mesh), te, skip_s=0.005)
    assert distinct_points(pm) == 2


def test_waterfall_follows_the_mesh_order():
    fs = 40_000.0
    t = np.arange(int(1.0 * fs)) / fs
    fm = 2000 + 4000 * t
    phase = np.cumsum(fm) / fs
    acc = np.sin(2 * np.pi * phase)
    wf = waterfall(t, fm, acc, fs, window_s=0.02)
    ridge = wf.frequency_Hz[np.argmax(wf.amplitude, axis=0)]
    assert np.allclose(ridge, wf.mesh_frequency_Hz, atol=2 / 0.02)

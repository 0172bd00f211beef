"""Order-domain (time-synchronous) averaging of strain-gauge records.

A root gauge sees its tooth pass through the mesh once per gear turn. The raw
peak-to-peak of a noisy record grows with its length and with the noise, and
at speed the peak falls between samples; the rig's way is to average the
passages first and read the peak of the average. Steps (README, "Your own gauge
records"):

1. **Turn marks.** The passage itself is the once-per-turn mark: a smoothed
   envelope of the signal gives one rough mark per turn (the nominal turn
   period, from the mesh frequency, only bounds the search), then every mark is
   refined by matching its passage to the average passage (least squares over a
   sub-sample shift). With ``marks="constant_speed"`` the turns are cut at the
   nominal period instead.
2. **Angle of every sample.** The gear angle is linear in time between two marks
   (the speed may drift from turn to turn, not within a turn); each full turn is
   a window of one turn centred on its passage.
3. **Average on a common angle grid.** The samples of all turns are binned by
   angle (``n_teeth * points_per_mesh_period`` bins per turn). Because the
   sample instants fall at a different sub-sample angle on every turn, the bins
   fill densely even when a turn has only ~15 samples per mesh period
   (equivalent-time sampling), so the average resolves a corner that lies
   between the samples of any single turn. A Gaussian kernel of
   ``smoothing_bins`` bins (kernel-weighted mean of the binned samples) sets the
   angular resolution and the noise left in the average.
4. **Peaks between grid points** by a parabola through the extreme bin and its
   neighbours (a local fit).
5. **Uncertainty.** Bootstrap over turns (turns are resampled with
   replacement, in at most ``max_groups`` groups of consecutive turns for long
   records): the percentile spread gives the confidence interval, and the mean
   shift of the replicates estimates the upward bias that noise gives a maximum
   (subtracted: the basic bootstrap estimate). The noise per sample (scatter
   inside the bins) and the noise floor of the average (RMS bootstrap spread of
   the averaged curve) are reported.

Limits: the gauge signal must repeat from turn to turn (a once-per-turn event
that dominates the record); the speed is taken constant within a turn; with
exactly synchronous sampling (an integer number of samples per turn and no
drift) the bins do not fill and the resolution falls back to the sample spacing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage, signal


class TurnError(ValueError):
    """A record cannot be cut into gear turns (too short, or no once-per-turn passage)."""


@dataclass
class TurnMarks:
    """Once-per-turn marks of a record."""

    times_s: np.ndarray  # time of each passage (refined), s
    method: str  # "signal" or "constant_speed"
    nominal_turn_s: float

    @property
    def turn_periods_s(self) -> np.ndarray:
        return np.diff(self.times_s)

    def speed_drift(self) -> float:
        """Relative change of the speed over the record (linear fit of the turn periods)."""
        p = self.turn_periods_s
        if p.size < 3:
            return 0.0
        k = np.arange(p.size)
        slope = np.polyfit(k, p, 1)[0]
        return float(-slope * (p.size - 1) / np.mean(p))


@dataclass
class OrderAverage:
    """The averaged passage of one gauge over one record, and its statistics."""

    angle_deg: np.ndarray  # turn angle, 0 = the passage's mark, in [-180, 180)
    mean: np.ndarray  # kernel-smoothed average (microstrain)
    band_lo: np.ndarray  # 2.5th percentile of the individual passages
    band_hi: np.ndarray  # 97.5th percentile
    n_turns: int
    pp_raw: float  # peak-to-peak of the average
    pp: float  # bias-corrected (basic bootstrap)
    pp_ci: tuple[float, float]
    pp_boot: np.ndarray = field(repr=False)  # bootstrap replicates of pp_raw
    noise_rms_microstrain: float = 0.0  # per sample
    noise_floor_microstrain: float = 0.0  # RMS over the turn of the average's bootstrap spread
    samples_per_mesh_period: float = 0.0
    mesh_frequency_Hz: float = 0.0  # from the marks
    speed_drift: float = 0.0
    marks: str = ""
    empty_bin_fraction: float = 0.0


# ----------------------------------------------------------------------------- marks


def _phase(t: np.ndarray, marks: np.ndarray) -> np.ndarray:
    """Turn phase (turns) at the times ``t``: k at mark k, linear between marks and beyond."""
    k = np.arange(marks.size, dtype=float)
    ph = np.interp(t, marks, k)
    lo, hi = t < marks[0], t > marks[-1]
    ph[lo] = (t[lo] - marks[0]) / (marks[1] - marks[0])
    ph[hi] = k[-1] + (t[hi] - marks[-1]) / (marks[-1] - marks[-2])
    return ph


def rough_marks(
    x: np.ndarray, fs: float, turn_s: float, mesh_period_s: float, name: str = ""
) -> np.ndarray:
    """One mark per turn: the peak of the smoothed |x - far field| envelope (times, s)."""
    n_turn = turn_s * fs
    dev = np.abs(x - np.median(x))
    width = max(int(round(mesh_period_s * fs)), 1)
    env = ndimage.uniform_filter1d(dev, width, mode="nearest")
    m = max(int(n_turn), 1)
    nb = max(env.size // m, 1)
    blocks = env[: nb * m].reshape(nb, -1) if env.size >= m else env[None, :]
    top = float(np.median(blocks.max(axis=1)))  # a typical passage's envelope peak
    floor = float(np.median(env))
    peaks, _ = signal.find_peaks(
        env, height=floor + 0.5 * (top - floor), distance=max(int(0.6 * n_turn), 1)
    )
    # a passage cut by the start or the end of the record can sit off the turn spacing
    while peaks.size > 2 and abs((peaks[1] - peaks[0]) / n_turn - 1.0) > 0.25:
        peaks = peaks[1:]
    while peaks.size > 2 and abs((peaks[-1] - peaks[-2]) / n_turn - 1.0) > 0.25:
        peaks = peaks[:-1]
    if peaks.size < 2:
        raise TurnError(
            f"{name}: found {peaks.size} once-per-turn passage(s) in the record; need at least "
            f"2 (nominal turn {turn_s * 1e3:.4g} ms from the mesh frequency)"
        )
    periods = np.diff(peaks) / fs
    bad = np.abs(periods / turn_s - 1.0) > 0.25
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise TurnError(
            f"{name}: passages {periods[i] * 1e3:.4g} ms apart (turn {i + 1}) where the mesh "
            f"frequency gives a turn of {turn_s * 1e3:.4g} ms: the mesh frequency (config or "
            f"file) does not match the record, or the gauge signal has no clear once-per-turn "
            f"passage"
        )
    # sub-sample: parabola through the envelope peak
    a, b, c = env[peaks - 1], env[peaks], env[np.minimum(peaks + 1, env.size - 1)]
    den = a - 2 * b + c
    off = np.where(np.abs(den) > 0, 0.5 * (a - c) / np.where(den == 0, 1, den), 0.0)
    return (peaks + np.clip(off, -0.5, 0.5)) / fs


# ----------------------------------------------------------------------------- binning


def _kernel(bins: float) -> np.ndarray:
    if bins <= 0:
        return np.ones(1)
    half = int(np.ceil(4 * bins))
    u = np.arange(-half, half + 1)
    return np.exp(-0.5 * (u / bins) ** 2)


def _circ_smooth(a: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Circular convolution of the last axis with a centred kernel (FFT)."""
    n = a.shape[-1]
    k = np.zeros(n)
    half = kernel.size // 2
    k[: half + 1] = kernel[half:]
    k[n - half :] = kernel[:half]
    return np.fft.irfft(np.fft.rfft(a, axis=-1) * np.fft.rfft(k), n=n, axis=-1)


def _ratio(s: np.ndarray, c: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    num, den = _circ_smooth(s, kernel), _circ_smooth(c, kernel)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 1e-9 * kernel.sum(), num / den, np.nan)


def _extreme(y: np.ndarray, sign: float) -> np.ndarray:
    """Max (sign=+1) or min (-1) of each row, refined by a parabola through 3 bins."""
    z = sign * y
    z = np.where(np.isnan(z), -np.inf, z)
    i = np.argmax(z, axis=-1)
    n = y.shape[-1]
    rows = np.arange(y.shape[0])
    a, b, c = z[rows, (i - 1) % n], z[rows, i], z[rows, (i + 1) % n]
    den = a - 2 * b + c
    ok = np.isfinite(a) & np.isfinite(c) & (den < 0)
    peak = np.where(ok, b - 0.125 * (a - c) ** 2 / np.where(ok, den, -1.0), b)
    return sign * peak


def _pp(y: np.ndarray) -> np.ndarray:
    y = np.atleast_2d(y)
    return _extreme(y, 1.0) - _extreme(y, -1.0)


@dataclass
class _Binned:
    sums: np.ndarray  # (groups, G)
    counts: np.ndarray  # (groups, G)
    sq: np.ndarray  # (G,) sum of squares
    n_turns: int
    first_turn: int


def _bin_turns(
    t: np.ndarray, x: np.ndarray, marks: np.ndarray, grid: int, max_groups: int, chunk: int
) -> tuple[_Binned, np.ndarray]:
    """Bin the samples of every full turn by angle; returns the bins and the full turns' ids."""
    ph_first = _phase(t[:1], marks)[0]
    ph_last = _phase(t[-1:], marks)[0]
    k0 = int(np.ceil(ph_first + 0.5))  # first turn whose window [k-0.5, k+0.5) is recorded
    k1 = int(np.floor(ph_last - 0.5))
    n_turns = max(k1 - k0 + 1, 0)
    turns = np.arange(k0, k1 + 1)
    if n_turns == 0:
        return _Binned(np.zeros((0, grid)), np.zeros((0, grid)), np.zeros(grid), 0, k0), turns
    n_groups = min(n_turns, max_groups)
    sums = np.zeros(n_groups * grid)
    counts = np.zeros(n_groups * grid)
    sq = np.zeros(grid)
    for a in range(0, t.size, chunk):  # chunks bound the temporaries of long records
        ph = _phase(t[a : a + chunk], marks) + 0.5
        k = np.floor(ph).astype(np.int64)
        keep = (k >= k0 + 0) & (k <= k1)
        j = np.minimum(((ph - k) * grid).astype(np.int64), grid - 1)
        g = ((k - k0) * n_groups) // n_turns
        idx = (g * grid + j)[keep]
        y = x[a : a + chunk][keep]
        sums += np.bincount(idx, weights=y, minlength=sums.size)
        counts += np.bincount(idx, minlength=counts.size)
        sq += np.bincount(j[keep], weights=y * y, minlength=grid)
    shape = (n_groups, grid)
    return _Binned(sums.reshape(shape), counts.reshape(shape), sq, n_turns, k0), turns


def _refine_marks(
    t: np.ndarray,
    x: np.ndarray,
    marks: np.ndarray,
    grid: int,
    kernel: np.ndarray,
    fs: float,
    half_window_turn: float,
    search_turn: float,
) -> np.ndarray:
    """Shift every mark so that its passage best matches the average passage (least squares)."""
    b, _ = _bin_turns(t, x, marks, grid, 1, 1 << 20)
    if b.n_turns == 0:
        return marks
    tmpl = _ratio(b.sums.sum(0), b.counts.sum(0), kernel)
    tmpl = np.where(np.isnan(tmpl), np.nanmean(tmpl), tmpl)
    u_grid = (np.arange(grid) + 0.5) / grid - 0.5  # turn fraction, 0 at the mark
    # samples within the passage window of every mark, all marks at once (blocks bound memory)
    n = marks.size
    m_idx = np.arange(n)
    prev, nxt = np.maximum(m_idx - 1, 0), np.minimum(m_idx + 1, n - 1)
    p_local = (marks[nxt] - marks[prev]) / (nxt - prev)  # turn period about each mark
    w = int(np.ceil(half_window_turn * np.median(p_local) * fs))
    offs = np.arange(-w, w + 1)
    shifts = np.linspace(-search_turn, search_turn, 33)
    new = marks.copy()
    block = max(1, 400_000 // offs.size)
    for a in range(0, n, block):
        sl = slice(a, min(a + block, n))
        c = np.rint((marks[sl] - t[0]) * fs).astype(np.int64)
        idx = c[:, None] + offs[None, :]
        ok = (idx >= 0) & (idx < t.size)
        idx = np.clip(idx, 0, t.size - 1)
        u = (t[idx] - marks[sl, None]) / p_local[sl, None]
        yy = x[idx]
        cost = np.empty((shifts.size, idx.shape[0]))
        for i, sh in enumerate(shifts):
            model = np.interp(u - sh, u_grid, tmpl, period=1.0)
            cost[i] = np.sum(np.where(ok, (yy - model) ** 2, 0.0), axis=1)
        i = np.argmin(cost, axis=0)
        d = shifts[i]
        inner = (i > 0) & (i < shifts.size - 1)
        cols = np.arange(i.size)
        ii = np.clip(i, 1, shifts.size - 2)
        a0, b0, c0 = cost[ii - 1, cols], cost[ii, cols], cost[ii + 1, cols]
        den = a0 - 2 * b0 + c0
        good = inner & (den > 0) & (ok.sum(axis=1) >= 8)
        frac = np.where(good, 0.5 * (a0 - c0) / np.where(den > 0, den, 1.0), 0.0)
        d = np.where(ok.sum(axis=1) >= 8, d + frac * (shifts[1] - shifts[0]), 0.0)
        new[sl] = marks[sl] + d * p_local[sl]
    return new


# ----------------------------------------------------------------------------- average


def order_average(
    t: np.ndarray,
    x: np.ndarray,
    fs: float,
    mesh_frequency_Hz: float,
    n_teeth: int,
    *,
    marks: str = "signal",
    points_per_mesh_period: int = 128,
    smoothing_bins: float = 0.5,
    min_full_turns: int = 3,
    bootstrap: int = 1000,
    confidence: float = 0.95,
    max_groups: int = 200,
    seed: int = 0,
    name: str = "",
    chunk: int = 1 << 20,
) -> OrderAverage:
    """Time-synchronous average of one gauge's record and its peak-to-peak statistics.

    Parameters
    ----------
    t, x
        Sample times (s) and gauge reading (microstrain).
    fs
        Sample rate, Hz.
    mesh_frequency_Hz
        Nominal mesh frequency (config or file): turn period = ``n_teeth / mesh_frequency_Hz``.
    marks
        ``"signal"`` (once-per-turn marks found in the signal: follows a drifting speed) or
        ``"constant_speed"`` (turns cut at the nominal period).
    min_full_turns
        Fewer full turns raise :class:`TurnError` naming ``name`` and the count.

    Raises
    ------
    TurnError
        Too few full turns, or no once-per-turn passage matching the mesh frequency.
    """
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    turn_s = n_teeth / mesh_frequency_Hz
    grid = int(n_teeth * points_per_mesh_period)
    kernel = _kernel(smoothing_bins)
    duration = t[-1] - t[0] + 1.0 / fs
    if duration < min_full_turns * turn_s:
        raise TurnError(
            f"{name}: {duration / turn_s:.2f} gear turns in the record "
            f"({duration:.4g} s at {mesh_frequency_Hz:g} Hz mesh frequency); "
            f"need at least {min_full_turns} full turns"
        )
    if marks == "signal":
        mk = rough_marks(x, fs, turn_s, 1.0 / mesh_frequency_Hz, name)
        # search +-max(3 samples, 1/8 mesh period), then 1/8 of that around the first match
        search = max(3.0 / (turn_s * fs), 0.125 / n_teeth)
        for s in (search, search / 8.0):
            mk = _refine_marks(t, x, mk, grid, kernel, fs, 3.0 / n_teeth + 4.0 / (turn_s * fs), s)
    elif marks == "constant_speed":
        n = int(np.floor(duration / turn_s)) + 2
        mk = t[0] + turn_s * np.arange(-1, n)
    else:
        raise ValueError(f"marks must be 'signal' or 'constant_speed', not {marks!r}")
    binned, turns = _bin_turns(t, x, mk, grid, max_groups, chunk)
    if binned.n_turns < min_full_turns:
        raise TurnError(
            f"{name}: {binned.n_turns} full gear turn(s) in the record; need at least "
            f"{min_full_turns} (analysis.gauges.min_full_turns)"
        )
    s_tot, c_tot = binned.sums.sum(0), binned.counts.sum(0)
    mean = _ratio(s_tot, c_tot, kernel)
    if marks == "constant_speed":  # put the passage at angle 0, as the signal marks do
        dev = np.abs(np.nan_to_num(mean - np.nanmedian(mean)))
        shift = grid // 2 - int(np.argmax(_circ_smooth(dev, _kernel(points_per_mesh_period))))
        binned.sums = np.roll(binned.sums, shift, axis=1)
        binned.counts = np.roll(binned.counts, shift, axis=1)
        binned.sq = np.roll(binned.sq, shift)
        s_tot, c_tot = binned.sums.sum(0), binned.counts.sum(0)
        mean = _ratio(s_tot, c_tot, kernel)
    pp_raw = float(_pp(mean)[0])
    # noise per sample: scatter of the samples about their bin's mean
    occupied = c_tot > 0
    resid = binned.sq[occupied] - s_tot[occupied] ** 2 / c_tot[occupied]
    dof = max(c_tot.sum() - occupied.sum(), 1)
    noise = float(np.sqrt(max(resid.sum(), 0.0) / dof))
    rng = np.random.default_rng(seed)
    alpha = 0.5 * (1.0 - confidence)
    # (a) bootstrap over (groups of) turns: everything that varies from turn to turn;
    # smoothing is linear, so the groups are smoothed once and the replicates only re-weighted
    ng = binned.sums.shape[0]
    tiny = 1e-9 * kernel.sum()
    # the extremes of a replicate stay near those of the average: only those bins are needed
    c_all = _circ_smooth(c_tot, kernel)
    occ = c_all > tiny
    spread = noise / np.sqrt(max(float(np.median(c_all[occ])) / kernel.max(), 1.0))
    delta = min(max(0.1 * pp_raw, 10.0 * spread), 0.3 * pp_raw)
    near = (mean >= np.nanmax(mean) - delta) | (mean <= np.nanmin(mean) + delta)
    cols = np.flatnonzero(ndimage.binary_dilation(np.nan_to_num(near), iterations=2))
    s_sm = _circ_smooth(binned.sums, kernel)[:, cols]
    c_sm = _circ_smooth(binned.counts, kernel)[:, cols]
    boot = []
    for a in range(0, bootstrap, 200):
        w = rng.multinomial(ng, np.full(ng, 1.0 / ng), size=min(200, bootstrap - a)) * 1.0
        num, den = w @ s_sm, w @ c_sm
        with np.errstate(invalid="ignore", divide="ignore"):
            boot.append(_pp(np.where(den > tiny, num / den, np.nan)))
    pp_boot = np.concatenate(boot)
    # (b) the measured white noise alone, added to the average (well defined with few turns):
    # its mean shift is the upward bias that noise gives a maximum, its spread the noise floor
    # noise of the smoothed average per bin: noise^2 sum(k^2 c) / (sum(k c))^2
    with np.errstate(invalid="ignore", divide="ignore"):
        var = np.where(occ, noise**2 * _circ_smooth(c_tot, kernel**2) / c_all**2, 0.0)
    floor = float(np.sqrt(np.mean(var)))
    half = kernel.size // 2
    taps = np.arange(-half, half + 1)
    ext = np.unique((cols[:, None] + taps[None, :]) % grid)  # bins the kept ones draw on
    pos = np.searchsorted(ext, (cols[:, None] + taps[None, :]) % grid)
    sd = noise * np.sqrt(c_tot[ext])
    sim = []
    for a in range(0, bootstrap, 200):
        e = rng.standard_normal((min(200, bootstrap - a), ext.size)) * sd
        de = np.zeros((e.shape[0], cols.size))
        for m, w in enumerate(kernel):
            de += w * e[:, pos[:, m]]
        with np.errstate(invalid="ignore", divide="ignore"):
            de = np.where(occ[cols], de / c_all[cols], 0.0)
        sim.append(_pp(mean[cols] + de))
    pp_sim = np.concatenate(sim)
    pp = pp_raw - (float(np.mean(pp_sim)) - pp_raw)
    # interval: the wider of the two spreads on each side, about the bias-corrected value
    lo_b, hi_b = np.quantile(pp_boot, [alpha, 1.0 - alpha]) - np.mean(pp_boot)
    lo_s, hi_s = np.quantile(pp_sim, [alpha, 1.0 - alpha]) - np.mean(pp_sim)
    ci = (pp - max(hi_b, hi_s), pp - min(lo_b, lo_s))
    band_lo, band_hi = _passage_band(t, x, mk, turns, grid, 200)
    if marks == "constant_speed":
        band_lo, band_hi = np.roll(band_lo, shift), np.roll(band_hi, shift)
    angle = 360.0 * ((np.arange(grid) + 0.5) / grid - 0.5)
    periods = np.diff(mk)
    return OrderAverage(
        angle_deg=angle,
        mean=mean,
        band_lo=band_lo,
        band_hi=band_hi,
        n_turns=binned.n_turns,
        pp_raw=pp_raw,
        pp=pp,
        pp_ci=ci,
        pp_boot=pp_boot,
        noise_rms_microstrain=noise,
        noise_floor_microstrain=floor,
        samples_per_mesh_period=fs / mesh_frequency_Hz,
        mesh_frequency_Hz=float(n_teeth / np.mean(periods)),
        speed_drift=TurnMarks(mk, marks, turn_s).speed_drift() if marks == "signal" else 0.0,
        marks=marks,
        empty_bin_fraction=float(np.mean(c_tot == 0)),
    )


def _passage_band(
    t: np.ndarray, x: np.ndarray, marks: np.ndarray, turns: np.ndarray, grid: int, most: int
) -> tuple[np.ndarray, np.ndarray]:
    """2.5-97.5 % band of the individual passages (each linearly interpolated on the grid)."""
    u = (np.arange(grid) + 0.5) / grid - 0.5
    pick = turns[np.unique(np.linspace(0, turns.size - 1, min(most, turns.size)).astype(int))]
    rows = []
    for k in pick:
        tt = np.interp(k + u, np.arange(marks.size), marks)
        lo_ = k - 0.5 < 0
        hi_ = k + 0.5 > marks.size - 1
        if lo_ or hi_:  # window extends beyond the first/last mark: extrapolate the period
            p = marks[1] - marks[0] if lo_ else marks[-1] - marks[-2]
            ref = marks[0] if lo_ else marks[-1]
            kk = 0 if lo_ else marks.size - 1
            tt = np.where((k + u < 0) | (k + u > marks.size - 1), ref + (k + u - kk) * p, tt)
        rows.append(np.interp(tt, t, x))
    r = np.array(rows)
    return np.percentile(r, 2.5, axis=0), np.percentile(r, 97.5, axis=0)


def kv_ratio(
    speed: OrderAverage, reference: OrderAverage
) -> tuple[float, tuple[float, float], float]:
    """K_V = pp at speed / pp at reference: (bias-corrected value, interval, ratio of the raw pp).

    The interval combines the two records' relative half-widths in quadrature (the
    records are independent).
    """
    kv = speed.pp / reference.pp
    s_lo, s_hi = 1.0 - speed.pp_ci[0] / speed.pp, speed.pp_ci[1] / speed.pp - 1.0
    r_lo, r_hi = 1.0 - reference.pp_ci[0] / reference.pp, reference.pp_ci[1] / reference.pp - 1.0
    lo, hi = np.hypot(s_lo, r_hi), np.hypot(s_hi, r_lo)
    return kv, (kv * (1.0 - lo), kv * (1.0 + hi)), speed.pp_raw / reference.pp_raw


def replay_record(
    angle_deg: np.ndarray,
    gauge_microstrain: np.ndarray,
    mesh_frequency_Hz: float,
    duration_s: float,
    n_teeth: int,
    fs_Hz: float = 100_000.0,
    scale: float = 1.0,
    noise_microstrain: float = 0.0,
    drift: float = 0.0,
    start_deg: float = 0.0,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """A gauge record replayed from a signal over one turn (periodic linear interpolation).

    The mesh frequency ramps linearly by ``drift`` (relative) over the record, centred on
    ``mesh_frequency_Hz``; ``scale`` multiplies the deviation from the far-field reading;
    Gaussian noise of ``noise_microstrain`` (standard deviation) is added.
    """
    t = np.arange(int(round(duration_s * fs_Hz))) / fs_Hz
    f_turn = mesh_frequency_Hz / n_teeth
    # angle = 360 f_turn (t + drift (t^2 / (2 T) - t / 2)): speed ramps from (1-d/2) to (1+d/2)
    ang = start_deg + 360.0 * f_turn * (t + drift * (t * t / (2.0 * duration_s) - 0.5 * t))
    far = float(np.median(gauge_microstrain))
    g = np.interp(ang % 360.0, angle_deg, gauge_microstrain, period=360.0)
    x = far + scale * (g - far)
    if noise_microstrain:
        x = x + noise_microstrain * np.random.default_rng(seed).standard_normal(t.size)
    return t, x

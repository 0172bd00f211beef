"""Waterfall (spectrogram) of the test gears' angular acceleration along a survey."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal


@dataclass
class Waterfall:
    frequency_Hz: np.ndarray  # spectrum frequency axis
    mesh_frequency_Hz: np.ndarray  # mesh frequency at each window centre
    amplitude: np.ndarray  # |STFT|, shape (n_frequency, n_windows)


def waterfall(
    time_s: np.ndarray,
    mesh_frequency_Hz: np.ndarray,
    accel: np.ndarray,
    fs_Hz: float,
    window_s: float,
    max_frequency_Hz: float | None = None,
) -> Waterfall:
    """STFT amplitude of ``accel`` (Hann windows of ``window_s``, 50 % overlap) per window."""
    nperseg = int(round(window_s * fs_Hz))
    if nperseg < 16 or nperseg > len(accel):
        raise ValueError(
            f"waterfall window {window_s} s = {nperseg} samples does not fit a record "
            f"of {len(accel)} samples"
        )
    f, tc, z = signal.stft(
        accel, fs=fs_Hz, nperseg=nperseg, noverlap=nperseg // 2, boundary=None, padded=False
    )
    fm = np.interp(tc + time_s[0], time_s, mesh_frequency_Hz)
    amp = np.abs(z)
    if max_frequency_Hz is not None:
        sel = f <= max_frequency_Hz
        f, amp = f[sel], amp[sel]
    return Waterfall(f, fm, amp)

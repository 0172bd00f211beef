"""The published law at a lowered preload: which branch the survey is on near 1650 Hz, and why.

The reproduction's preload surveys (configs/paper.yaml, ``analysis.sensitivity.torque_Nm``)
reach K_V of tens near 1650 Hz with back-side impacts at 100 and 75 N m, while a steady run
from rest at the same speed stays at a few F0. This script runs the checks that tell a
branch of the model from an artefact of the numerics or of the K_V window, on the FE tables
of a finished reproduction (``--results``, default ``results/paper``):

1. ``floquet``: the Floquet multipliers of the rig with the test mesh always in contact
   (no free play, rigid mesh phase), over one mesh period, per torque and mesh frequency.
   A multiplier outside the unit circle is a parametric resonance of the secant stiffness.
2. ``branches``: the survey ramped up to a speed near the spike (and down from above it),
   then held at that speed; steady runs from rest with several initial offsets; each with
   the peak force, the back-side impacts and the dominant frequency of the approach.
3. ``reference``: a short window from the survey's state on the spike, by the compiled
   integrator and by ``scipy.integrate.solve_ivp`` (DOP853, the contact switches located
   as terminal events, one smooth law per contact state).

    .venv/bin/python scripts/paper_preload_branches.py [floquet|branches|reference|all]
        [--results results/paper] [--torque-Nm 75] [--frequency-Hz 1648]

Prints one table per check; nothing is written.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dynamics.equations import NumpyRHS  # noqa: E402
from dynamics.floquet import largest_multiplier  # noqa: E402
from dynamics.integrator import integrate  # noqa: E402
from dynamics.kv import windowed_kv  # noqa: E402
from dynamics.reference import solve_with_events  # noqa: E402
from dynamics.setup import prepare  # noqa: E402
from dynamics.statics import rest_contact_mode  # noqa: E402
from pipeline.config import validate  # noqa: E402


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k) or {}, v) if isinstance(v, dict) else v
    return out


def paper_dynamics(torque_Nm: float) -> dict:
    """The ``dynamics`` section of configs/paper.yaml (over config.yaml) at ``torque_Nm``."""
    base = yaml.safe_load((ROOT / "config.yaml").read_text())
    over = yaml.safe_load((ROOT / "configs" / "paper.yaml").read_text())
    cfg = validate(_merge(base, over), run_stage_checks=False)
    d = copy.deepcopy(cfg["dynamics"])
    d["torque_Nm"] = float(torque_Nm)
    d["mesh_model"] = "paper"
    return d


class Inputs:
    """The reproduction's files a run reads (as the sensitivity surveys' rule passes them)."""

    def __init__(self, results: Path):
        self.ltca = str(results / "fem" / "ltca_150Nm.csv")
        self.fa = str(results / "fem" / "force_approach.csv")
        self.pair = str(results / "geometry" / "pair.json")
        self.rig = str(ROOT / "data" / "rig_table4.yaml")

    def setup(self, torque_Nm: float, f0: float, alpha: float, f_max: float, rtol: float):
        return prepare(
            paper_dynamics(torque_Nm), self.ltca, self.fa, self.pair, self.rig,
            f0, alpha, f_max, rtol,
        )  # fmt: skip


# --------------------------------------------------------------------------- 1. Floquet


def cmd_floquet(inp: Inputs, torques, freqs) -> None:
    print("Floquet: largest |multiplier| per mesh period, test mesh bilateral (> 1: unstable)")
    print("torque_Nm  " + "  ".join(f"{f:7.0f}" for f in freqs) + "   k_mean MN/m")
    for T in torques:
        s = inp.setup(T, float(freqs[0]), 0.0, float(max(freqs)), 1e-6)
        rho = [largest_multiplier(s.model, float(f)) for f in freqs]
        k_mean = s.model.law.stiffness.mean() / 1e6
        print(f"{T:9.0f}  " + "  ".join(f"{r:7.4f}" for r in rho) + f"   {k_mean:.2f}")


# --------------------------------------------------------------------------- 2. branches


def ramp(inp: Inputs, T: float, f_from: float, f_to: float, rate: float, rtol: float = 1e-6):
    """Integrate the survey's ramp from rest at ``f_from`` to ``f_to`` (Hz/s ``rate``):
    ``(setup, solution)``; the solution holds the end state."""
    alpha = rate if f_to > f_from else -rate
    s = inp.setup(T, f_from, alpha, max(f_from, f_to), rtol)
    m = s.model
    t1 = (f_to - f_from) / alpha
    sol = integrate(m.system, m.y0, m.mode0, 0.0, t1, s.rtol, s.atol, 0.0, 1.0,
                    n_samples=0, h_max=s.h_max, y_ref=m.y_ref)  # fmt: skip
    return s, sol


def hold(setup, y0, mode0, xi0: float, f_Hz: float, t_run: float, keep_state: bool = False):
    """From a state of a ramp, at constant mesh frequency ``f_Hz`` for ``t_run`` s."""
    m = setup.model
    P = m.system._replace(alpha=0.0, f0=f_Hz, xi0=xi0 - math.floor(xi0),
                          load=m.system.load - m.inertia_load)  # fmt: skip
    return integrate(P, y0, mode0, 0.0, t_run, setup.rtol, setup.atol, 0.0, 1e-5,
                     h_max=setup.h_max, y_ref=m.y_ref, keep_state=keep_state)  # fmt: skip


def describe(sol, f_Hz: float, F0: float, tail_s: float) -> str:
    """Peak force / F0 in the first and the last ``tail_s`` s, back-side impacts in the last,
    the dominant frequency of the approach there over the mesh frequency."""
    t = sol.time_s
    first = t <= t[0] + tail_s
    last = t >= t[-1] - tail_s
    a = sol.approach_m[last]
    spec = np.abs(np.fft.rfft((a - a.mean()) * np.hanning(a.size)))
    fr = np.fft.rfftfreq(a.size, t[1] - t[0])
    f_dom = fr[int(np.argmax(spec[1:])) + 1]
    st = sol.contact_state[last]
    impacts = int(np.sum((st[1:] == -1) & (st[:-1] != -1)))
    phase = f_Hz * (t - t[0])
    kv = windowed_kv(phase, np.full(t.size, f_Hz), sol.mesh_force_N, F0, 10, sol.contact_state)
    return (
        f"F_max/F0 first {sol.mesh_force_N[first].max() / F0:7.2f}, last "
        f"{sol.mesh_force_N[last].max() / F0:7.2f} (K_V windows: max {kv.kv.max():.2f}); "
        f"approach p-p {np.ptp(a) * 1e6:8.1f} um; back-side impacts {impacts:4d}; "
        f"dominant frequency {f_dom:7.1f} Hz = {f_dom / f_Hz:.3f} f_m"
    )


def cmd_branches(inp: Inputs, T: float, f_hold: float, rate: float, t_run: float) -> None:
    print(f"\nBranches at {T:g} N m, {f_hold:g} Hz (survey rate {rate:g} Hz/s; held {t_run} s)")
    tail = min(0.1, t_run / 3)
    for f_from in (1400.0, 1900.0):
        s, sol = ramp(inp, T, f_from, f_hold, rate)
        m = s.model
        P = m.system
        xi = P.xi0 + P.f0 * sol.t_end + 0.5 * P.alpha * sol.t_end**2
        way = "up" if f_from < f_hold else "down"
        # without the mesh phase's feedback the branch has nothing left to bound it
        for gain, t_h in ((P.pgain, t_run), (0.0, min(t_run, 0.2))):
            s.model.system = P._replace(pgain=gain)
            h = hold(s, sol.y_end, sol.mode_end, xi, f_hold, t_h)
            what = "" if gain else f" {t_h:g} s with the mesh phase of the rigid rotation"
            print(f"  ramp {way} {f_from:g} -> {f_hold:g} Hz, then held{what}:")
            print(f"    {describe(h, f_hold, m.static_force_N, min(tail, t_h / 3))}")
        s.model.system = P
    starts = [(1e-3, 0.0)] + [
        (1e-6, x) for x in (0.0, -80.0, -160.0, 80.0, -500.0, -2500.0, 2500.0)
    ]
    for rtol, offset_um in starts:
        s = inp.setup(T, f_hold, 0.0, f_hold, rtol)
        m = s.model
        y0 = m.y0.copy()
        y0[int(m.system.mi[1])] += offset_um * 1e-6 / m.system.mr[1]
        mode0 = rest_contact_mode(m.system, m.law, y0[: m.system.n])
        sol = integrate(m.system, y0, mode0, 0.0, t_run, rtol, s.atol, 0.0, 1e-5,
                        h_max=s.h_max, y_ref=m.y_ref)  # fmt: skip
        print(f"  from rest, offset {offset_um:+6.0f} um, rtol {rtol:g}:")
        print(f"    {describe(sol, f_hold, m.static_force_N, tail)}")


# --------------------------------------------------------------------------- 3. reference


def cmd_reference(inp: Inputs, T: float, f_on: float, rate: float, window_s: float) -> None:
    print(f"\nReference at {T:g} N m: survey state at {f_on:g} Hz, then {window_s * 1e3:g} ms held")
    s, sol = ramp(inp, T, 1400.0, f_on, rate)
    m = s.model
    P = m.system
    t1 = sol.t_end
    xi = P.xi0 + P.f0 * t1 + 0.5 * P.alpha * t1 * t1
    P0 = P._replace(alpha=0.0, f0=f_on, xi0=xi - math.floor(xi), load=P.load - m.inertia_load)
    rtol = 1e-10
    atol = s.atol * (rtol / s.rtol)
    ours = integrate(P0, sol.y_end, sol.mode_end, 0.0, window_s, rtol, atol, 0.0, 1e-5,
                     h_max=s.h_max, y_ref=m.y_ref)  # fmt: skip
    ref = NumpyRHS(P0, m.law, m.M, m.K, m.C)
    w0 = time.perf_counter()
    F_ref, modes, n_ev = solve_with_events(ref, sol.y_end, sol.mode_end, window_s,
                                           ours.time_s, rtol, atol)  # fmt: skip
    F0 = m.static_force_N
    ok = np.isfinite(F_ref)
    same = ok & (modes == ours.contact_state)
    print(f"  compiled: F_max/F0 {ours.mesh_force_N.max() / F0:.3f}, {ours.n_events} events; "
          f"solve_ivp with events: F_max/F0 {np.nanmax(F_ref) / F0:.3f}, {n_ev} events "
          f"[{time.perf_counter() - w0:.0f} s]")  # fmt: skip
    dF = np.max(np.abs(ours.mesh_force_N - F_ref)[same]) / F0
    print(f"  same contact state at {100 * same.mean():.2f} % of the samples; where the same, "
          f"max |dF| / F0 = {dF:.2e}")  # fmt: skip
    print(f"  back-side samples: compiled {int(np.sum(ours.contact_state == -1))}, "
          f"reference {int(np.sum(modes == -1))}")  # fmt: skip


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("check", nargs="?", default="all",
                    choices=("floquet", "branches", "reference", "all"))  # fmt: skip
    ap.add_argument("--results", default="results/paper", type=Path)
    ap.add_argument("--torque-Nm", type=float, default=75.0, help="branches and reference")
    ap.add_argument("--frequency-Hz", type=float, default=1648.0, help="branches")
    ap.add_argument("--hold-s", type=float, default=0.5, help="branches: time held at speed")
    ap.add_argument("--reference-Hz", type=float, default=1640.0)
    ap.add_argument("--window-s", type=float, default=0.01, help="reference window")
    args = ap.parse_args(argv)
    inp = Inputs(args.results)
    rate = (9800.0 - 1400.0) / 15.0
    if args.check in ("floquet", "all"):
        cmd_floquet(inp, (150.0, 125.0, 100.0, 75.0, 50.0), np.arange(1500.0, 1801.0, 25.0))
    if args.check in ("branches", "all"):
        cmd_branches(inp, args.torque_Nm, args.frequency_Hz, rate, args.hold_s)
    if args.check in ("reference", "all"):
        cmd_reference(inp, args.torque_Nm, args.reference_Hz, rate, args.window_s)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Figure of the tooth pair in mesh, with the relief magnified and the fillets marked."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from geometry.gear import Gear, GearPair  # noqa: E402
from geometry.kinematics import (  # noqa: E402
    gear_angles,
    line_of_action,
    to_pair_frame,
    unloaded_te,
    unloaded_te_loa,
)
from geometry.profile import flank_rolls, tooth_profile, tooth_rotation  # noqa: E402
from geometry.rack import rotate  # noqa: E402

_COLORS = {"flank": "tab:blue", "fillet": "tab:red", "root": "0.3", "tip": "0.3"}


def _magnified(gear: Gear, factor: float) -> tuple[Gear, float]:
    """The gear with its relief scaled by ``factor`` (capped at a quarter of the top land)."""
    v = gear.relief.v_max_m
    if v <= 0:
        return gear, factor
    factor = min(factor, 0.25 * gear.top_land_m / v)
    return dataclasses.replace(
        gear, relief=dataclasses.replace(gear.relief, v_max_m=v * factor)
    ), factor


def tooth_pair_figure(pair: GearPair, fig_params: dict[str, Any]):
    """Matplotlib figure: teeth in mesh (left), e0 over a mesh cycle and the relief law (right)."""
    mag = float(fig_params["relief_magnification"])
    n_show = int(fig_params["teeth_shown"])
    xi = float(fig_params["mesh_phase"])
    th_a, th_b = (float(t) for t in gear_angles(pair, xi))
    fig = plt.figure(figsize=(11, 6.5), layout="constrained")
    grid = fig.add_gridspec(2, 2, width_ratios=(1.5, 1))
    ax = fig.add_subplot(grid[:, 0])
    used = {}
    for name, theta in (("a", th_a), ("b", th_b)):
        g, used[name] = _magnified(pair.gear(name), mag)
        prof = tooth_profile(g)
        plain = tooth_profile(
            dataclasses.replace(g, relief=dataclasses.replace(g.relief, shape="none"))
        )
        # Teeth nearest the centre line (pair j = tooth j of a and tooth -j of b).
        k_mid = round(th_a * pair.a.teeth / (2 * math.pi))
        ks = [k_mid + d for d in range(-(n_show // 2), n_show - n_show // 2)]
        if name == "b":
            ks = [-k for k in ks]
        for k in ks:
            rot = tooth_rotation(g, k)
            for seg in np.unique(prof.segment):
                pts = to_pair_frame(pair, name, rotate(prof.part(seg), rot), theta)
                kind = seg.split("_")[0]
                label = (
                    f"{kind}"
                    if (name == "a" and k == 0 and seg.endswith(("left", "tip")))
                    else None
                )
                ax.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, color=_COLORS[kind], lw=1.2, label=label)
            for side in ("flank_left", "flank_right"):
                pts = to_pair_frame(pair, name, rotate(plain.part(side), rot), theta)
                ax.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, color="0.6", lw=0.7, ls="--")
    ta, e = line_of_action(pair)
    seg = np.array([ta + e * pair.contact_start_m, ta + e * pair.contact_end_m])
    ax.plot(seg[:, 0] * 1e3, seg[:, 1] * 1e3, color="tab:green", lw=2, label="path of contact")
    t = np.linspace(0, 2 * math.pi, 2000)
    for name in ("a", "b"):
        g = pair.gear(name)
        c = np.array([0.0, 0.0]) if name == "a" else np.array([0.0, pair.center_distance_m])
        for r, ls in ((g.base_radius_m, ":"), (pair.working_pitch_radius_m(name), "-.")):
            ax.plot(
                (c[0] + r * np.cos(t)) * 1e3,
                (c[1] + r * np.sin(t)) * 1e3,
                color="0.75",
                lw=0.6,
                ls=ls,
            )
    ra = pair.working_pitch_radius_m("a")
    span = 0.5 * n_show * pair.a.module_m * math.pi
    ax.set_xlim(-span * 1e3, span * 1e3)
    ax.set_ylim((ra - 0.6 * span) * 1e3, (ra + 0.6 * span) * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(
        f"z = {pair.a.teeth}/{pair.b.teeth}, m = {pair.a.module_m * 1e3:g} mm, xi = {xi:g}\n"
        f"relief x{used['a']:.3g} (a), x{used['b']:.3g} (b); dashed = involute",
        fontsize=10,
    )
    ax.legend(loc="lower right", fontsize=8)

    ax2 = fig.add_subplot(grid[0, 1])
    phases = np.linspace(0, 1, 241)
    ax2.plot(phases, unloaded_te(pair, phases) * 1e6, color="tab:purple", label="rigid contact")
    ax2.plot(
        phases, unloaded_te_loa(pair, phases) * 1e6, color="0.5", ls="--", label="min(v_a + v_b)"
    )
    ax2.legend(fontsize=8)
    ax2.set_xlabel("mesh phase xi (-)")
    ax2.set_ylabel("e0 (um)")
    ax2.set_title(f"unloaded TE (contact ratio {pair.transverse_contact_ratio:.3f})", fontsize=10)
    ax2.grid(alpha=0.3)

    ax3 = fig.add_subplot(grid[1, 1])
    for name, ls in (("a", "-"), ("b", "--")):
        g = pair.gear(name)
        u = flank_rolls(g, 200)
        ax3.plot(np.degrees(u), g.relief.amount(u) * 1e6, ls=ls, label=f"gear {name}")
        ax3.axvline(
            math.degrees(pair.start_of_active_profile_roll_rad(name)), color="0.7", ls=ls, lw=0.8
        )
    ax3.set_xlabel("roll angle (deg)")
    ax3.set_ylabel("tip relief v (um)")
    ax3.set_title("relief along the normal (grey: start of active profile)", fontsize=10)
    ax3.legend(fontsize=8)
    ax3.grid(alpha=0.3)
    return fig

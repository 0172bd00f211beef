"""Test-mesh tables (FE stage or outside): loading, validation, periodic interpolation.

Three dynamic mesh laws are built here (docs/model.md, section 4.4), each as a force
``G(xi, s) >= 0`` of the mesh phase ``xi`` and of the drive-flank compression
``s = a - e(xi)``, where ``a = r_b11 theta_11 + r_b12 theta_12`` is the approach
of the teeth relative to the rigid, perfect-involute conjugate position (the FE
stage's ``lste`` convention) and ``e(xi)`` is the model's excitation:

``linear``
    ``G = k(xi) s`` with ``k = k_tangent`` at the nominal torque and
    ``e(xi) = lste(xi) - F0 / k_tangent(xi)``, so that ``a = lste(xi)`` gives
    exactly ``F = F0 = M / r_b``: the static solution reproduces the FE loaded
    transmission error (at every phase, not only at the table's: ``e`` is
    fitted on a finer grid, :func:`linear_law`). (With ``k_secant`` the same construction would make
    ``e`` constant; the tangent keeps the small-vibration stiffness right.)
``nonlinear``
    ``G`` is the FE force-approach law ``F(xi, a)`` itself with
    ``e(xi) = e0(xi)`` the approach at zero load, so the load-dependent contact
    ratio is kept when the dynamic load rises. It is tabulated on a uniform
    ``s`` grid (monotone PCHIP in the load direction at each phase), with the
    tangent ``dF/ds`` at the nodes, and evaluated as a cubic Hermite in ``s``;
    beyond the largest FE load it continues with the last tangent.

``paper``
    The law as published (the paper's appendix A): ``G = k_secant(xi) s`` with
    ``e(xi) = lste(xi)``, both at the nominal torque. The FE deflection is then in
    the spring *and* in the excitation; its static state is in
    :mod:`dynamics.equations` (``preload: pair``, the published loading, by
    default). Evaluated by the linear law's compiled kernel.

Tables may come from outside the FE stage (another LTCA tool, a digitized curve):
:func:`read_ltca_table` is the one validating reader of every consumer (minimal
columns ``mesh_phase``, ``lste_um`` and ``k_secant_N_per_m`` or
``k_tangent_N_per_m``; ``e0_um`` optional). A table with only one stiffness uses
it for both laws' springs where the other is asked for: the linear law's tangent
falls back to the secant, the paper law's secant to its definition ``F0 / lste``.

Every function of the phase is a periodic interpolating spline (degree 5 by
default, so C4) on a uniform grid (coefficients per segment,
:class:`PeriodicSpline`), cheap to evaluate in compiled code. Non-uniform FE phase grids are
resampled first.

A torque without its own ``ltca_{torque}Nm.csv`` (preload sensitivity) takes
``lste`` and ``k_tangent`` at that load from the force-approach law
(:func:`linear_from_force_approach`).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from formats import force_approach as force_approach_file
from formats import ltca as ltca_file

#: A table may close the period with a last row at mesh_phase 1 that repeats row 1.
PERIOD_CLOSE_RTOL = 1e-6
#: A phase step larger than this multiple of the median step is a gap in the table.
GAP_FACTOR = 1.6
MIN_PHASES = 8
#: Columns of the FE stage's tables that state the pair they belong to (checked when present).
_PAIR_COLUMNS = ("roll_angle_deg", "hub_rotation_rad")


#: Mesh models evaluated as ``k(xi) s`` (the compiled linear kernel).
LINEAR_KERNEL = ("linear", "paper")


class MeshTableError(ValueError):
    """A mesh table is unusable (names the file, column and row at fault)."""


# --------------------------------------------------------------------------- splines


#: Degree of the periodic interpolating splines. Odd; 5 gives C4 functions of the
#: phase, so the 8th-order integrator is not slowed by the knots (with cubic
#: splines, the jumps of the third derivative at the knots made ~60 % of the
#: steps fail the error test; see benchmarks/integrator.py).
SPLINE_DEGREE = 5


@dataclass(frozen=True)
class PeriodicSpline:
    """Periodic interpolating spline of period 1 on a uniform grid ``x0 + i / n``.

    ``coef[i]`` holds the coefficients of segment ``i`` in ascending powers of
    the local coordinate ``u = (x - x0) n - i`` in [0, 1); the degree is
    ``coef.shape[1] - 1`` (:data:`SPLINE_DEGREE` by default, C^(degree-1)).
    """

    coef: np.ndarray
    x0: float = 0.0

    @classmethod
    def fit(
        cls,
        phase: np.ndarray,
        values: np.ndarray,
        n_uniform: int | None = None,
        degree: int = SPLINE_DEGREE,
    ) -> PeriodicSpline:
        """Interpolate ``values`` at ``phase`` (in [0, 1), increasing) periodically."""
        phase = np.asarray(phase, float)
        values = np.asarray(values, float)
        n = len(phase)
        step = 1.0 / n
        uniform = np.allclose(np.diff(phase), step, rtol=1e-6, atol=1e-9)
        if uniform and degree % 2 == 1:
            spline = cls(_uniform_periodic_coef(values, degree), float(phase[0]))
            if n_uniform is None or n_uniform == n:
                return spline
            through = spline
        elif uniform and (n_uniform is None or n_uniform == n):
            return cls(_scipy_uniform_coef(phase, values, degree), float(phase[0]))
        else:
            through = _scipy_periodic_ppoly(phase, values, degree)
        # Resample the periodic spline through the given nodes on a fine uniform grid.
        m = n_uniform or 4 * n
        grid = float(phase[0]) + np.arange(m) / m
        return cls.fit(grid, through(grid), None, degree)

    def __call__(self, x: np.ndarray | float, derivative: int = 0) -> np.ndarray:
        """Value (or first derivative w.r.t. the phase) at ``x``, any real ``x``."""
        x = np.asarray(x, float)
        n, m = self.coef.shape
        u = ((x - self.x0) % 1.0) * n
        i = np.minimum(np.floor(u).astype(np.int64), n - 1)
        u = u - i
        c = self.coef[i]
        if derivative == 0:
            v = c[..., m - 1]
            for p in range(m - 2, -1, -1):
                v = v * u + c[..., p]
            return v
        if derivative == 1:
            v = (m - 1) * c[..., m - 1]
            for p in range(m - 2, 0, -1):
                v = v * u + p * c[..., p]
            return n * v
        raise ValueError("derivative must be 0 or 1")

    def scaled(self, factor: float, offset: float = 0.0) -> PeriodicSpline:
        """The spline of ``factor * f + offset``."""
        coef = self.coef * factor
        coef[:, 0] += offset
        return PeriodicSpline(coef, self.x0)

    def mean(self) -> float:
        """Mean over one period (exact for the piecewise polynomial)."""
        m = self.coef.shape[1]
        return float(np.mean(self.coef @ (1.0 / np.arange(1, m + 1))))


def _bspline_pieces(degree: int) -> np.ndarray:
    """Pieces of the cardinal B-spline of ``degree`` (support [0, degree + 1]).

    Row ``j`` holds the ascending powers of ``u`` of ``B(j + u)``, ``u`` in [0, 1),
    from the truncated-power form ``B(x) = sum_l (-1)^l C(k+1, l) (x - l)_+^k / k!``.
    """
    k = degree
    pieces = np.zeros((k + 1, k + 1))
    for j in range(k + 1):
        for lag in range(j + 1):
            w = (-1) ** lag * math.comb(k + 1, lag) / math.factorial(k)
            a = j - lag  # (a + u)^k expanded in powers of u
            for p in range(k + 1):
                pieces[j, p] += w * math.comb(k, p) * float(a) ** (k - p)
    return pieces


def _uniform_periodic_coef(values: np.ndarray, degree: int) -> np.ndarray:
    """Segment coefficients of the periodic interpolating spline of odd ``degree``.

    On a uniform periodic grid the spline ``sum_m c_m B(x - m)`` (knots at the nodes)
    interpolates when the circulant system ``y_i = sum_j b_j c_(i-j)``, ``b_j = B(j)``,
    holds; an FFT solves it (its symbol has no zero for odd degree). Segment ``i`` is
    then ``sum_j c_(i-j) B(j + u)``. This is the spline of SciPy's ``CubicSpline`` /
    ``make_interp_spline(..., bc_type="periodic")`` (to round-off,
    ``tests/test_periodic_spline_fit.py``), written out because importing
    ``scipy.interpolate`` (which loads ``scipy.optimize`` and ``scipy.special``) cost
    every job that fits a table more than its integration: the default steady job took
    2.13 s of CPU with it, 1.60 s without (``benchmarks/startup.py``, medians of 5).
    """
    n = len(values)
    pieces = _bspline_pieces(degree)
    symbol = np.zeros(n)
    np.add.at(symbol, np.arange(degree + 1) % n, pieces[:, 0])
    c = np.fft.irfft(np.fft.rfft(values) / np.fft.rfft(symbol), n)
    shifted = np.stack([np.roll(c, j) for j in range(degree + 1)])  # c_(i-j) at [j, i]
    return shifted.T @ pieces


def _scipy_periodic_ppoly(phase: np.ndarray, values: np.ndarray, degree: int):
    """SciPy's periodic spline through any grid (imported here: its import is slow)."""
    from scipy.interpolate import CubicSpline, PPoly, make_interp_spline

    x = np.append(phase, phase[0] + 1.0)
    y = np.append(values, values[0])
    if degree == 3:
        return CubicSpline(x, y, bc_type="periodic")
    return PPoly.from_spline(make_interp_spline(x, y, k=degree, bc_type="periodic"))


def _scipy_uniform_coef(phase: np.ndarray, values: np.ndarray, degree: int) -> np.ndarray:
    """:class:`PeriodicSpline` coefficients from SciPy's fit (even degrees)."""
    n = len(phase)
    pp = _scipy_periodic_ppoly(phase, values, degree)
    first = int(np.argmin(np.abs(pp.x - phase[0])))
    c = pp.c[:, first : first + n]  # (degree + 1, n), descending powers of (x - x_i)
    return np.stack([c[degree - p] * (1.0 / n) ** p for p in range(degree + 1)], axis=1)


# --------------------------------------------------------------------------- tables


@dataclass(frozen=True)
class LtcaTable:
    """Loaded-tooth-contact table at one torque (SI: metres, N/m)."""

    phase: np.ndarray
    lste_m: np.ndarray
    e0_m: np.ndarray | None
    k_tangent_N_per_m: np.ndarray | None
    source: str = "ltca"
    k_secant_N_per_m: np.ndarray | None = None
    roll_angle_deg: np.ndarray | None = None
    hub_rotation_rad: np.ndarray | None = None


@dataclass(frozen=True)
class ForceApproachTable:
    """Force-approach law ``a(xi, F)``: ``approach_m[i, j]`` at ``phase[i]``, ``force_N[i][j]``."""

    phase: np.ndarray
    force_N: list[np.ndarray]
    approach_m: list[np.ndarray]
    source: str = "force_approach"


@dataclass(frozen=True)
class MeshLaw:
    """A test-mesh law ready for the integrator (SI units).

    Attributes
    ----------
    model
        ``"linear"``, ``"nonlinear"`` or ``"paper"`` (the linear kernel ``k(xi) s``
        with ``k = k_secant`` and ``e = lste``, :func:`paper_law`).
    excitation
        ``e(xi)`` (m): the drive flank touches when the approach exceeds it.
    stiffness
        ``k(xi)`` (N/m): the linear law's stiffness; for the nonlinear law the
        tangent at the static force (used for the damper and for checks).
    static_force_N
        ``F0 = M / r_b``.
    lste
        Static approach under ``F0``, ``lste(xi)`` (m).
    s_step_m, force_nodes, slope_nodes
        Nonlinear law only: the force ``G(xi, j s_step)`` and its ``dG/ds`` at
        the ``s`` nodes, each a list of periodic splines (coefficient arrays
        stacked as ``(n_s, n_phase, degree + 1)``).
    """

    model: str
    excitation: PeriodicSpline
    stiffness: PeriodicSpline
    static_force_N: float
    lste: PeriodicSpline
    s_step_m: float = 0.0
    force_nodes: np.ndarray | None = None
    slope_nodes: np.ndarray | None = None

    def force(self, xi: np.ndarray | float, s: np.ndarray | float) -> np.ndarray:
        """``G(xi, s)`` (N), NumPy reference evaluation (extended smoothly to ``s < 0``)."""
        xi = np.asarray(xi, float)
        s = np.asarray(s, float)
        if self.model in LINEAR_KERNEL:
            return self.stiffness(xi) * s
        return _table_force_numpy(self, xi, s)


def _table_force_numpy(law: MeshLaw, xi: np.ndarray, s: np.ndarray) -> np.ndarray:
    xi, s = np.broadcast_arrays(xi, s)
    ns = law.force_nodes.shape[0]
    h = law.s_step_m
    x0 = law.excitation.x0
    out = np.empty(xi.shape)
    for idx in np.ndindex(xi.shape):
        x, sv = float(xi[idx]), float(s[idx])
        if sv <= 0.0:
            d0 = PeriodicSpline(law.slope_nodes[0], x0)(x)
            out[idx] = d0 * sv
            continue
        j = int(sv / h)
        if j >= ns - 1:
            fN = PeriodicSpline(law.force_nodes[ns - 1], x0)(x)
            dN = PeriodicSpline(law.slope_nodes[ns - 1], x0)(x)
            out[idx] = fN + dN * (sv - (ns - 1) * h)
            continue
        u = sv / h - j
        f0 = PeriodicSpline(law.force_nodes[j], x0)(x)
        f1 = PeriodicSpline(law.force_nodes[j + 1], x0)(x)
        d0 = PeriodicSpline(law.slope_nodes[j], x0)(x) * h
        d1 = PeriodicSpline(law.slope_nodes[j + 1], x0)(x) * h
        out[idx] = _hermite(f0, f1, d0, d1, u)
    return out


def _hermite(f0, f1, d0, d1, u):
    u2 = u * u
    u3 = u2 * u
    return (
        (2 * u3 - 3 * u2 + 1) * f0
        + (u3 - 2 * u2 + u) * d0
        + (-2 * u3 + 3 * u2) * f1
        + (u3 - u2) * d1
    )


# --------------------------------------------------------------------------- reading


def _read_csv(
    path: Path, columns: tuple[str, ...], optional: tuple[str, ...] = ()
) -> dict[str, np.ndarray]:
    """The numeric ``columns`` (all required) and ``optional`` ones present, by name.

    Errors name the file, the column and the data row (1 = the first row under the
    header; the file line is one more).
    """
    if not path.exists():
        raise MeshTableError(f"mesh table not found: {path}")
    if not path.is_file():
        raise MeshTableError(f"{path}: is a directory, not a mesh table (a CSV file)")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            names = list(reader.fieldnames or [])
            twice = sorted({c for c in names if names.count(c) > 1})
            if twice:
                raise MeshTableError(
                    f"{path}: column(s) {twice} appear more than once in the header; which one "
                    "holds the values is ambiguous (keep one)"
                )
            missing = [c for c in columns if c not in names]
            if missing:
                raise MeshTableError(
                    f"{path}: missing column(s) {missing}; found {reader.fieldnames}"
                )
            present = [c for c in optional if c in (reader.fieldnames or [])]
            rows = list(reader)
    except (UnicodeDecodeError, csv.Error) as exc:
        raise MeshTableError(f"{path}: not a readable CSV table ({exc})") from None
    if not rows:
        raise MeshTableError(f"{path}: no data rows")
    with path.open("rb") as fh:  # a file cut mid-line may still parse (a shortened number)
        fh.seek(-1, 2)
        if fh.read(1) not in (b"\n", b"\r"):
            raise MeshTableError(
                f"{path}: the last line has no line end, so the file was cut short; delete it "
                "and rerun the rule that writes it"
            )
    out = {}
    for c in (*columns, *present):
        vals = np.empty(len(rows))
        for i, r in enumerate(rows):
            cell = r[c]
            if cell is None or not str(cell).strip():
                raise MeshTableError(
                    f"{path}: column {c!r}, data row {i + 1} (line {i + 2}): empty cell (a gap "
                    "in the table)"
                )
            try:
                vals[i] = float(cell)
            except (TypeError, ValueError):
                raise MeshTableError(
                    f"{path}: column {c!r}, data row {i + 1}: not a number ({cell!r})"
                ) from None
        bad = np.flatnonzero(~np.isfinite(vals))
        if bad.size:
            raise MeshTableError(
                f"{path}: column {c!r} has a non-finite value (NaN/inf) at data row {bad[0] + 1}"
            )
        out[c] = vals
    return out


def check_phase_grid(phase: np.ndarray, where: str) -> None:
    """Phases must lie in [0, 1), increase strictly, be enough and have no gap.

    ``mesh_phase`` is the fraction of one mesh period; the rows must cover exactly
    one period (a missing stretch, also at the wrap-around from the last phase to
    the first of the next period, is a gap).
    """
    if len(phase) < MIN_PHASES:
        raise MeshTableError(f"{where}: needs at least {MIN_PHASES} mesh phases, got {len(phase)}")
    if phase.min() < 0.0 or phase.max() >= 1.0:
        raise MeshTableError(
            f"{where}: mesh_phase must lie in [0, 1) (one mesh period, as a fraction of it), "
            f"got range [{phase.min()}, {phase.max()}]"
        )
    d = np.diff(phase)
    dup = np.flatnonzero(d == 0)
    if dup.size:
        i = dup[0]
        raise MeshTableError(
            f"{where}: column 'mesh_phase': duplicate phase {phase[i]} at data rows {i + 1} "
            f"and {i + 2}; mesh_phase must increase strictly"
        )
    bad = np.flatnonzero(d < 0)
    if bad.size:
        i = bad[0]
        raise MeshTableError(
            f"{where}: column 'mesh_phase' not sorted: mesh_phase must increase strictly; "
            f"row {i + 2} ({phase[i + 1]}) follows {phase[i]}"
        )
    steps = np.append(d, phase[0] + 1.0 - phase[-1])
    median = float(np.median(steps))
    gaps = np.flatnonzero(steps > GAP_FACTOR * median)
    if gaps.size:
        i = gaps[0]
        end = phase[i + 1] if i + 1 < len(phase) else phase[0] + 1.0
        span = (
            f"; the phases span [{phase[0]:.6g}, {phase[-1]:.6g}], not one full mesh period"
            if i == len(phase) - 1
            else ""
        )
        raise MeshTableError(
            f"{where}: gap in mesh_phase between {phase[i]:.6g} and {end:.6g} "
            f"(column 'mesh_phase', data row {i + 1}; step {steps[i]:.4g} > {GAP_FACTOR} x "
            f"the median step {median:.4g}){span}; the table misses positions"
        )


def read_ltca_table(path: str | Path, required: tuple[str, ...] = ltca_file.MINIMAL) -> LtcaTable:
    """Read and validate an LTCA table: the one reader of every mesh-table consumer.

    Parameters
    ----------
    path
        CSV with a header row. Columns (docs/mesh-tables.md):
        ``mesh_phase`` (fraction of the mesh period, [0, 1), strictly increasing,
        one period without gaps; a closing row at phase 1 equal to the first row
        is dropped), ``lste_um`` (loaded static transmission error along the line
        of action), ``k_secant_N_per_m`` and/or ``k_tangent_N_per_m`` (> 0) and
        optionally ``e0_um`` (unloaded TE). Other columns are ignored.
    required
        Columns that must be present besides one stiffness column; the FE stage's
        own tables are read with :data:`formats.ltca.DYNAMICS_COLUMNS`.

    Returns
    -------
    LtcaTable
        SI units; a stiffness or ``e0`` absent from the file is ``None``.

    Raises
    ------
    MeshTableError
        Naming the file, the column and the data row at fault.
    """
    path = Path(path)
    names = tuple(dict.fromkeys((*ltca_file.MINIMAL, *required)))
    optional = tuple(
        c for c in (*ltca_file.STIFFNESS, *ltca_file.OPTIONAL, *_PAIR_COLUMNS) if c not in names
    )
    data = _read_csv(path, names, optional)
    if not any(c in data for c in ltca_file.STIFFNESS):
        raise MeshTableError(
            f"{path}: needs a stiffness column, "
            f"{ltca_file.STIFFNESS[0]!r} or {ltca_file.STIFFNESS[1]!r}"
        )
    phase = data["mesh_phase"]
    if len(phase) > 1 and phase[-1] == 1.0 and phase[0] == 0.0:
        # a closed period (digitized curves often repeat the first point at phase 1)
        same = all(
            abs(v[-1] - v[0]) <= PERIOD_CLOSE_RTOL * max(np.abs(v).max(), 1e-300)
            for c, v in data.items()
            if c not in ("mesh_phase", *_PAIR_COLUMNS)
        )
        if not same:
            raise MeshTableError(
                f"{path}: column 'mesh_phase', data row {len(phase)}: phase 1 is phase 0 of the "
                "next period, but this row's values differ from row 1's; drop it or make the "
                "table periodic"
            )
        data = {c: v[:-1] for c, v in data.items()}
        phase = data["mesh_phase"]
    check_phase_grid(phase, str(path))
    for c in ltca_file.STIFFNESS:
        k = data.get(c)
        if k is not None and np.any(k <= 0):
            i = int(np.flatnonzero(k <= 0)[0])
            raise MeshTableError(f"{path}: column {c!r} must be > 0, got {k[i]} at row {i + 1}")
    e0 = data.get("e0_um")
    return LtcaTable(
        phase,
        data["lste_um"] * 1e-6,
        None if e0 is None else e0 * 1e-6,
        data.get("k_tangent_N_per_m"),
        str(path),
        data.get("k_secant_N_per_m"),
        data.get("roll_angle_deg"),
        data.get("hub_rotation_rad"),
    )


def load_ltca(path: str | Path) -> LtcaTable:
    """Read and validate the FE stage's ``results/fem/ltca_{torque}Nm.csv`` (all columns)."""
    return read_ltca_table(path, ltca_file.DYNAMICS_COLUMNS)


def load_force_approach(path: str | Path) -> ForceApproachTable:
    """Read and validate ``results/fem/force_approach.csv`` (:mod:`formats.force_approach`)."""
    path = Path(path)
    data = _read_csv(path, force_approach_file.COLUMNS)
    phase_all = np.round(data["mesh_phase"], 12)
    phases = np.unique(phase_all)
    check_phase_grid(phases, str(path))
    forces, approaches = [], []
    for ph in phases:
        sel = phase_all == ph
        f = data["mesh_force_N"][sel]
        a = data["approach_um"][sel] * 1e-6
        order = np.argsort(f)
        f, a = f[order], a[order]
        where = f"{path}: mesh_phase {ph:.6g}"
        if len(f) < 3:
            raise MeshTableError(f"{where}: needs at least 3 loads, got {len(f)}")
        if abs(f[0]) > 1e-9 * max(1.0, f[-1]):
            raise MeshTableError(f"{where}: the smallest load must be 0 N (gives e0), got {f[0]}")
        if np.any(np.diff(f) <= 0):
            raise MeshTableError(f"{where}: duplicate mesh_force_N values")
        if np.any(np.diff(a) <= 0):
            j = int(np.flatnonzero(np.diff(a) <= 0)[0])
            raise MeshTableError(
                f"{where}: approach_um must increase with the load; {a[j + 1] * 1e6} um at "
                f"{f[j + 1]} N after {a[j] * 1e6} um at {f[j]} N"
            )
        forces.append(f)
        approaches.append(a)
    return ForceApproachTable(phases, forces, approaches, str(path))


# --------------------------------------------------------------------------- laws


#: Oversampling of the linear law's phase grid: ``e`` is fitted through
#: ``lste(xi) - F0 / k(xi)`` of the table splines on this many times finer a grid.
LINEAR_OVERSAMPLE = 8


def linear_law(ltca: LtcaTable, static_force_N: float, te_scale: float = 1.0) -> MeshLaw:
    """The paper's linear law at the table's torque (see the module docstring).

    ``k`` and ``lste`` are splines through the table; ``e`` is fitted to
    ``lste(xi) - F0 / k(xi)`` on a grid :data:`LINEAR_OVERSAMPLE` times finer
    (and ``k``, ``lste`` refitted there), so that ``k(xi) (lste(xi) - e(xi)) = F0``
    holds *between* the table's phases too (to ~1e-5 relative, instead of the
    ~1 % that separately interpolated ``k`` and ``e`` give where the stiffness
    jumps as a tooth pair engages).
    """
    k_tab = PeriodicSpline.fit(ltca.phase, tangent_stiffness(ltca))
    lste_tab = PeriodicSpline.fit(ltca.phase, ltca.lste_m)
    n_fine = LINEAR_OVERSAMPLE * len(ltca.phase)
    x0 = float(ltca.phase[0])
    grid = x0 + np.arange(n_fine) / n_fine
    k_nodes = k_tab(grid)
    k = PeriodicSpline.fit(grid, k_nodes)
    lste = PeriodicSpline.fit(grid, lste_tab(grid))
    e = _scaled_about_mean(
        PeriodicSpline.fit(grid, lste_tab(grid) - static_force_N / k_nodes), te_scale
    )
    if te_scale != 1.0:
        # The static approach follows the scaled excitation (same compliance).
        lste = PeriodicSpline.fit(grid, e(grid) + static_force_N / k_nodes)
    return MeshLaw("linear", e, k, static_force_N, lste)


def tangent_stiffness(ltca: LtcaTable) -> np.ndarray:
    """``k_tangent`` of the table, else its ``k_secant`` (docs/mesh-tables.md)."""
    if ltca.k_tangent_N_per_m is not None:
        return ltca.k_tangent_N_per_m
    return ltca.k_secant_N_per_m


def secant_stiffness(ltca: LtcaTable, static_force_N: float) -> np.ndarray:
    """``k_secant`` of the table, else its definition ``F0 / lste`` (needs ``lste > 0``)."""
    if ltca.k_secant_N_per_m is not None:
        return ltca.k_secant_N_per_m
    if np.any(ltca.lste_m <= 0):
        i = int(np.flatnonzero(ltca.lste_m <= 0)[0])
        raise MeshTableError(
            f"{ltca.source}: no column 'k_secant_N_per_m' and lste_um = {ltca.lste_m[i] * 1e6} "
            f"at row {i + 1}: the secant stiffness F0 / lste needs lste > 0"
        )
    return static_force_N / ltca.lste_m


def paper_law(ltca: LtcaTable, static_force_N: float, te_scale: float = 1.0) -> MeshLaw:
    """The published law: ``G = k_sec(xi) s`` with ``e(xi) = lste(xi)`` itself.

    The mesh spring is the FE secant stiffness ``k_sec = M / (r_b^2 dtheta)`` and the
    excitation the FE loaded static TE, so the FE deflection is in the spring and in
    the excitation: with ``F0`` through the mesh the static approach is
    ``lste + F0 / k_sec = 2 lste`` (``MeshLaw.lste`` holds that). Same grid as
    :func:`linear_law` (the tables refitted :data:`LINEAR_OVERSAMPLE` times finer);
    ``te_scale`` scales ``e`` about its mean, the spring is kept.
    """
    k_tab = PeriodicSpline.fit(ltca.phase, secant_stiffness(ltca, static_force_N))
    lste_tab = PeriodicSpline.fit(ltca.phase, ltca.lste_m)
    n_fine = LINEAR_OVERSAMPLE * len(ltca.phase)
    grid = float(ltca.phase[0]) + np.arange(n_fine) / n_fine
    k_nodes = k_tab(grid)
    k = PeriodicSpline.fit(grid, k_nodes)
    e = _scaled_about_mean(PeriodicSpline.fit(grid, lste_tab(grid)), te_scale)
    static = PeriodicSpline.fit(grid, e(grid) + static_force_N / k_nodes)
    return MeshLaw("paper", e, k, static_force_N, static)


def _scaled_about_mean(spline: PeriodicSpline, scale: float) -> PeriodicSpline:
    if scale == 1.0:
        return spline
    m = spline.mean()
    return spline.scaled(scale, (1.0 - scale) * m)


def _pchip(x: np.ndarray, y: np.ndarray):
    """SciPy's monotone cubic (the force-approach laws only: its import is slow)."""
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(x, y)


def linear_from_force_approach(fa: ForceApproachTable, static_force_N: float) -> LtcaTable:
    """``lste`` and ``k_tangent`` at ``static_force_N`` from the force-approach law."""
    lste, e0, kt = [], [], []
    for ph, f, a in zip(fa.phase, fa.force_N, fa.approach_m, strict=True):
        if static_force_N > f[-1]:
            raise MeshTableError(
                f"{fa.source}: mesh_phase {ph:.6g}: static force {static_force_N:.1f} N is above "
                f"the largest tabulated load {f[-1]:.1f} N"
            )
        law = _pchip(f, a)
        lste.append(float(law(static_force_N)))
        kt.append(1.0 / float(law.derivative()(static_force_N)))
        e0.append(float(a[0]))
    return LtcaTable(fa.phase, np.array(lste), np.array(e0), np.array(kt), fa.source)


def nonlinear_law(
    fa: ForceApproachTable, static_force_N: float, te_scale: float = 1.0, n_s: int = 64
) -> MeshLaw:
    """The FE force-approach law as ``G(xi, s)``, ``s = a - e0(xi)`` (module docstring)."""
    phase = fa.phase
    e0 = np.array([a[0] for a in fa.approach_m])
    s_max = min(float(a[-1] - a[0]) for a in fa.approach_m)
    h = s_max / (n_s - 1)
    s_grid = h * np.arange(n_s)
    F = np.empty((len(phase), n_s))
    D = np.empty((len(phase), n_s))
    for i, (f, a) in enumerate(zip(fa.force_N, fa.approach_m, strict=True)):
        law = _pchip(a - a[0], f)  # monotone and C1 in s
        F[i] = law(s_grid)
        D[i] = law.derivative()(s_grid)
    # Fit on a common uniform grid so all nodes share the segment layout.
    n_u = len(phase) if np.allclose(np.diff(phase), 1 / len(phase), rtol=1e-6) else 4 * len(phase)
    fit = [PeriodicSpline.fit(phase, F[:, j], n_u) for j in range(n_s)]
    dfit = [PeriodicSpline.fit(phase, D[:, j], n_u) for j in range(n_s)]
    x0 = fit[0].x0
    force_nodes = np.stack([s.coef for s in fit])
    slope_nodes = np.stack([s.coef for s in dfit])
    e = _scaled_about_mean(PeriodicSpline.fit(phase, e0, n_u), te_scale)
    fl = linear_from_force_approach(fa, static_force_N)
    lste = PeriodicSpline.fit(phase, fl.lste_m - e0 + e(phase), n_u)
    k = PeriodicSpline.fit(phase, fl.k_tangent_N_per_m, n_u)
    law = MeshLaw("nonlinear", e, k, static_force_N, lste, h, force_nodes, slope_nodes)
    if abs(x0 - e.x0) > 1e-12:  # pragma: no cover - same grid by construction
        raise MeshTableError("internal: phase grids of the nonlinear law differ")
    return law


# --------------------------------------------------------------------------- synthetic


def synthetic_law_arrays(
    phase: np.ndarray,
    force_N: np.ndarray,
    static_force_N: float,
    k_min: float = 24e6,
    k_max: float = 36e6,
    kappa: float = 0.2,
    lste_ripple_m: float = 0.5e-6,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A made-up but consistent FE-like contact law for tests (no FE needed).

    ``a(xi, F) = e0(xi) + (F / k(xi)) (1 + kappa) / (1 + kappa F / F0)`` with a
    smooth square-wave secant stiffness (tangent at ``F0`` between ``k_min``
    and ``k_max``) and a relief-like ``e0`` that makes ``lste`` nearly flat
    (ripple ``lste_ripple_m``), as a relief designed for the nominal load does.

    Returns ``(approach_m[i, j], e0_m[i], k_tangent_at_F0[i])``.
    """
    sq = np.tanh(3.0 * (np.cos(2 * np.pi * phase) - np.cos(0.6 * np.pi))) / math.tanh(3.0)
    k_tan0 = 0.5 * (k_min + k_max) + 0.5 * (k_max - k_min) * np.clip(sq, -1, 1)
    k_sec = k_tan0 / (1.0 + kappa)
    lste0 = static_force_N / np.mean(k_sec)
    e0 = lste0 + lste_ripple_m * np.sin(2 * np.pi * phase) - static_force_N / k_sec
    e0 = e0 - e0.min()
    F = np.asarray(force_N, float)[None, :]
    a = e0[:, None] + (F / k_sec[:, None]) * (1 + kappa) / (1 + kappa * F / static_force_N)
    return a, e0, k_tan0


def write_synthetic_tables(
    directory: str | Path,
    torque_Nm: float = 150.0,
    base_radius_m: float = 0.0645,
    n_phase: int = 64,
    n_loads: int = 13,
    **kwargs,
) -> tuple[Path, Path]:
    """Write ``ltca_{torque}Nm.csv`` and ``force_approach.csv`` of the synthetic law.

    For tests and benchmarks before (or without) the FE stage. Returns both paths.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    F0 = torque_Nm / base_radius_m
    phase = np.arange(n_phase) / n_phase
    loads = np.linspace(0.0, 3.0 * F0, n_loads)
    a, e0, _ = synthetic_law_arrays(phase, loads, F0, **kwargs)
    # The tangent and lste at F0 straight from the law (F0 is not a node in general).
    a_f0, _, k_tan = synthetic_law_arrays(phase, np.array([F0]), F0, **kwargs)
    ltca = directory / ltca_file.name(torque_Nm)
    with ltca.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(ltca_file.MODEL_COLUMNS)
        for i in range(n_phase):
            lste = a_f0[i, 0]
            w.writerow(
                [
                    _num(float(phase[i])),
                    _num(lste * 1e6),
                    _num(e0[i] * 1e6),
                    _num(F0 / lste),
                    _num(float(k_tan[i])),
                    1,
                ]
            )
    fa = directory / force_approach_file.NAME
    rows = [(phase[i], loads[j], a[i, j] * 1e6) for i in range(n_phase) for j in range(n_loads)]
    force_approach_file.write(fa, rows, exact=True)
    return ltca, fa


def _num(x: float) -> str:
    return f"{float(x):.17g}"


# --------------------------------------------------------------------------- physics checks

#: Relative tolerance of the secant law ``k_secant * lste = M / r_b`` at every phase
#: (the FE stage's tables hold it to 1e-7 with the pair's r_b, 0.07 % with the rig file's;
#: the digitized example, rounded as read off a figure, to 0.08 %).
SECANT_RTOL = 0.02
#: Band of ``k_tangent / k_secant`` (a stiffening contact has a tangent above the
#: secant: 1.03 to 1.55 for the FE table at 150 N m).
TANGENT_OVER_SECANT = (0.5, 5.0)
#: Band, N/(mm um), of the mean mesh stiffness per mm of face width (ISO 6336-1:
#: c_gamma ~ 20; the FE at 150 N m 18.6, the paper's sector FE 10.3).
STIFFNESS_PER_WIDTH = (1.0, 100.0)
#: Largest approach (lste, e0) as a fraction of the base pitch: more would put a tooth
#: through its mate (the default's relief is 30 um of a 7232 um base pitch).
MAX_APPROACH_OF_BASE_PITCH = 0.1
#: Tolerance of the base radius ``lste / hub_rotation`` and of the tooth count
#: ``360 / (roll angle per mesh period)`` an FE table states against the geometry's.
PAIR_RTOL = 0.005


@dataclass(frozen=True)
class MeshPair:
    """What a mesh table is checked against: the test gears and the load of the runs.

    ``torque_Nm`` and ``base_radius_m`` give the static mesh force ``M / r_b`` the
    runs use (the rig file's base radius); ``teeth``, ``pair_base_radius_m`` and
    ``face_width_m`` are the geometry's gear a (``None``: not known, those checks are
    skipped); ``where`` says where the torque and the pair come from (for messages).
    """

    torque_Nm: float
    base_radius_m: float
    teeth: int | None = None
    pair_base_radius_m: float | None = None
    face_width_m: float | None = None
    where: str = ""

    @property
    def static_force_N(self) -> float:
        return self.torque_Nm / self.base_radius_m

    @property
    def base_pitch_m(self) -> float | None:
        if self.teeth is None or self.pair_base_radius_m is None:
            return None
        return 2.0 * math.pi * self.pair_base_radius_m / self.teeth


def _row_fail(path: str, column: str, i: int, phase: np.ndarray, what: str) -> MeshTableError:
    return MeshTableError(
        f"{path}: column {column!r}, data row {i + 1} (mesh_phase {phase[i]:.6g}): {what}"
    )


def _check_stiffness_level(
    path: str, what: str, k: np.ndarray, pair: MeshPair, hint: str = "a stiffness in N/mm or MN/m?"
) -> None:
    """Refuse a mean stiffness ``k`` (N/m) outside :data:`STIFFNESS_PER_WIDTH` per mm of
    the pair's face width; ``what`` opens the message (the column, the quantity)."""
    if pair.face_width_m is None:
        return
    per = float(np.mean(k)) / (pair.face_width_m * 1e3) * 1e-6  # N/(mm um)
    lo, hi = STIFFNESS_PER_WIDTH
    if not lo <= per <= hi:
        raise MeshTableError(
            f"{path}: {what} {np.mean(k):.4g} N/m, {per:.4g} N/(mm um) per mm of the face "
            f"width {pair.face_width_m * 1e3:g} mm ({pair.where}); a steel gear mesh is "
            f"{lo:g} to {hi:g} N/(mm um) ({hint})"
        )


def check_ltca_physics(table: LtcaTable, pair: MeshPair) -> None:
    """Refuse an LTCA table whose numbers contradict each other, the pair or the load.

    - the secant law ``k_secant * lste = M / r_b`` at every phase within
      :data:`SECANT_RTOL` (a table at another torque, or lste or k in another unit);
    - ``k_tangent / k_secant`` within :data:`TANGENT_OVER_SECANT`;
    - ``lste - e0 >= (1 - SECANT_RTOL) M / (r_b k_tangent)`` (the elastic part of the
      approach at least that of the tangent; ``e0 = 0`` when the table has no ``e0_um``);
    - ``|lste|``, ``|e0|`` below :data:`MAX_APPROACH_OF_BASE_PITCH` of the base pitch;
    - the mean stiffness per mm of face width within :data:`STIFFNESS_PER_WIDTH`;
    - an FE table's ``lste / hub_rotation`` (the base radius) and roll angle per mesh
      period (``360 / z`` deg) those of the geometry's gear a within :data:`PAIR_RTOL`.

    Raises
    ------
    MeshTableError
        Naming the file, the column, the row and the two numbers that disagree.
    """
    path, ph = table.source, table.phase
    F0 = pair.static_force_N
    lste, e0 = table.lste_m, table.e0_m
    limit = (
        math.inf if pair.base_pitch_m is None else MAX_APPROACH_OF_BASE_PITCH * pair.base_pitch_m
    )
    for column, v in (("lste_um", lste), ("e0_um", e0)):
        if v is not None and np.any(np.abs(v) > limit):
            i = int(np.argmax(np.abs(v)))
            raise _row_fail(
                path, column, i, ph,
                f"{v[i] * 1e6:.6g} um is more than {MAX_APPROACH_OF_BASE_PITCH:g} of the base "
                f"pitch {pair.base_pitch_m * 1e6:.1f} um ({pair.teeth} teeth, {pair.where}): an "
                "approach in mm or nm, or a table of another pair?",
            )  # fmt: skip
    ks, kt = table.k_secant_N_per_m, table.k_tangent_N_per_m
    if ks is not None:
        law = ks * lste
        bad = np.flatnonzero(np.abs(law - F0) > SECANT_RTOL * F0)
        if bad.size:
            i = int(bad[np.argmax(np.abs(law[bad] - F0))])
            raise _row_fail(
                path, "k_secant_N_per_m", i, ph,
                f"k_secant_N_per_m * lste_um = {ks[i]:.6g} N/m x {lste[i] * 1e6:.6g} um = "
                f"{law[i]:.6g} N, but M / r_b = {pair.torque_Nm:g} N m / "
                f"{pair.base_radius_m * 1e3:g} mm = {F0:.6g} N ({pair.where}); the secant law "
                f"k_secant * lste = M / r_b must hold at every phase within "
                f"{100 * SECANT_RTOL:g} % (the table states {law[i] * pair.base_radius_m:.4g} N m: "
                "a table at another torque, or k_secant in N/mm, lste in mm?)",
            )  # fmt: skip
        _check_stiffness_level(path, "column 'k_secant_N_per_m': mean", ks, pair)
    if kt is not None:
        if ks is not None:
            ratio = kt / ks
            lo, hi = TANGENT_OVER_SECANT
            bad = np.flatnonzero((ratio < lo) | (ratio > hi))
            if bad.size:
                i = int(bad[0])
                raise _row_fail(
                    path, "k_tangent_N_per_m", i, ph,
                    f"k_tangent_N_per_m {kt[i]:.6g} is {ratio[i]:.4g} x k_secant_N_per_m "
                    f"{ks[i]:.6g}; a contact's tangent is {lo:g} to {hi:g} x its secant",
                )  # fmt: skip
        _check_stiffness_level(path, "column 'k_tangent_N_per_m': mean", kt, pair)
        elastic = lste - (0.0 if e0 is None else e0)
        need = (1.0 - SECANT_RTOL) * F0 / kt
        bad = np.flatnonzero(elastic < need)
        if bad.size:
            i = int(bad[0])
            what = "lste_um" if e0 is None else "lste_um - e0_um"
            raise _row_fail(
                path, "lste_um", i, ph,
                f"{what} = {elastic[i] * 1e6:.6g} um is less than the deflection of the tangent "
                f"stiffness, M / (r_b k_tangent) = {F0 / kt[i] * 1e6:.6g} um ({pair.torque_Nm:g} "
                f"N m, {pair.where}), by more than {100 * SECANT_RTOL:g} %: an approach in mm, "
                "a table at another torque, or e0 above lste?",
            )  # fmt: skip
    if table.hub_rotation_rad is not None and pair.pair_base_radius_m is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            rb = lste / table.hub_rotation_rad
        bad = np.flatnonzero(
            ~(np.abs(rb - pair.pair_base_radius_m) <= PAIR_RTOL * pair.pair_base_radius_m)
        )
        if bad.size:
            i = int(bad[0])
            raise _row_fail(
                path, "hub_rotation_rad", i, ph,
                f"lste_um / hub_rotation_rad = {rb[i] * 1e3:.6g} mm is not the base radius "
                f"{pair.pair_base_radius_m * 1e3:.6g} mm of gear a ({pair.where}) within "
                f"{100 * PAIR_RTOL:g} %: an FE table of another pair",
            )  # fmt: skip
    if table.roll_angle_deg is not None and pair.teeth is not None:
        per_period = float(np.polyfit(ph, table.roll_angle_deg, 1)[0])
        z = 360.0 / per_period if per_period else math.inf
        if not abs(z - pair.teeth) <= PAIR_RTOL * pair.teeth:
            raise MeshTableError(
                f"{path}: column 'roll_angle_deg' advances {per_period:.6g} deg per mesh period, "
                f"which is a gear of {z:.4g} teeth; gear a has {pair.teeth} ({pair.where}, "
                f"360 / z = {360.0 / pair.teeth:.6g} deg): an FE table of another pair"
            )


def check_force_approach_physics(fa: ForceApproachTable, pair: MeshPair) -> None:
    """Refuse a force-approach law that cannot be the pair's under the runs' load.

    The largest load must reach ``M / r_b`` (the static state lies inside the table);
    every approach below :data:`MAX_APPROACH_OF_BASE_PITCH` of the base pitch; the mean
    tangent ``dF/da`` at ``M / r_b`` per mm of face width within
    :data:`STIFFNESS_PER_WIDTH`.

    Raises
    ------
    MeshTableError
        Naming the file, the column and the numbers.
    """
    path, F0 = fa.source, pair.static_force_N
    limit = (
        math.inf if pair.base_pitch_m is None else MAX_APPROACH_OF_BASE_PITCH * pair.base_pitch_m
    )
    for ph, f, a in zip(fa.phase, fa.force_N, fa.approach_m, strict=True):
        if f[-1] < F0:
            raise MeshTableError(
                f"{path}: column 'mesh_force_N' at mesh_phase {ph:.6g}: the largest load "
                f"{f[-1]:.6g} N is below the static mesh force M / r_b = {pair.torque_Nm:g} N m / "
                f"{pair.base_radius_m * 1e3:g} mm = {F0:.6g} N ({pair.where}): a force in kN, or "
                "a table of a lower torque?"
            )
        if np.max(np.abs(a)) > limit:
            raise MeshTableError(
                f"{path}: column 'approach_um' at mesh_phase {ph:.6g}: "
                f"{np.max(np.abs(a)) * 1e6:.6g} um is more than {MAX_APPROACH_OF_BASE_PITCH:g} "
                f"of the base pitch {pair.base_pitch_m * 1e6:.1f} um ({pair.where}): an approach "
                "in mm or nm?"
            )
    if pair.face_width_m is None:
        return
    _check_stiffness_level(
        path,
        f"columns 'mesh_force_N' / 'approach_um': the mean tangent stiffness at M / r_b = "
        f"{F0:.6g} N is",
        linear_from_force_approach(fa, F0).k_tangent_N_per_m,
        pair,
        "a force or an approach in another unit?",
    )

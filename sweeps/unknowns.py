"""The design of the unknown-inputs study (pure functions, no I/O, no heavy imports).

``analysis.unknowns`` lists config keys with a distribution each; the study draws
three designs in the unit cube of their quantiles ``u`` (0 = low end, 1 = high end):

- ``morris``: Morris (1991) trajectories on a ``levels``-level grid, one factor moved by
  ``delta = levels / (2 (levels - 1))`` per step, in the layout SALib's Morris analyser
  reads (``trajectories * (k + 1)`` rows);
- ``train``: space-filling points (a scrambled Halton sequence) that, with the Morris
  points, train the surrogate; their coordinates of the keys that change the FE body
  come from a sequence of their own, each value shared by ``train_points_per_body``
  consecutive points (:func:`nested_sequence`);
- ``holdout``: a second sequence, never trained on, that validates it.

Both sequences keep their first points when they grow: more training or held-out runs
add runs and redo none.

Each sample point becomes a point of the sweeps machinery: a dict of dotted-key
overrides with a stable id (:func:`sweeps.design.point_id`). Its FE id is the id of the
overrides that change the FE body (mesh and condensed compliance: the bore, the gauge
position, FE settings) alone. The keys of :data:`GAP_KEYS` change only the unloaded
gaps of the contact problem (the tip reliefs, the backlash thinning, the tooth
deviations), so points that differ only in them, or in dynamics keys, share one FE
body and re-solve the contact on it (:mod:`sweeps.study`). The trajectories are drawn
here with NumPy rather than SALib's sampler because the Snakefile builds the design at
every parse and SALib's import costs 2-3 s there; ``SALib.analyze.morris`` reads them
(tests/test_unknowns.py checks the pair on a function with known elementary effects).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from statistics import NormalDist
from typing import Any

import numpy as np

from formats.labels import number
from pipeline.config import ConfigError
from sweeps.design import apply_override, point_id

#: Sections whose keys change the FE (a point's FE job); the others are dynamics keys.
FE_SECTIONS = ("geometry", "fem")
#: Quantile range a normal unknown is sampled over (its +-3.09 sigma).
NORMAL_TAIL = 0.001
#: The study's designs, in the order their points are listed.
DESIGNS = ("morris", "train", "holdout")
#: Geometry keys (prefixes) that change only the unloaded gaps of the FE contact problem,
#: by micrometres, not the FE body: a point re-solves the contact with its own gaps on
#: the condensed compliance of its body (docs/unknowns.md states the error of this).
GAP_KEYS = (
    "geometry.gear_a.relief.",
    "geometry.gear_b.relief.",
    "geometry.backlash_mm",
    "geometry.deviations.",
)


def changes_body(key: str) -> bool:
    """Whether a config key changes the FE body (mesh, compliance) of a study point."""
    if key.split(".")[0] not in FE_SECTIONS:
        return False
    return not any(key == g or key.startswith(g) for g in GAP_KEYS)


@dataclass(frozen=True)
class Unknown:
    """One unknown input: a config key, its distribution in the key's units, and why."""

    key: str
    distribution: str
    low: float | None
    high: float | None
    mean: float | None
    sd: float | None
    source: str
    integer: bool = False

    def value(self, u: float) -> float:
        """The key's value at quantile ``u`` in [0, 1] (a normal one clipped to its tails;
        an integer key rounded: a uniform one over low - 0.5 .. high + 0.5, each integer
        equally likely)."""
        if self.distribution == "uniform":
            if self.integer:
                x = self.low - 0.5 + u * (self.high - self.low + 1.0)
                return float(min(max(round(x), self.low), self.high))
            return float(self.low + u * (self.high - self.low))
        q = min(max(u, NORMAL_TAIL), 1.0 - NORMAL_TAIL)
        x = NormalDist(self.mean, self.sd).inv_cdf(q)
        return float(round(x)) if self.integer else float(x)

    def quantile(self, x: float) -> float:
        """Inverse of :meth:`value` (the unit-cube coordinate of a value; of an integer: the
        middle of its bin)."""
        if self.distribution == "uniform" and self.integer:
            return (x - self.low + 0.5) / (self.high - self.low + 1.0)
        if self.distribution == "uniform":
            return (x - self.low) / (self.high - self.low)
        return NormalDist(self.mean, self.sd).cdf(x)

    @property
    def bounds(self) -> tuple[float, float]:
        """The range the study samples (a normal one: +-3.09 sigma)."""
        return self.value(0.0), self.value(1.0)

    @property
    def short(self) -> str:
        """A short label for tables and figures (``gear_a v_max_um``, ``mesh_damping_ratio``)."""
        parts = self.key.split(".")
        gear = [p for p in parts if p.startswith("gear_")]
        return f"{gear[0]} {parts[-1]}" if gear else parts[-1]


@dataclass(frozen=True)
class StudyPoint:
    """One model run of the study: its quantiles, overrides, id and FE id."""

    design: str
    id: str
    u: tuple[float, ...]
    overrides: dict[str, float]
    fe_id: str
    config: dict[str, Any] = field(repr=False)


@dataclass(frozen=True)
class Study:
    """The unknowns and every point of the three designs (``points[design][id]``)."""

    unknowns: list[Unknown]
    points: dict[str, dict[str, StudyPoint]]
    fe: dict[str, dict[str, Any]] = field(repr=False)
    #: point ids of each design in sample order, a repeated sample repeated (the Morris
    #: analysis reads the trajectories row by row)
    order: dict[str, list[str]] = field(default_factory=dict, repr=False)

    def all_points(self) -> list[StudyPoint]:
        """Every point, design by design (a point of two designs is listed in each)."""
        return [p for d in DESIGNS for p in self.points[d].values()]

    @property
    def n_runs(self) -> int:
        """Distinct model runs (a repeated point is run once)."""
        return len({(p.design, p.id) for p in self.all_points()})


# --------------------------------------------------------------------------- unknowns


def _schema_range(key: str) -> tuple[float, float, bool]:
    from pipeline.params import _node

    node = _node(key)
    lo = node.get("minimum", node.get("exclusiveMinimum", -math.inf))
    hi = node.get("maximum", node.get("exclusiveMaximum", math.inf))
    types = node.get("type")
    types = types if isinstance(types, list) else [types]
    if not {"number", "integer"} & set(types):
        raise ConfigError(
            f"config key analysis.unknowns: {key} is not a numeric config key (type {types})"
        )
    return float(lo), float(hi), "number" not in types


def parse_unknowns(items: list[dict[str, Any]]) -> list[Unknown]:
    """The ``analysis.unknowns`` entries, checked against the schema range of each key.

    Raises
    ------
    ConfigError
        Naming the entry, the key and the allowed range.
    """
    out: list[Unknown] = []
    seen: set[str] = set()
    for i, item in enumerate(items):
        where = f"config key analysis.unknowns.{i} ({item.get('key')})"
        key = item["key"]
        if key.split(".")[0] not in ("geometry", "fem", "dynamics"):
            raise ConfigError(f"{where}: key must be in geometry, fem or dynamics, got {key!r}")
        if key in seen:
            raise ConfigError(f"{where}: {key} is listed twice")
        seen.add(key)
        try:
            lo, hi, integer = _schema_range(key)
        except KeyError as exc:
            raise ConfigError(f"{where}: {exc.args[0]}") from None
        dist = item["distribution"]
        u = Unknown(key, dist, item.get("low"), item.get("high"), item.get("mean"),
                    item.get("sd"), item.get("source", ""), integer)  # fmt: skip
        need = ("low", "high") if dist == "uniform" else ("mean", "sd")
        missing = [n for n in need if item.get(n) is None]
        if missing:
            raise ConfigError(f"{where}: a {dist} distribution needs {', '.join(missing)}")
        if dist == "uniform" and not u.low < u.high:
            raise ConfigError(f"{where}: low = {u.low} must be below high = {u.high}")
        if dist == "normal" and not u.sd > 0:
            raise ConfigError(f"{where}: sd = {u.sd} must be > 0")
        a, b = u.bounds
        if a < lo or b > hi:
            raise ConfigError(
                f"{where}: the sampled range {a:g} .. {b:g} leaves the key's allowed range "
                f"{lo:g} .. {hi:g} (pipeline/schema)"
            )
        out.append(u)
    if not out:
        raise ConfigError("config key analysis.unknowns is empty: the study needs an unknown")
    return out


def output_names(steady_Hz: list[float], modes: list[int], deviations: bool = False) -> list[str]:
    """The study's scalar outputs, in order (``deviations``: also the mesh-force K_V of the
    manufactured pair, ``kv_mesh_dev_{f}Hz``, mean over the study's realizations)."""
    out = ["gauge_pp_microstrain"]
    for f in steady_Hz:
        out += [f"kv_mesh_{number(f)}Hz", f"kv_gauge_{number(f)}Hz"]
        if deviations:
            out.append(f"kv_mesh_dev_{number(f)}Hz")
    out += ["peak_kv", "peak_frequency_Hz"]
    out += [f"mode_{m}_Hz" for m in modes]
    return out


def with_deviations(config: dict[str, Any]) -> bool:
    """Whether the study's runs include the manufactured pair (tooth deviations drawn,
    ``analysis.uncertainty.deviation_realizations`` > 0)."""
    src = config["geometry"]["deviations"]["source"]
    return src != "none" and int(config["analysis"]["uncertainty"]["deviation_realizations"]) > 0


def deviation_sets(config: dict[str, Any]) -> list[tuple[str, int]]:
    """``(devset, realization)`` of the manufactured pairs a study point runs: realizations
    1 .. ``deviation_realizations`` of its accuracy grade (the same random numbers at every
    grade and point), or the measured tables' one; [] without deviations."""
    if not with_deviations(config):
        return []
    dev = config["geometry"]["deviations"]
    if dev["source"] == "table":
        return [("measured", 1)]
    n = int(config["analysis"]["uncertainty"]["deviation_realizations"])
    return [(f"grade{int(dev['accuracy_grade'])}", k) for k in range(1, n + 1)]


def check_measurements(config: dict[str, Any]) -> None:
    """Every ``analysis.measurements`` entry must name an output of the study."""
    names = output_names(config["dynamics"]["steady"]["mesh_frequencies_Hz"],
                         config["analysis"]["uncertainty"]["modes"],
                         with_deviations(config))  # fmt: skip
    for i, m in enumerate(config["analysis"]["measurements"]):
        if m["output"] not in names:
            raise ConfigError(
                f"config key analysis.measurements.{i}.output = {m['output']!r} is not an "
                f"output of the unknowns study; allowed: {', '.join(names)} (K_V outputs "
                "exist at each dynamics.steady.mesh_frequencies_Hz)"
            )


# --------------------------------------------------------------------------- samples


def morris_trajectories(k: int, r: int, levels: int, seed: int) -> np.ndarray:
    """``r`` Morris trajectories in [0, 1]^k, ``(r * (k + 1), k)``, one factor per step.

    Each starts on the grid ``{0, 1/(levels-1), ..., 1 - delta}`` (or ``delta`` above it
    for a downward step), then moves the factors one at a time, in random order, by
    ``+-delta`` with ``delta = levels / (2 (levels - 1))``.
    """
    if levels < 2 or levels % 2:
        raise ConfigError(f"config key analysis.uncertainty.morris_levels = {levels}: must be even")
    rng = np.random.default_rng(seed)
    delta = levels / (2.0 * (levels - 1))
    grid = np.arange(levels) / (levels - 1)
    base = grid[grid <= 1.0 - delta + 1e-12]
    out = np.empty((r * (k + 1), k))
    for t in range(r):
        x = rng.choice(base, size=k)
        up = rng.random(k) < 0.5
        x = np.where(up, x, x + delta)
        rows = [x.copy()]
        for j in rng.permutation(k):
            x[j] += delta if up[j] else -delta
            rows.append(x.copy())
        out[t * (k + 1) : (t + 1) * (k + 1)] = rows
    return np.clip(out, 0.0, 1.0)


def latin_hypercube(n: int, k: int, seed: int) -> np.ndarray:
    """``n`` points of a Latin hypercube in [0, 1]^k (one per stratum in every dimension)."""
    rng = np.random.default_rng(seed)
    if n == 0:
        return np.empty((0, k))
    strata = np.array([rng.permutation(n) for _ in range(k)]).T
    return (strata + rng.random((n, k))) / n


def halton(n: int, k: int, seed: int) -> np.ndarray:
    """The first ``n`` points of a scrambled Halton sequence in [0, 1]^k: space-filling,
    and the first ``n`` points are the same for every larger ``n`` (a design grows by
    new runs only)."""
    from scipy.stats import qmc

    if n == 0:
        return np.empty((0, k))
    return qmc.Halton(k, scramble=True, seed=seed).random(n)


def nested_sequence(n: int, body: list[bool], per_body: int, seed: int) -> np.ndarray:
    """``n`` points in [0, 1]^k (:func:`halton`) whose ``body`` coordinates are shared by
    ``per_body`` consecutive points, from a sequence of their own: every FE body (mesh,
    condensation) serves several runs, and the first ``n`` points stay the same for a
    larger ``n``. ``per_body`` 1 (or no body coordinate) is the plain sequence."""
    u = halton(n, len(body), seed)
    cols = np.flatnonzero(body)
    if per_body <= 1 or n == 0 or not cols.size:
        return u
    n_b = math.ceil(n / per_body)
    ub = halton(n_b, cols.size, seed + 1000)
    u[:, cols] = ub[np.arange(n) // per_body]
    return u


def _round(x: float) -> float:
    # 6 significant digits: readable ids, and the same id for the same value
    return float(f"{x:.6g}")


def plan(config: dict[str, Any]) -> Study:
    """The study of ``config`` (whole, validated): unknowns, designs, points and FE jobs."""
    unknowns = parse_unknowns(config["analysis"]["unknowns"])
    check_measurements(config)
    p = config["analysis"]["uncertainty"]
    k, seed = len(unknowns), int(p["seed"])
    samples = {
        "morris": morris_trajectories(
            k, int(p["morris_trajectories"]), int(p["morris_levels"]), seed
        ),  # fmt: skip
        "train": nested_sequence(
            int(p["train_points"]),
            [changes_body(u.key) for u in unknowns],
            int(p["train_points_per_body"]),
            seed + 1,
        ),  # fmt: skip
        "holdout": halton(int(p["holdout_points"]), k, seed + 2),
    }
    base = study_base(config)
    _check_deviation_unknowns(unknowns, base)
    points: dict[str, dict[str, StudyPoint]] = {d: {} for d in DESIGNS}
    order: dict[str, list[str]] = {d: [] for d in DESIGNS}
    fe: dict[str, dict[str, Any]] = {}
    for design, us in samples.items():
        for row in us:
            over = {
                u.key: int(u.value(float(x))) if u.integer else _round(u.value(float(x)))
                for u, x in zip(unknowns, row, strict=True)
            }
            pid = f"{design}-{point_id(over)[-8:]}"
            order[design].append(pid)
            merged = copy.deepcopy(base)
            for key, value in over.items():
                apply_override(merged, key, value, f"analysis.unknowns point {pid}")
            fe_over = {k_: v for k_, v in over.items() if changes_body(k_)}
            fe_id = f"fe-{point_id(fe_over)[-8:]}" if fe_over else "fe-nominal"
            if fe_id not in fe:  # the body: the base config with the body's keys only
                body = copy.deepcopy(base)
                for key, value in fe_over.items():
                    apply_override(body, key, value, f"analysis.unknowns body {fe_id}")
                fe[fe_id] = body
            points[design][pid] = StudyPoint(design, pid, tuple(map(float, row)), over, fe_id,
                                             merged)  # fmt: skip
    return Study(unknowns, points, fe, order)


def _check_deviation_unknowns(unknowns: list[Unknown], base: dict[str, Any]) -> None:
    """An unknown of the tooth deviations needs deviations drawn in the study's runs."""
    for u in unknowns:
        if u.key.startswith("geometry.deviations.") and not with_deviations(base):
            raise ConfigError(
                f"config key analysis.unknowns: {u.key} is an unknown but the study runs no "
                "manufactured pair: set geometry.deviations.source to iso1328 and "
                "analysis.uncertainty.deviation_realizations > 0"
            )
        if u.key == "geometry.deviations.accuracy_grade" and \
                base["geometry"]["deviations"]["source"] != "iso1328":  # fmt: skip
            raise ConfigError(
                "config key analysis.unknowns: geometry.deviations.accuracy_grade is an "
                "unknown, so geometry.deviations.source must be iso1328, got "
                f"{base['geometry']['deviations']['source']!r}"
            )


def study_base(config: dict[str, Any]) -> dict[str, Any]:
    """The config every point starts from: the main one with ``analysis.uncertainty.base``.

    The FE runs at the dynamics torque only (the one table a point's runs read), and
    the gauges at that torque.
    """
    merged = copy.deepcopy({k: v for k, v in config.items() if k != "sweeps"})
    merged["fem"]["torques_Nm"] = [config["dynamics"]["torque_Nm"]]
    merged["fem"]["position_chunks"] = 1
    for key, value in (config["analysis"]["uncertainty"]["base"] or {}).items():
        apply_override(merged, key, value, "config key analysis.uncertainty.base")
    # the points vary the deviations' grade on purpose; the ISO 6336 overlay, which takes
    # the other edition's grade, is no output of the study
    merged["analysis"]["iso6336"]["grade_differs_from_deviations"] = True
    g = config["analysis"]["gauges"]["torque_Nm"]
    if float(g) != float(config["dynamics"]["torque_Nm"]):
        raise ConfigError(
            f"config key analysis.gauges.torque_Nm = {g} must equal dynamics.torque_Nm = "
            f"{config['dynamics']['torque_Nm']} for the unknowns study (one FE torque per point)"
        )
    return merged


def check_extremes(study: Study, check) -> None:
    """Run ``check(merged_config, where)`` on the all-low and all-high corners of the study.

    A corner is the hardest case of every range at once (thinnest rim, largest relief);
    the stage checks refuse it at parse time rather than in a job.
    """
    base = next(iter(study.fe.values()))
    for end, u in (("low", 0.0), ("high", 1.0)):
        merged = copy.deepcopy(base)
        for unk in study.unknowns:
            apply_override(merged, unk.key, _round(unk.value(u)), "analysis.unknowns")
        check(merged, f"analysis.unknowns, every unknown at its {end} end")

"""Summary table and figure of one design from its points' ``point.json`` files."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from sweeps.point import FE_METRICS


class PointFileError(ValueError):
    """A point.json is unreadable or lacks what the summary needs (names the file)."""


def read_point(path: str | Path) -> dict[str, Any]:
    """Read one ``point.json``; check the keys the summary uses."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise PointFileError(f"point file not found: {path}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise PointFileError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(data, dict):
        raise PointFileError(f"{path}: top level must be a mapping")
    for key in ("point", "overrides", "metrics"):
        if key not in data:
            raise PointFileError(f"{path}: missing key {key!r}")
    return data


def cell(value: Any) -> str:
    """CSV text of an override value: numbers as %g, lists joined by ';'."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.10g}"
    if isinstance(value, list):
        return ";".join(cell(v) for v in value)
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return "" if value is None else str(value)


def summary_rows(points: list[dict[str, Any]], keys: list[str]) -> tuple[list[str], list[list]]:
    """Header and rows: point id, override keys, torque, FE metrics, K_V columns."""
    kv_cols: list[str] = []
    for p in points:
        for k in p["metrics"]:
            if k.startswith("K_V_") and k not in kv_cols:
                kv_cols.append(k)
    header = ["point", *keys, "torque_Nm", *FE_METRICS, *kv_cols]
    rows = []
    for p in points:
        m = p["metrics"]
        rows.append(
            [
                p["point"],
                *(p["overrides"].get(k) for k in keys),
                m.get("torque_Nm"),
                *(m.get(k) for k in FE_METRICS),
                *(m.get(k) for k in kv_cols),
            ]  # fmt: skip
        )
    return header, rows


def write_summary_csv(path: str | Path, header: list[str], rows: list[list]) -> None:
    """Write the summary table atomically."""
    from pipeline.atomic import write_text

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([cell(v) for v in r])
    write_text(path, buf.getvalue())


def _numeric(value: Any) -> float | None:
    if isinstance(value, list) and len(value) == 1:
        value = value[0]
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def summary_figure(path: str | Path, design: str, points: list[dict[str, Any]], keys: list[str],
                   x_key: str | None) -> None:  # fmt: skip
    """One panel per metric against ``x_key``; one line per combination of the other keys."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.atomic import savefig

    x_key = x_key or (keys[0] if keys else None)
    metrics = ["k_midrange_MN_per_m", "lste_pp_um", "gauge_pp_microstrain"]
    metrics += sorted({k for p in points for k in p["metrics"] if k.startswith("K_V_")})
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.6), squeeze=False)
    others = [k for k in keys if k != x_key]
    groups: dict[str, list[dict]] = {}
    for p in points:
        label = ", ".join(f"{k.rsplit('.', 1)[-1]}={cell(p['overrides'].get(k))}" for k in others)
        groups.setdefault(label, []).append(p)
    for ax, metric in zip(axes[0], metrics, strict=True):
        for label, pts in groups.items():
            xs = [_numeric(p["overrides"].get(x_key)) for p in pts]
            ys = [p["metrics"].get(metric) for p in pts]
            if all(x is not None for x in xs):
                order = sorted(range(len(pts)), key=lambda i: xs[i])
                ax.plot([xs[i] for i in order], [ys[i] for i in order], "o-", label=label or None)
            else:  # categorical x: the point ids in order
                ax.plot(
                    [cell(p["overrides"].get(x_key)) for p in pts], ys, "o", label=label or None
                )
        ax.set_xlabel(x_key or "point")
        ax.set_ylabel(metric)
        ax.grid(alpha=0.3)
    if any(groups):
        axes[0][0].legend(fontsize=7)
    fig.suptitle(f"sweep {design}: {len(points)} points")
    fig.tight_layout()
    savefig(fig, path, dpi=120)
    plt.close(fig)


def collect(design: dict[str, Any], point_files: list[str], out_csv: str, out_png: str) -> None:
    """Read the points of ``design`` and write its summary table and figure."""
    points = [read_point(p) for p in point_files]
    keys: list[str] = []
    for p in points:
        for k in p["overrides"]:
            if k not in keys:
                keys.append(k)
    header, rows = summary_rows(points, keys)
    write_summary_csv(out_csv, header, rows)
    summary_figure(out_png, design["name"], points, keys, design.get("figure_x"))

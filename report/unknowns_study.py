"""The unknowns study from its model runs: screening, surrogate, Sobol, identification.

:func:`run_study` takes the three designs' inputs and outputs (morris, train, holdout),
writes the tables of ``results/unknowns/`` and returns everything as one JSON-able
dict (``study.json``), which the figures and the summary section read.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from pipeline.atomic import write_text
from report import surrogate as sg
from report import unknowns as uq


def _csv(path: Path, rows: list[dict]) -> None:
    cols = list(rows[0]) if rows else []
    lines = [",".join(cols)]
    for r in rows:
        lines.append(
            ",".join(f"{r[c]:.8g}" if isinstance(r[c], float) else str(r[c]) for c in cols)
        )
    write_text(path, "\n".join(lines) + "\n")


def _morris_rows(data, unknowns, names, p) -> tuple[list[dict], dict[str, np.ndarray]]:
    u, y, _ = data["morris"]
    short = [x.short for x in unknowns]
    rows, mu = [], {}
    for name in names:
        res = uq.morris(u, y[name], short, int(p["morris_levels"]), int(p["seed"]))
        mu[name] = res["mu_star"]
        for j, x in enumerate(unknowns):
            rows.append(
                {
                    "output": name,
                    "unknown": x.key,
                    "mu_star": float(res["mu_star"][j]),
                    "mu_star_conf": float(res["mu_star_conf"][j]),
                    "sigma": float(res["sigma"][j]),
                    "mu": float(res["mu"][j]),
                }
            )
    return rows, mu


def _sobol_rows(s, unknowns, names, active, u_nom, p) -> list[dict]:
    rows = []
    idx = np.flatnonzero(active)
    for name in names:
        res = uq.sobol(s, name, active, u_nom, int(p["sobol_samples"]), int(p["seed"]))
        for jj, j in enumerate(idx):
            rows.append(
                {
                    "output": name,
                    "unknown": unknowns[j].key,
                    "S1": float(res["S1"][jj]),
                    "S1_conf": float(res["S1_conf"][jj]),
                    "ST": float(res["ST"][jj]),
                    "ST_conf": float(res["ST_conf"][jj]),
                }
            )
    return rows


def run_study(unknowns, data, freq, p, measurements, nominal, out: Path) -> dict:
    """Analyse the study; write its tables into ``out``; return ``study.json``'s content."""
    t0 = time.perf_counter()
    names = list(data["morris"][1])
    k, seed, level = len(unknowns), int(p["seed"]), float(p["interval_level"])
    morris_rows, mu = _morris_rows(data, unknowns, names, p)
    _csv(out / "morris.csv", morris_rows)
    # the surrogate: trained on the Morris and Latin-hypercube runs, checked on the holdout
    sets = [data["morris"]] + ([data["train"]] if len(data["train"][0]) else [])
    u_tr = np.vstack([d[0] for d in sets])
    y_tr = {n: np.concatenate([d[1][n] for d in sets]) for n in names}
    y_tr["curve"] = np.vstack([d[2] for d in sets])
    t_fit = time.perf_counter()
    s = sg.fit(u_tr, y_tr, seed)
    t_fit = time.perf_counter() - t_fit
    validation = sg.validate(s, data["holdout"][0], data["holdout"][1],
                             float(p["max_relative_rmse"]))  # fmt: skip
    curve_err = s.predict(data["holdout"][0], "curve") - data["holdout"][2]
    _csv(out / "surrogate_validation.csv", validation)
    active = uq.influential(mu, float(p["influential_fraction"]))
    # a nominal outside its range is held at the nearest end (the surrogate knows no further)
    u_nom = np.clip([x.quantile(nominal[x.key]) for x in unknowns], 0.0, 1.0)
    sobol_rows = _sobol_rows(s, unknowns, names, active, u_nom, p)
    _csv(out / "sobol.csv", sobol_rows)
    rng = np.random.default_rng(seed)
    u_prior = rng.random((4000, k))
    prior_pred = uq.predict(s, u_prior, names, level, seed)
    study = {
        "unknowns": [
            {
                "key": x.key,
                "short": x.short,
                "distribution": x.distribution,
                "bounds": list(x.bounds),
                "nominal": nominal[x.key],
                "source": x.source,
            }
            for x in unknowns
        ],
        "outputs": names,
        "runs": {d: int(len(v[0])) for d, v in data.items()},
        "morris": morris_rows,
        "influential": [unknowns[j].key for j in np.flatnonzero(active)],
        "sobol": sobol_rows,
        "surrogate": {
            "validation": validation,
            "fit_s": t_fit,
            "curve_rmse": float(np.sqrt(np.mean(curve_err**2))),
            "curve_max_abs_error": float(np.max(np.abs(curve_err))),
        },
        "interval_level": level,
        "prior_predictions": prior_pred,
    }
    passed = {r["output"] for r in validation if r["passed"]}
    study["surrogate"]["passed"] = sorted(passed, key=names.index)
    study["surrogate"]["max_relative_rmse"] = float(p["max_relative_rmse"])
    failed = [m["output"] for m in measurements if m["output"] not in passed]
    study["identification_withheld"] = failed
    # an identification through a surrogate that fails on a measured output is no result:
    # it is still computed (the files exist), and the summary says it is withheld
    study["identification"] = _identify(s, unknowns, measurements, names, freq, p, u_prior, out)
    study["analysis_s"] = time.perf_counter() - t0
    return study


def _identify(s, unknowns, measurements, names, freq, p, u_prior, out: Path) -> dict | None:
    """Posterior, intervals, identifiability and the predictions with bands."""
    level, seed, k = float(p["interval_level"]), int(p["seed"]), len(unknowns)
    meas = [uq.Measurement(m["output"], m["value"], m["sd"], m["source"]) for m in measurements]
    prior_curve = uq.predict_curve(s, u_prior, level)
    if not meas:
        curve_rows = [
            {
                "mesh_frequency_Hz": float(f),
                "prior_median": float(prior_curve["median"][i]),
                "prior_low": float(prior_curve["low"][i]),
                "prior_high": float(prior_curve["high"][i]),
            }
            for i, f in enumerate(freq)
        ]
        _csv(out / "prediction_curve.csv", curve_rows)
        return None
    t0 = time.perf_counter()
    post = uq.identify(s, meas, k, int(p["walkers"]), int(p["steps"]), seed)
    wall = time.perf_counter() - t0
    x_post = np.column_stack([[x.value(v) for v in post.u[:, j]] for j, x in enumerate(unknowns)])
    lo, hi = uq.interval(x_post, level)
    ident = uq.identifiability(post.u, level)
    rows = []
    for j, x in enumerate(unknowns):
        rows.append(
            {
                "unknown": x.key,
                "median": float(np.median(x_post[:, j])),
                "low": float(lo[j]),
                "high": float(hi[j]),
                "prior_low": x.value((1 - level) / 2),
                "prior_high": x.value((1 + level) / 2),
                "width_ratio": ident[j]["width_ratio"],
                "verdict": ident[j]["verdict"],
            }
        )
    _csv(out / "identified.csv", rows)
    thin = post.u[:: max(1, len(post.u) // 4000)]
    write_text(
        out / "posterior.csv",
        ",".join(x.key for x in unknowns)
        + "\n"
        + "\n".join(",".join(f"{v:.6g}" for v in r) for r in x_post[:: max(1, len(x_post) // 4000)])
        + "\n",
    )
    corr = [
        {"a": unknowns[i].key, "b": unknowns[j].key, "rho": r}
        for i, j, r in uq.correlations(x_post)
    ]
    _csv(out / "correlations.csv", corr or [{"a": "", "b": "", "rho": ""}][:0])
    pred = uq.predict(s, thin, names, level, seed)
    _csv(
        out / "predictions.csv",
        [{"output": n, "median": v[0], "low": v[1], "high": v[2]} for n, v in pred.items()],
    )
    pc = uq.predict_curve(s, thin, level)
    curve_rows = [
        {
            "mesh_frequency_Hz": float(f),
            "median": float(pc["median"][i]),
            "low": float(pc["low"][i]),
            "high": float(pc["high"][i]),
            "prior_median": float(prior_curve["median"][i]),
            "prior_low": float(prior_curve["low"][i]),
            "prior_high": float(prior_curve["high"][i]),
        }
        for i, f in enumerate(freq)
    ]
    _csv(out / "prediction_curve.csv", curve_rows)
    return {
        "measurements": [
            {
                "output": m.output,
                "value": m.value,
                "sd": m.sd,
                "source": m.source,
                "reachable": uq.reachable(s, m, u_prior),
            }
            for m in meas
        ],
        "unknowns": rows,
        "correlations": corr,
        "predictions": pred,
        "acceptance": post.acceptance,
        "autocorr_steps": post.autocorr_steps,
        "draws": int(len(post.u)),
        "wall_s": wall,
        "curve": {
            "mesh_frequency_Hz": [float(f) for f in freq],
            "median": pc["median"].tolist(),
            "low": pc["low"].tolist(),
            "high": pc["high"].tolist(),
            "prior_low": prior_curve["low"].tolist(),
            "prior_high": prior_curve["high"].tolist(),
        },
    }

"""The unknowns study's section of the summary: dominant unknowns, identified values."""

from __future__ import annotations

#: An unknown is named dominant for an output when its total Sobol index reaches this.
DOMINANT_ST = 0.1


def _dominant(study: dict, output: str) -> str:
    rows = [r for r in study["sobol"] if r["output"] == output]
    rows.sort(key=lambda r: -r["ST"])
    short = {u["key"]: u["short"] for u in study["unknowns"]}
    names = [
        f"{short[r['unknown']]} ({r['ST']:.2f} +- {r['ST_conf']:.2f})"
        for r in rows
        if r["ST"] >= DOMINANT_ST
    ]
    return ", ".join(names) if names else "none above S_T 0.1"


def _morris_top(study: dict, output: str, n: int = 2) -> str:
    """The ``n`` largest Morris mu* of an output (on model runs, whatever the surrogate)."""
    rows = sorted(
        (r for r in study["morris"] if r["output"] == output), key=lambda r: -r["mu_star"]
    )
    short = {u["key"]: u["short"] for u in study["unknowns"]}
    return ", ".join(f"{short[r['unknown']]} {r['mu_star']:.3g}" for r in rows[:n])


def section(study: dict) -> list[str]:
    """Markdown lines of the section (``study`` is the content of ``study.json``)."""
    level = int(round(100 * study["interval_level"]))
    runs = study["runs"]
    val = {r["output"]: r for r in study["surrogate"]["validation"]}
    limit = study["surrogate"].get("max_relative_rmse", 0.3)
    out = [
        "## Unknown inputs: sensitivity and identification",
        "",
        f"Model runs: {runs['morris']} Morris, {runs['train']} training, {runs['holdout']} "
        f"held out ({sum(runs.values())} in all). Morris mu* (the mean change of the output "
        "over an unknown's whole range) is on the model runs; Sobol indices and the "
        "identification are on a Gaussian-process surrogate trained on the Morris and "
        "training runs, reported for an output only when the surrogate passes its held-out "
        f"check (RMSE at most {limit:g} of the held-out runs' spread; relative RMSE in the "
        "table).",
        "",
        "| output | largest Morris mu* (model runs) | dominant unknowns (total Sobol index "
        f"+- 95 % CI) | surrogate RMSE (relative) | prior {level} % range |",
        "|---|---|---|---|---|",
    ]
    for name in study["outputs"]:
        v = val.get(name, {})
        pr = study["prior_predictions"][name]
        ok = v.get("passed", False)
        dom = _dominant(study, name) if ok else "not reported: surrogate failed its check"
        band = f"{pr[1]:.4g} - {pr[2]:.4g}" if ok else "-"
        out.append(
            f"| `{name}` | {_morris_top(study, name)} | {dom} | {v.get('rmse', float('nan')):.3g} "
            f"({v.get('relative_rmse', float('nan')):.2f}) | {band} |"
        )
    ident = study.get("identification")
    if not ident:
        return out + ["", "No measurements given (analysis.measurements): no identification."]
    withheld = study.get("identification_withheld") or []
    if withheld:
        return out + [
            "",
            "Identification withheld: the surrogate fails its held-out check on the measured "
            + ", ".join(f"`{n}`" for n in withheld)
            + ", so a posterior through it is no result (the files are written, not reported).",
        ]
    out += [
        "",
        "**Identification (a fit to the measurements, asked for here):** "
        + "; ".join(
            f"`{m['output']}` = {m['value']:g} +- {m['sd']:g}" for m in ident["measurements"]
        )
        + ".",
        "",
        f"| unknown | identified median | {level} % interval | prior {level} % interval | "
        "verdict |",
        "|---|---|---|---|---|",
    ]
    for r in ident["unknowns"]:
        out.append(
            f"| `{r['unknown']}` | {r['median']:.4g} (fitted) | {r['low']:.4g} - "
            f"{r['high']:.4g} | {r['prior_low']:.4g} - {r['prior_high']:.4g} | "
            f"{r['verdict']} |"
        )
    for m in ident["measurements"]:
        reach = m["reachable"]
        if reach["gap_sd"] > 2:
            out += [
                "",
                f"`{m['output']}` = {m['value']:g} lies {reach['gap_sd']:.1f} measurement "
                f"sd outside what the prior ranges give ({reach['low']:.4g} - "
                f"{reach['high']:.4g}): no setting of the unknowns explains it; the "
                "posterior then leans on the edge of the ranges and the gap is a model "
                "discrepancy, not an identified value.",
            ]
    if ident["correlations"]:
        out += [
            "",
            "Posterior correlations: "
            + ", ".join(f"`{c['a']}` / `{c['b']}` {c['rho']:+.2f}" for c in ident["correlations"])
            + ".",
        ]
    pred = ident["predictions"]
    out += [
        "",
        f"Predictions with {level} % bands given the measurements (posterior; the "
        "unknowns' spread and the surrogate's error): "
        + "; ".join(f"`{n}` {v[0]:.4g} ({v[1]:.4g} - {v[2]:.4g})" for n, v in pred.items())
        + ".",
    ]
    return out

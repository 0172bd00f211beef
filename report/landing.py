"""The report's landing page: the answer at a glance, rendered from the summary's sections.

``results/report/summary_landing.html`` is an HTML fragment (its own style, figures embedded as
data URIs) that the workflow's global report description (``report/landing.rst``)
includes, so ``snakemake --report`` opens on it; it also reads on its own in a browser.
It holds, top to bottom: one sentence per question (largest K_V and where, K_V at each
steady speed, the dangerous speeds with their modes), the predicted-vs-measured table
(fits marked), the K_V and gauge figures, the published model beside this one, the
inputs the answer depends on most, and the dangerous-speeds table. Every table is a
:class:`report.sections.Section` of :mod:`report.summary`, the same objects that
``results/summary.md`` renders.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

from report.sections import Section, inline_html, keys_html
from report.summary import SAME_SPEED_HZ, Peak, SummaryInputs, build_sections, resonance_peaks

#: Keys of the summary sections shown as tables on the landing page, in order.
LANDING_TABLES = ("predicted-vs-measured", "dangerous-speeds")

#: The inputs the answer depends on most (shown with their values and docs links).
KEY_INPUTS = (
    ("geometry.gear_a.relief.v_max_um", "tip relief of gear 11, um"),
    ("geometry.gear_b.relief.v_max_um", "tip relief of gear 12, um"),
    ("geometry.face_width_mm", "face width, mm"),
    ("dynamics.mesh_damping_ratio", "test-mesh damping ratio (null = the rig file's)"),
    ("analysis.iso6336.accuracy_grade", "ISO 1328-1 accuracy grade (ISO 6336 overlay)"),
    ("dynamics.torque_Nm", "torque locked into the loop, N m"),
)

#: Dangerous speeds named in the answer sentence (strongest first).
N_DANGEROUS = 4

#: Path from results/report.html (where the report is written) to the repository root.
REPO_FROM_REPORT = "../"

CSS = """
#gear-landing { font-size: 14px; line-height: 1.35; color: #1f2937; max-width: 1500px; }
#gear-landing h1 { font-size: 22px; margin: 0 0 4px 0; }
#gear-landing h2 { font-size: 16px; margin: 14px 0 4px 0; }
#gear-landing p { margin: 4px 0; }
#gear-landing ul.answer { margin: 4px 0 8px 0; padding-left: 18px; list-style: disc; }
#gear-landing ul.answer li { margin: 2px 0; }
#gear-landing table { border-collapse: collapse; font-size: 12px; margin: 4px 0; width: auto; }
#gear-landing th, #gear-landing td { border: 1px solid #d1d5db; padding: 1px 4px;
  text-align: left; vertical-align: top; }
#gear-landing th { background: #f3f4f6; }
#gear-landing tr.fit td { background: #fef3c7; }
#gear-landing .grid { display: grid; grid-template-columns: minmax(0, 1.1fr) minmax(0, 1fr);
  gap: 16px; align-items: start; }
#gear-landing figure { margin: 0; }
#gear-landing img { width: 100%; height: auto; margin: 0; }
#gear-landing figcaption, #gear-landing .note, #gear-landing .keys { font-size: 12px;
  color: #4b5563; }
#gear-landing code { font-size: 12px; font-weight: normal; }
#gear-landing a code { color: #1d4ed8; }
#gear-landing a { text-decoration: none; }
#gear-landing code::before, #gear-landing code::after { content: none; }
#gear-landing table.pvm td:first-child { min-width: 12em; }
#gear-landing .grid > div { min-width: 0; overflow-x: auto; }
"""

#: Widens the report's description column (Snakemake's template keeps it narrow) and puts
#: the rule graph below the description instead of beside it, so the first view of
#: ``snakemake --report`` is this page; only applies where this page is shown.
REPORT_CSS = """
div.prose:has(#gear-landing) { max-width: none !important; width: 100%; }
div.flex:has(> div > div.prose #gear-landing) { flex-direction: column; }
div.h-screen.items-center:has(#gear-landing) { align-items: flex-start;
  justify-content: flex-start; }
div.py-2:has(#gear-landing) { width: 100%; }
"""


def _img(path: str | Path | None, alt: str) -> str:
    if not path or not Path(path).exists():
        return f'<p class="note">{html.escape(alt)}: figure not available.</p>'
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}">'


def _figure(path, alt: str, caption: str, keys: tuple[str, ...]) -> str:
    return (
        f"<figure>{_img(path, alt)}<figcaption>{inline_html(caption)} Config keys: "
        f"{keys_html(keys, REPO_FROM_REPORT)}.</figcaption></figure>"
    )


def _reference_peaks(inp: SummaryInputs) -> tuple[str, list[Peak]]:
    """The first mesh model's survey peaks (the reference law of the answer)."""
    if not inp.kv:
        return "", []
    case = next(iter(inp.kv))
    return case, resonance_peaks({case: inp.kv[case]}, inp.campbell, inp.teeth)


def answer_sentences(inp: SummaryInputs, steady: list[tuple[float, float]]) -> list[str]:
    """One sentence per question: largest K_V, K_V at each steady speed, dangerous speeds."""
    case, peaks = _reference_peaks(inp)
    out = []
    if peaks:
        p = max(peaks, key=lambda q: q.kv)
        mode = f", mode {p.mode}" if p.mode is not None else ""
        out.append(
            f"Largest K_V in the surveyed speed range ({case} mesh law): "
            f"<b>{p.kv:.3f}</b> at {p.mesh_frequency_Hz:.0f} Hz mesh frequency "
            f"({p.shaft_rpm:.0f} rpm{mode})."
        )
    if steady:
        speeds = "; ".join(
            f"<b>{k:.3f}</b> at {f:.0f} Hz ({60 * f / inp.teeth:.0f} rpm)" for f, k in steady
        )
        out.append(f"K_V at the steady speeds (mesh force, steady state): {speeds}.")
    if peaks:
        named = ", ".join(
            f"<b>{p.shaft_rpm:.0f} rpm</b> ({p.mesh_frequency_Hz:.0f} Hz, K_V {p.kv:.2f}"
            + (f", mode {p.mode}" if p.mode is not None else "")
            + ")"
            for p in sorted(peaks, key=lambda q: -q.kv)[:N_DANGEROUS]
        )
        out.append(f"Dangerous speeds (resonance peaks, {case} law): {named}.")
    return out


def published_lines(inp: SummaryInputs) -> list[str]:
    """The published model beside this one in three lines (``case_comparison.json``)."""
    from report.io import read_json

    if not inp.case_comparison or not Path(inp.case_comparison).exists():
        return []
    cases = read_json(inp.case_comparison).get("cases", {})
    if "paper" not in cases:
        return []
    ours = {c: d for c, d in cases.items() if c != "paper"}
    pap = cases["paper"]

    def peak(d: dict) -> str:
        return f"{d['peak_kv']:.3f} at {d['peak_mesh_frequency_Hz']:.0f} Hz"

    out = [
        "Strongest survey peak: published law "
        + peak(pap)
        + "; this model "
        + ", ".join(f"{c} {peak(d)}" for c, d in ours.items() if "peak_kv" in d)
        + "."
    ]
    if "endurance_kv" in pap:
        f_end = pap.get("endurance_mesh_frequency_Hz", 0.0)
        ref = [m for m in inp.pub()["dynamic_overload_factor_measured"]
               if abs(m["mesh_frequency_Hz"] - f_end) < SAME_SPEED_HZ]  # fmt: skip
        measured = f"{ref[0]['K_V']}" if ref else "n/a at this speed"
        out.append(
            f"K_V at {f_end:.0f} Hz: published law {pap['endurance_kv']:.3f}; this model "
            + ", ".join(
                f"{c} {d['endurance_kv']:.3f}" for c, d in ours.items() if "endurance_kv" in d
            )
            + f"; measured {measured}."
        )
    out.append(
        "The published law: secant stiffness, the FE loaded static transmission error as the "
        "excitation; this model: the FE tangent stiffness and force-approach law "
        '(<a href="#published-model">full comparison below</a>).'
    )
    return out


def inputs_table(values: dict) -> str:
    """The inputs the answer depends on most: key (linked to its docs), value, meaning."""
    rows = []
    for key, what in KEY_INPUTS:
        if key not in values:
            continue
        v = values[key]
        shown = "null" if v is None else html.escape(str(v))
        rows.append(
            f"<tr><td>{keys_html([key], REPO_FROM_REPORT)}</td><td>{shown}</td>"
            f"<td>{html.escape(what)}</td></tr>"
        )
    if not rows:
        return ""
    return (
        "<table><thead><tr><th>config key</th><th>value</th><th>meaning</th></tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


def landing_html(
    inp: SummaryInputs,
    sections: list[Section] | None = None,
    kv_figure: str | Path | None = None,
    gauges_figure: str | Path | None = None,
) -> str:
    """The landing page's HTML fragment (see the module docstring)."""
    from formats.table import read as read_table

    sections = build_sections(inp) if sections is None else sections
    by_key = {s.key: s for s in sections}
    steady = []
    if inp.steady_kv and Path(inp.steady_kv).exists():
        t = read_table(inp.steady_kv)
        steady = [
            (float(f), float(k)) for f, k in zip(t["mesh_frequency_Hz"], t["kv"], strict=True)
        ]
    sentences = "".join(f"<li>{s}</li>" for s in answer_sentences(inp, steady))
    pvm = by_key.get("predicted-vs-measured")
    kv_keys = by_key["survey-peaks"].config_keys if "survey-peaks" in by_key else ()
    if inp.band:
        kv_keys = (*kv_keys, "geometry.deviations", "dynamics.band")
    kv_cap = (
        "K_V = peak / static mesh force against mesh frequency (lower axis) and shaft speed "
        "(upper axis, rpm): survey curves per mesh law, steady-state points, the measured "
        "K_V, the ISO 6336-1 Method B curve; dotted red lines mark the dangerous speeds "
        "(numbered by strength, rpm in the legend), shading where the teeth separate. "
        + (
            f"Purple: the survey with the tooth deviations of {next(iter(inp.band))}, median "
            "(line) and percentile band of its realizations, window by window (legend)."
            if inp.band
            else "Ideal gears (no tooth deviations): no K_V band."
        )
    )
    gauge_cap = (
        "Root strain gauge over one gear turn: the FE signal at 150 N m (static) and the "
        "predicted signal at the endurance speed."
    )
    published = "".join(f"<li>{s}</li>" for s in published_lines(inp))
    rest = [by_key[k] for k in LANDING_TABLES[1:] if k in by_key]
    if "published-model" in by_key:
        rest.append(by_key["published-model"])
    parts = [
        f"<style>{CSS}{REPORT_CSS}</style>",
        '<div id="gear-landing">',
        "<h1>Dynamic load factor K_V of the test gear pair: the answer</h1>",
        '<div class="grid"><div>',
        f'<ul class="answer">{sentences}</ul>',
        pvm.html(table_class="pvm") if pvm else "",
        "</div><div>",
        _figure(kv_figure, "K_V against speed", kv_cap, kv_keys),
        "</div></div>",
        '<div class="grid"><div>',
        "<h2>Published model beside this one</h2>",
        f'<ul class="answer">{published}</ul>' if published else "<p>not available</p>",
        "<h2>The inputs the answer depends on most</h2>",
        inputs_table(inp.values),
        "</div><div>",
        _figure(
            gauges_figure,
            "strain gauge signal",
            gauge_cap,
            ("fem.gauges", "analysis.gauges", "dynamics.steady.mesh_frequencies_Hz"),
        ),
        "</div></div>",
        *(s.html() for s in rest),
        '<p class="note">All tables: <code>results/summary.md</code>; every figure: the '
        "report's categories (menu on the left).</p>",
        "</div>",
    ]
    text = "\n".join(parts)
    return text.encode("ascii", "xmlcharrefreplace").decode()


#: Sections whose tables the K_V figure's caption in the report shows.
CAPTION_TABLES = ("dangerous-speeds", "predicted-vs-measured")


def caption_rst(sections: list[Section]) -> str:
    """reStructuredText of the K_V figure's tables for its caption in the report."""
    by_key = {s.key: s for s in sections}
    return "\n".join(by_key[k].rst() for k in CAPTION_TABLES if k in by_key)

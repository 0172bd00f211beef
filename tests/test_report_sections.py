"""The summary's sections: one object rendered as Markdown, HTML and reStructuredText;
the K_V figure's rpm axis, dangerous speeds and band; the summary command's config values."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from docutils.core import publish_parts

from report.sections import Section, config_anchor
from report.synthetic import write_tree
from tests.conftest import ROOT

PUBLISHED = ROOT / "data" / "published_results.yaml"


def _section() -> Section:
    return Section(
        key="k",
        title="A table",
        intro="Read from `x.csv`.",
        header=("quantity", "predicted", "reference"),
        rows=[("stiffness, MN/m", "31", "30.8"), ("gauge p-p, microstrain", "1022", "1017")],
        fits={1: "gauge position chosen to match 1017"},
        config_keys=("fem.gauges.tangent_angle_deg",),
    )


def test_one_section_renders_the_same_rows_in_markdown_html_and_rst():
    sec = _section()
    md = sec.markdown()
    assert "| gauge p-p, microstrain (fit) | 1022 | 1017 |" in md
    assert any(ln.startswith("(fit) gauge p-p, microstrain: gauge position") for ln in md)
    back = Section.from_markdown("k", md)
    assert back.title == sec.title and back.header == sec.header
    assert back.rows[0] == sec.rows[0] and back.rows[1][0] == "gauge p-p, microstrain (fit)"
    page = sec.html()
    assert '<tr class="fit"><td>gauge p-p, microstrain (fit)</td><td>1022</td>' in page
    assert "<code>x.csv</code>" in page and 'href="docs/config.md#femgauges"' in page
    body = publish_parts(sec.rst(), writer="html")["html_body"]
    cells = re.findall(r"<td>(?:<p>)?(.*?)(?:</p>)?</td>", body)
    assert cells[-3:] == ["gauge p-p, microstrain (fit)", "1022", "1017"], cells
    assert "fem.gauges.tangent_angle_deg" in body


def test_config_anchor_is_the_heading_of_the_keys_section():
    assert config_anchor("geometry.gear_a.relief.v_max_um") == "docs/config.md#geometrygear_arelief"
    assert config_anchor("geometry.face_width_mm") == "docs/config.md#geometry"
    text = (ROOT / "docs" / "config.md").read_text()
    assert "### `geometry.gear_a.relief`" in text or "#### `geometry.gear_a.relief`" in text


def test_calibrated_values_are_marked_as_fits(tmp_path):
    from report.summary import SummaryInputs, predicted_vs_measured, schema_default

    angle = schema_default("fem.gauges.tangent_angle_deg")
    values = {"fem.gauges.tangent_angle_deg": angle,
              "fem.calibration.target_k_midrange_MN_per_m": None}  # fmt: skip
    sec = predicted_vs_measured(SummaryInputs(PUBLISHED, values=values))
    assert [sec.rows[i][0] for i in sec.fits] == [
        "gauge peak-to-peak at 150 N m, 140 Hz, microstrain"
    ]
    values = {"fem.gauges.tangent_angle_deg": angle + 5.0,
              "fem.calibration.target_k_midrange_MN_per_m": 30.8}  # fmt: skip
    sec = predicted_vs_measured(SummaryInputs(PUBLISHED, values=values))
    assert [sec.rows[i][0] for i in sec.fits] == ["midrange mesh stiffness at 150 N m, MN/m"]


def test_landing_answers_with_the_survey_peaks_and_steady_points(tmp_path):
    from formats.kv import read as read_kv
    from report.landing import landing_html
    from report.summary import SummaryInputs

    res = tmp_path / "results"
    write_tree(res, survey_duration_s=0.2)
    steady = tmp_path / "kv_steady.csv"
    steady.write_text("mesh_frequency_Hz,kv\n6533.3,1.073\n")
    kv = {"linear": str(res / "dynamics" / "kv_linear.csv")}
    inp = SummaryInputs(
        PUBLISHED, kv=kv, steady_kv=steady, campbell=res / "dynamics" / "campbell_crossings.csv"
    )
    page = landing_html(inp)
    t = read_kv(kv["linear"])
    i = int(np.nanargmax(t["kv"]))
    f = t["mesh_frequency_Hz"][i]
    assert f"<b>{t['kv'][i]:.3f}</b> at {f:.0f} Hz mesh frequency ({60 * f / 56:.0f} rpm" in page
    assert "<b>1.073</b> at 6533 Hz (7000 rpm)" in page
    assert 'id="predicted-vs-measured"' in page and 'id="dangerous-speeds"' in page
    assert page.isascii()


def test_kv_figure_has_an_rpm_axis_dangerous_speeds_and_a_band():
    from report.figures import kv_figure

    f = np.linspace(1400, 9800, 200)
    curve = {"mesh_frequency_Hz": f, "kv": 1 + 0.2 * np.exp(-(((f - 2800) / 50) ** 2)),
             "contact_loss": 0 * f, "back_side_impacts": 0 * f}  # fmt: skip
    band = {"mesh_frequency_Hz": f, "kv_low": curve["kv"] - 0.05, "kv_high": curve["kv"] + 0.05}
    fig = kv_figure({"linear": curve}, {}, [], teeth=56, dangerous=[(2800.0, 1.2)], band=band)
    ax = fig.axes[0]
    top = [a for a in ax.child_axes if "rpm" in a.get_xlabel()]
    assert len(top) == 1
    lo, hi = ax.get_xlim()
    assert top[0].get_xlim() == pytest.approx((60 * lo / 56, 60 * hi / 56))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "dangerous speeds (rpm): 1 3000" in legend  # 60 * 2800 / 56
    assert any(line.get_xdata()[0] == 2800.0 for line in ax.lines if line.get_linestyle() == ":")
    assert "K_V band" in legend


def test_kv_figure_draws_the_deviation_band_of_the_surveys(tmp_path):
    """The band the K_V figure gets is the survey band that report.band writes: per window
    the median and the percentiles of the realizations' surveys; the figure shades exactly
    those edges, draws the median, and its legend names the set and the percentiles."""
    from formats import kv as kv_file
    from report.band import survey_band, write
    from report.cli import read_band
    from report.figures import kv_figure

    f = np.linspace(1400, 9800, 50)
    paths = []
    for k, amp in enumerate((0.1, 0.2, 0.4), start=1):  # three realizations' surveys
        curve = {"mesh_frequency_Hz": f, "kv": 1 + amp * np.exp(-(((f - 2800) / 300) ** 2)),
                 "contact_loss": 0 * f, "back_side_impacts": 0 * f}  # fmt: skip
        paths.append(tmp_path / f"kv_r{k}.csv")
        kv_file.write(paths[-1], curve)
    write(tmp_path / "kv_band_survey.csv", survey_band([str(p) for p in paths], None, 5, 95))
    band = read_band(str(tmp_path / "kv_band_survey.csv"), "grade5")
    peak = int(np.argmin(np.abs(f - 2800)))
    # closed form at a window: 3 values 1 + (0.1, 0.2, 0.4) g, linear percentiles between
    # order statistics (5 %: 0.1 of the way from the 1st to the 2nd; 95 %: 0.9 from 2nd to 3rd)
    g = np.exp(-(((f[peak] - 2800) / 300) ** 2))
    assert band["kv_median"][peak] == pytest.approx(1 + 0.2 * g, rel=1e-5)  # CSV precision
    assert band["kv_low"][peak] == pytest.approx(1 + 0.11 * g, rel=1e-5)
    assert band["kv_high"][peak] == pytest.approx(1 + 0.38 * g, rel=1e-5)
    assert band["label"] == "grade5 deviations: median and 5-95 % of 3 realizations"
    fig = kv_figure({"linear": kv_file.read(paths[0])}, {}, [], band=band)
    ax = fig.axes[0]
    assert band["label"] in [t.get_text() for t in ax.get_legend().get_texts()]
    (fill,) = [c for c in ax.collections if c.get_label() == band["label"]]
    edge = fill.get_paths()[0].vertices
    assert edge[:, 1].max() == pytest.approx(band["kv_high"].max())
    assert edge[:, 1].min() == pytest.approx(band["kv_low"].min())
    assert any(np.array_equal(line.get_ydata(), band["kv_median"]) for line in ax.lines)
    # a set without surveys (dynamics.band.survey_realizations: 0) has no band to draw
    write(tmp_path / "empty.csv", survey_band([], None))
    assert read_band(str(tmp_path / "empty.csv"), "grade5") is None


def test_summary_values_name_a_missing_key():
    from pipeline.config import ConfigError
    from pipeline.params import parse_values

    with pytest.raises(ConfigError, match="geometry.face_width_mm"):
        parse_values(json.dumps({"dynamics.torque_Nm": 150}), "report.cli:summary")
    with pytest.raises(ConfigError, match="face_width_mm"):
        full = {k: None for k in ("fem.calibration.target_k_midrange_MN_per_m",
                                  "dynamics.mesh_damping_ratio")}  # fmt: skip
        parse_values(json.dumps({**_defaults(), **full, "geometry.face_width_mm": -1.0}),
                     "report.cli:summary")  # fmt: skip


def _defaults() -> dict:
    from pipeline.params import command
    from report.summary import schema_default

    return {k: schema_default(k) for k in command("report.cli:summary").keys}


def _captions() -> list[tuple[str, str]]:
    """``(caption file, command id)`` of every figure the rules mark for the report."""
    import re

    found = []
    for smk in sorted((ROOT / "rules").glob("*.smk")):
        for block in re.split(r"\n(?=rule )", smk.read_text()):
            cids = re.findall(r'code\("([^"]+)"\)', block)
            for cap in re.findall(r'caption=f?"\.\./([^"]+)"', block):
                if "{name}" in cap:  # the FE figures' captions, one per figure name
                    names = re.search(
                        r"FEM_FIGURES = \[(.*?)\]", (ROOT / "rules" / "common.smk").read_text()
                    )
                    found += [(cap.replace("{name}", n.strip(' "')), cids[0])
                              for n in names.group(1).split(",")]  # fmt: skip
                else:
                    found.append((cap, cids[0]))
    return found


def test_every_report_caption_names_the_config_keys_of_its_command():
    from report.sections import caption_keys_line

    caps = _captions()
    assert len(caps) >= 15
    for path, cid in caps:
        text = (ROOT / path).read_text()
        want = caption_keys_line(cid)
        assert want in text, f"{path}: put this line in it:\n{want}"


def test_published_model_in_three_lines(tmp_path):
    from report.landing import published_lines
    from report.summary import SummaryInputs

    cmp = {"cases": {
        "linear": {"peak_kv": 1.195, "peak_mesh_frequency_Hz": 2761.0, "endurance_kv": 1.037},
        "paper": {"peak_kv": 0.986, "peak_mesh_frequency_Hz": 2697.0, "endurance_kv": 0.836,
                  "endurance_mesh_frequency_Hz": 6533.0},
    }}  # fmt: skip
    path = tmp_path / "case_comparison.json"
    path.write_text(json.dumps(cmp))
    lines = published_lines(SummaryInputs(PUBLISHED, case_comparison=path))
    assert len(lines) == 3
    assert lines[0] == (
        "Strongest survey peak: published law 0.986 at 2697 Hz; this model linear 1.195 at 2761 Hz."
    )
    assert (
        lines[1] == "K_V at 6533 Hz: published law 0.836; this model linear 1.037; measured 1.36."
    )
    assert 'href="#published-model"' in lines[2]

"""The unknowns study: design, screening, surrogate and identification (no FE here)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline import config as cfg
from pipeline.config import ConfigError
from report import surrogate as sg
from report import unknowns as uq
from sweeps import unknowns as ud
from tests.conftest import ROOT


def _config(**uncertainty):
    c = cfg.validate({})
    c["analysis"]["uncertainty"].update(uncertainty)
    return c


def test_morris_trajectories_read_by_salib_give_known_effects():
    """y = 3 u0 + 2 u1^2 + 0 u2: mu* of u0 is 3 exactly, of u2 zero, of u1 in (0, 4)."""
    u = ud.morris_trajectories(3, 12, 4, seed=3)
    assert u.shape == (12 * 4, 3)
    steps = np.abs(np.diff(u.reshape(12, 4, 3), axis=1))
    # one factor per step, by delta = 4 / 6
    assert np.all(np.sum(steps > 1e-12, axis=2) == 1)
    assert np.allclose(steps[steps > 1e-12], 2.0 / 3.0)
    y = 3 * u[:, 0] + 2 * u[:, 1] ** 2
    m = uq.morris(u, y, ["a", "b", "c"], 4, seed=1)
    assert m["mu_star"][0] == pytest.approx(3.0)
    assert m["mu_star"][2] == pytest.approx(0.0, abs=1e-12)
    assert 0.5 < m["mu_star"][1] < 4.0
    assert list(uq.influential({"y": m["mu_star"]}, 0.05)) == [True, True, False]


def test_latin_hypercube_fills_every_stratum():
    u = ud.latin_hypercube(10, 4, seed=2)
    for j in range(4):
        assert sorted(np.floor(u[:, j] * 10).astype(int)) == list(range(10))


def test_nested_sequence_shares_bodies_and_grows_without_redoing_runs():
    body = [False, True, False, True]
    u = ud.nested_sequence(12, body, 4, seed=3)
    assert len({tuple(r) for r in u[:, [1, 3]]}) == 3  # 12 runs, 4 per body
    assert len({tuple(r) for r in u[:, [0, 2]]}) == 12
    assert np.array_equal(ud.nested_sequence(20, body, 4, seed=3)[:12], u)
    # space-filling: every quarter of each coordinate holds 2-4 of the 12 runs
    for j in (0, 2):
        counts = np.bincount(np.floor(u[:, j] * 4).astype(int), minlength=4)
        assert counts.min() >= 2 and counts.max() <= 4


def test_repeated_morris_sample_is_run_once_and_listed_in_order():
    c = _config(morris_trajectories=6)
    c["analysis"]["unknowns"] = c["analysis"]["unknowns"][:1]  # 1 unknown: few distinct rows
    study = ud.plan(c)
    assert len(study.order["morris"]) == 6 * 2
    assert len(study.points["morris"]) < 12  # a 4-level grid repeats rows
    assert set(study.order["morris"]) == set(study.points["morris"])


def test_default_plan_shares_fe_bodies_where_only_gaps_or_dynamics_vary():
    study = ud.plan(_config())
    pts = study.all_points()
    assert study.n_runs == 4 * 8 + 32 + 8
    by_fe: dict[str, list] = {}
    for p in pts:
        by_fe.setdefault(p.fe_id, []).append(p)
    for fe_id, group in by_fe.items():
        body_values = {
            tuple((k, v) for k, v in p.overrides.items() if ud.changes_body(k)) for p in group
        }
        assert len(body_values) == 1
        # the body itself carries the base config's reliefs, backlash and grade
        body = study.fe[fe_id]
        assert body["geometry"]["gear_a"]["relief"]["v_max_um"] == 30.0
        assert body["geometry"]["backlash_mm"] == 0.075
        ((_, bore), (_, angle)) = next(iter(body_values))
        assert body["geometry"]["bore_radius_mm"] == bore
        assert body["fem"]["gauges"]["tangent_angle_deg"] == angle
    # only the bore and the gauge angle change the body: a Morris trajectory has three
    assert len(study.fe) <= 3 * 4 + 32 // 4 + 8
    assert not ud.changes_body("geometry.gear_b.relief.v_max_um")
    assert not ud.changes_body("geometry.deviations.accuracy_grade")
    assert not ud.changes_body("dynamics.mesh_damping_ratio")
    assert ud.changes_body("geometry.bore_radius_mm") and ud.changes_body("fem.mesh.h_contact_mm")
    for p in pts:
        assert p.config["fem"]["torques_Nm"] == [p.config["dynamics"]["torque_Nm"]]
        v = p.overrides["geometry.gear_a.relief.v_max_um"]
        assert p.config["geometry"]["gear_a"]["relief"]["v_max_um"] == v
        assert 10.0 <= v <= 50.0


def test_point_ids_are_stable_and_follow_the_values():
    a, b = ud.plan(_config()), ud.plan(_config())
    assert list(a.points["morris"]) == list(b.points["morris"])
    c = ud.plan(_config(seed=2))
    assert set(a.points["morris"]).isdisjoint(c.points["morris"])


@pytest.mark.parametrize(
    "item, words",
    [
        (
            {"key": "geometry.bore_radius_mm", "distribution": "uniform", "low": -5.0,
             "high": 40.0, "source": "x"},
            ["geometry.bore_radius_mm", "-5", "allowed range"],
        ),
        (
            {"key": "fem.gauges.no_such_key", "distribution": "uniform", "low": 1.0,
             "high": 2.0, "source": "x"},
            ["no_such_key", "not a config key"],
        ),
        (
            {"key": "dynamics.mesh_damping_ratio", "distribution": "normal", "mean": 0.05,
             "source": "x"},
            ["mesh_damping_ratio", "needs sd"],
        ),
        (
            {"key": "dynamics.mesh_model", "distribution": "uniform", "low": 0.0,
             "high": 1.0, "source": "x"},
            ["mesh_model", "not a numeric"],
        ),
    ],
)  # fmt: skip
def test_bad_unknown_is_refused_naming_the_key(item, words):
    with pytest.raises(ConfigError) as exc:
        ud.parse_unknowns([item])
    for w in words:
        assert w in str(exc.value)


def test_normal_unknown_maps_quantiles_through_its_cdf():
    (u,) = ud.parse_unknowns([{"key": "fem.gauges.tangent_angle_deg", "distribution": "normal",
                               "mean": 39.0, "sd": 1.0, "source": "x"}])  # fmt: skip
    assert u.value(0.5) == pytest.approx(39.0)
    assert u.value(0.8413447) == pytest.approx(40.0, abs=1e-4)
    assert u.bounds == pytest.approx((39.0 - 3.0902, 39.0 + 3.0902), abs=1e-3)
    assert u.quantile(u.value(0.3)) == pytest.approx(0.3)


def test_schema_default_unknowns_and_measurements_validate():
    c = cfg.validate({})
    keys = [u["key"] for u in c["analysis"]["unknowns"]]
    assert "dynamics.mesh_damping_ratio" in keys and "fem.gauges.tangent_angle_deg" in keys
    assert {m["output"] for m in c["analysis"]["measurements"]} == {
        "gauge_pp_microstrain",
        "kv_gauge_6533Hz",
    }
    bad = copy.deepcopy(c)
    bad["analysis"]["measurements"][0]["sd"] = 0.0
    with pytest.raises(ConfigError, match="sd"):
        cfg.validate(bad)


# --------------------------------------------------------------------------- recovery


def _cheap_model(u: np.ndarray) -> dict[str, np.ndarray]:
    """A smooth stand-in with the study's structure: a gauge reading steep in one unknown
    (the angle), a K_V that falls with damping, a relief that moves both a little, and
    one unknown without effect."""
    u = np.atleast_2d(u)
    gauge = 1017.0 * (1.0 + 0.25 * (u[:, 0] - 0.5)) * (1.0 - 0.01 * u[:, 1])
    kv = 1.0 + 0.35 / (1.0 + 2.0 * u[:, 2]) + 0.02 * u[:, 1] ** 2
    return {"gauge": gauge, "kv": kv}


@pytest.mark.slow
def test_synthetic_measurements_recovered_within_their_intervals():
    """Measurements made by the model at hidden unknowns (noise added) are recovered.

    The surrogate is trained on 40 runs of the stand-in model, as the study trains it on
    model runs; in each of 20 trials the hidden unknowns are drawn from the prior, the
    measurements carry Gaussian noise of the stated sd, and the posterior's 95 % intervals
    must hold the hidden values (pooled: >= 90 %) while being narrower than the prior for
    the unknowns the data constrain.
    """
    with sg.one_thread():
        _recovery()


def _recovery():
    rng = np.random.default_rng(7)
    u_train = ud.latin_hypercube(40, 4, seed=11)
    s = sg.fit(u_train, _cheap_model(u_train), seed=0)
    u_hold = rng.random((10, 4))
    val = sg.validate(s, u_hold, _cheap_model(u_hold))
    assert all(r["relative_rmse"] < 0.05 for r in val)
    # Sobol on the surrogate: the gauge is the angle's, the unknown without effect has none
    st = uq.sobol(s, "gauge", np.ones(4, bool), np.full(4, 0.5), 256, seed=1)["ST"]
    assert st[0] > 0.9 and abs(st[3]) < 0.02
    sd = {"gauge": 8.0, "kv": 0.01}
    hits, widths = [], []
    for trial in range(20):
        hidden = 0.1 + 0.8 * rng.random(4)
        true = _cheap_model(hidden)
        meas = [uq.Measurement(n, float(true[n][0] + sd[n] * rng.standard_normal()), sd[n])
                for n in ("gauge", "kv")]  # fmt: skip
        post = uq.identify(s, meas, 4, walkers=16, steps=600, seed=trial)
        lo, hi = uq.interval(post.u, 0.95)
        # u0 (gauge) and u2 (damping) are the constrained ones; u3 has no effect
        for j in (0, 2):
            hits.append(lo[j] <= hidden[j] <= hi[j])
        ident = uq.identifiability(post.u, 0.95)
        widths.append([r["width_ratio"] for r in ident])
    widths = np.array(widths)
    assert np.mean(hits) >= 0.9, f"coverage {np.mean(hits):.2f}"
    assert np.median(widths[:, 0]) < 0.5 and np.median(widths[:, 2]) < 0.5
    assert np.median(widths[:, 3]) > 0.8  # the unknown without effect stays unconstrained


def test_measurement_of_no_study_output_is_refused_before_any_job():
    c = _config()
    c["analysis"]["measurements"][1]["output"] = "kv_gauge_6000Hz"
    with pytest.raises(ConfigError) as exc:
        ud.plan(c)
    text = str(exc.value)
    assert "analysis.measurements.1.output" in text and "kv_gauge_6000Hz" in text
    assert "kv_gauge_6533Hz" in text  # names what is allowed


def test_workflow_plans_one_fe_job_per_fe_setting(tmp_path):
    """Dry run of `snakemake unknowns` on a small study: jobs as planned, FE shared."""
    import yaml

    from tests.workflow_utils import copy_project, planned_jobs

    c = yaml.safe_load((ROOT / "config.yaml").read_text())
    c["analysis"]["uncertainty"].update(morris_trajectories=2, train_points=2, holdout_points=2)
    work = copy_project(tmp_path / "proj", c)
    study = ud.plan(cfg.validate(yaml.safe_load((work / "config.yaml").read_text())))
    jobs = planned_jobs(work, "unknowns")
    assert jobs["unknowns_point"] == study.n_runs == 2 * 8 + 2 + 2
    assert jobs["unknowns_fe"] == len(study.fe) < study.n_runs
    assert jobs["unknowns_study"] == 1


def test_summary_takes_the_study_section_once_the_study_has_run(tmp_path):
    """Dry runs: without results/unknowns/study.json the summary has no study input; with
    it, the summary command gets the study's section."""
    from tests.workflow_utils import copy_project, snakemake

    work = copy_project(tmp_path / "proj")
    target = ["-n", "-p", "--cores", "1", "results/summary.md"]
    assert "--unknowns" not in snakemake(work, *target).stdout
    unk = work / "results" / "unknowns"
    unk.mkdir(parents=True)
    (unk / "study.json").write_text("{}")
    (unk / "summary.md").write_text("## Unknown inputs\n")
    assert "--unknowns results/unknowns/summary.md" in snakemake(work, *target).stdout


def test_a_config_the_study_cannot_run_stops_only_its_target(tmp_path):
    """A measured K_V at a speed the steady runs lack: `snakemake unknowns` stops before
    any job, naming the key; the default target still plans."""
    import yaml

    from tests.workflow_utils import copy_project, snakemake

    c = yaml.safe_load((ROOT / "config.yaml").read_text())
    c["dynamics"]["steady"]["mesh_frequencies_Hz"] = [6000]
    work = copy_project(tmp_path / "proj", c)
    proc = snakemake(work, "-n", "--cores", "1", "unknowns", check=False)
    assert proc.returncode != 0
    assert "analysis.measurements.1.output" in proc.stdout and "kv_gauge_6533Hz" in proc.stdout
    assert snakemake(work, "-n", "--cores", "1", check=False).returncode == 0


def test_grade_unknown_needs_the_manufactured_pair_and_adds_its_output():
    c = _config()
    names = ud.output_names([6533.0], [5], ud.with_deviations(c))
    assert "kv_mesh_dev_6533Hz" in names
    assert ud.deviation_sets(c) == [("grade5", 1), ("grade5", 2), ("grade5", 3)]
    c["geometry"]["deviations"]["source"] = "none"
    with pytest.raises(ConfigError, match="geometry.deviations.accuracy_grade"):
        ud.plan(c)
    c["analysis"]["unknowns"] = c["analysis"]["unknowns"][:-1]
    assert not ud.deviation_sets(c) and len(ud.plan(c).unknowns) == 6


def test_integer_unknown_takes_each_integer_equally_often():
    item = {"key": "fem.gauges.count", "distribution": "uniform", "low": 1, "high": 3}
    (u,) = ud.parse_unknowns([{**item, "source": "x"}])
    vals = [u.value(q) for q in np.linspace(0.0, 1.0, 3001)]
    assert set(vals) == {1.0, 2.0, 3.0}
    assert np.allclose([vals.count(v) / len(vals) for v in (1.0, 2.0, 3.0)], 1 / 3, atol=0.01)
    assert u.value(u.quantile(2.0)) == 2.0


@pytest.mark.slow
def test_study_analysis_writes_indices_identification_and_summary(tmp_path):
    """run_study on runs of the stand-in model: the tables, the figures, the section."""
    from report import unknowns_figures, unknowns_summary
    from report.unknowns_study import run_study

    unknowns = ud.parse_unknowns(cfg.validate({})["analysis"]["unknowns"])[:4]
    freq = np.arange(1400.0, 9801.0, 200.0)

    def runs(u):
        y = _cheap_model(u)
        y = {"gauge_pp_microstrain": y["gauge"], "kv_gauge_6533Hz": y["kv"]}
        curve = 1.0 + 0.1 * np.outer(u[:, 2], np.exp(-(((freq - 2800.0) / 300.0) ** 2)))
        return u, y, curve

    data = {"morris": runs(ud.morris_trajectories(4, 4, 4, seed=1)),
            "train": runs(ud.latin_hypercube(12, 4, seed=2)),
            "holdout": runs(ud.latin_hypercube(5, 4, seed=3))}  # fmt: skip
    p = {**cfg.validate({})["analysis"]["uncertainty"], "steps": 300, "sobol_samples": 128}
    meas = [{"output": "gauge_pp_microstrain", "value": 1017.0, "sd": 10.0, "source": "x"},
            {"output": "kv_gauge_6533Hz", "value": 1.6, "sd": 0.05, "source": "x"}]  # fmt: skip
    nominal = {x.key: x.value(0.5) for x in unknowns}
    with sg.one_thread():
        study = run_study(unknowns, data, freq, p, meas, nominal, tmp_path)
    for name in ("morris", "sobol", "surrogate_validation", "identified", "predictions",
                 "prediction_curve", "posterior"):  # fmt: skip
        assert (tmp_path / f"{name}.csv").stat().st_size > 0, name
    ident = {r["unknown"]: r for r in study["identification"]["unknowns"]}
    # the gauge pins the first unknown (the stand-in's "angle"); K_V 1.6 is out of reach
    assert ident[unknowns[0].key]["verdict"] == "constrained"
    gap = {m["output"]: m["reachable"]["gap_sd"] for m in study["identification"]["measurements"]}
    assert gap["kv_gauge_6533Hz"] > 2 and gap["gauge_pp_microstrain"] == 0
    text = "\n".join(unknowns_summary.section(study))
    assert "model discrepancy" in text and "(fitted)" in text
    unknowns_figures.sensitivity_figure(study, tmp_path / "s.png")
    unknowns_figures.identification_figure(study, tmp_path / "i.png")
    assert (tmp_path / "s.png").stat().st_size > 0 and (tmp_path / "i.png").stat().st_size > 0


def test_default_study_corners_pass_the_config_checks():
    """The default unknowns, every one at its low and at its high end, pass the checks a
    sweep point gets (the grade unknown moves the deviations' grade away from the ISO 6336
    overlay's on purpose)."""
    from sweeps import design as sweeps_design

    c = _config()
    study = ud.plan(c)
    assert "geometry.deviations.accuracy_grade" in [u.key for u in study.unknowns]
    ud.check_extremes(study, sweeps_design._check_point)

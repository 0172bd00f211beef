"""User gauge records: checked before any job starts, inputs of their rule, bounded memory."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
import yaml

from pipeline.config import ConfigError, validate
from report.gauges import read_measured_csv
from tests.conftest import ROOT


def _cfg(**gauges):
    return {"analysis": {"gauges": gauges}}


def _record(path, n=200):
    t = np.arange(n) / 1e5
    path.write_text("time_s,g1\n" + "".join(f"{float(a)!r},{np.sin(a * 1e3):.4f}\n" for a in t))
    return path


def test_half_a_pair_of_records_is_refused_naming_both_keys(tmp_path):
    spd = _record(tmp_path / "speed.csv")
    with pytest.raises(ConfigError) as info:
        validate(_cfg(measured_speed_csv=str(spd)))
    msg = str(info.value)
    assert "analysis.gauges.measured_speed_csv" in msg and str(spd) in msg
    assert "analysis.gauges.measured_reference_csv" in msg
    with pytest.raises(ConfigError, match="measured_reference_csv.*is set but"):
        validate(_cfg(measured_reference_csv=str(spd)))


@pytest.mark.parametrize("which", ["measured_speed_csv", "measured_reference_csv"])
def test_a_record_that_does_not_exist_is_refused_naming_key_and_path(tmp_path, which):
    paths = {
        "measured_speed_csv": str(_record(tmp_path / "speed.csv")),
        "measured_reference_csv": str(_record(tmp_path / "ref.csv")),
    }
    paths[which] = str(tmp_path / "misspeled.csv")
    validate(_cfg(**paths))  # files are checked once, by the workflow
    with pytest.raises(ConfigError) as info:
        validate(_cfg(**paths), check_files=True)
    msg = str(info.value)
    assert f"analysis.gauges.{which}" in msg and "misspeled.csv" in msg and "does not exist" in msg


def test_a_directory_is_not_a_record(tmp_path):
    paths = {"measured_speed_csv": str(tmp_path), "measured_reference_csv": str(tmp_path)}
    with pytest.raises(ConfigError, match="is a directory"):
        validate(_cfg(**paths), check_files=True)


def test_both_records_present_or_none_pass(tmp_path):
    validate(_cfg(), check_files=True)
    validate(
        _cfg(
            measured_speed_csv=str(_record(tmp_path / "s.csv")),
            measured_reference_csv=str(_record(tmp_path / "r.csv")),
        ),
        check_files=True,
    )


def test_reading_a_long_record_needs_about_its_numbers_not_copies_of_its_text(tmp_path):
    """A ~25 MB CSV: peak Python/NumPy allocation while reading < 1.2 x the file size (~8 s).

    Reading the text whole, splitting it into lines and parsing them needed ~7x.
    """
    n = 600_000
    t = np.arange(n) / 1e5
    rng = np.random.default_rng(0)
    data = np.column_stack(
        [t] + [300 * np.sin(t * 4e3 + k) + rng.standard_normal(n) for k in range(3)]
    )
    path = tmp_path / "long.csv"
    with path.open("w") as fh:
        fh.write("# mesh_frequency_Hz: 6533.3\ntime_s,g1,g2,g3\n")
        np.savetxt(fh, data, fmt=["%.8f", "%.4f", "%.4f", "%.4f"], delimiter=",")
    size = path.stat().st_size
    tracemalloc.start()
    try:
        rec = read_measured_csv(path, chunk_rows=20_000)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1.2 * size, f"peak {peak / 1e6:.1f} MB for a {size / 1e6:.1f} MB file"
    assert rec.time_s.size == n and rec.mesh_frequency_Hz == 6533.3
    np.testing.assert_allclose(rec.gauges["g2"], np.round(data[:, 2], 4), atol=1e-9)


def test_chunk_boundaries_do_not_change_the_record(tmp_path):
    path = _record(tmp_path / "r.csv", n=1003)
    a, b = read_measured_csv(path, chunk_rows=7), read_measured_csv(path)
    np.testing.assert_array_equal(a.time_s, b.time_s)
    np.testing.assert_array_equal(a.gauges["g1"], b.gauges["g1"])


def test_a_bad_value_late_in_a_long_file_names_the_file_and_rows(tmp_path):
    path = _record(tmp_path / "r.csv", n=500)
    lines = path.read_text().splitlines()
    lines[450] = lines[450].split(",")[0] + ",oops"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"r\.csv: non-numeric or missing value in data rows 401-"):
        read_measured_csv(path, chunk_rows=100)


# ----------------------------------------------------------------------------- workflow


@pytest.mark.slow
def test_workflow_stops_before_any_job_and_lists_the_records_as_inputs(tmp_path):
    """Snakefile parse time: a misspelled record or half a pair stops `snakemake -n`;
    a valid pair is an input of analysis_gauges and sizes its memory (~40 s)."""
    from tests.workflow_utils import copy_project, snakemake

    base = yaml.safe_load((ROOT / "config.yaml").read_text())
    work = copy_project(tmp_path / "wf")
    spd, ref = _record(work / "speed rec.csv", n=40_000), _record(work / "ref.csv")

    def run(**gauges):
        cfg = yaml.safe_load(yaml.safe_dump(base))
        cfg["analysis"]["gauges"].update(gauges)
        (work / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
        return snakemake(
            work, "-n", "--cores", "1", "results/analysis/gauges/gauges.json", check=False
        )

    bad = run(measured_speed_csv="speed_rec.csv", measured_reference_csv="ref.csv")
    assert bad.returncode != 0
    assert "analysis.gauges.measured_speed_csv" in bad.stdout and "speed_rec.csv" in bad.stdout
    assert "does not exist" in bad.stdout and "Job stats" not in bad.stdout
    half = run(measured_speed_csv="speed rec.csv", measured_reference_csv=None)
    assert half.returncode != 0 and "measured_reference_csv" in half.stdout
    ok = run(measured_speed_csv="speed rec.csv", measured_reference_csv="ref.csv")
    assert ok.returncode == 0, ok.stdout[-3000:]
    job = ok.stdout.split("rule analysis_gauges:", 1)[1].split("\n\n", 1)[0]
    assert "speed rec.csv" in job and "ref.csv" in job
    mem = int(job.split("mem_mb=", 1)[1].split(",", 1)[0])
    size_mb = (spd.stat().st_size + ref.stat().st_size) / 1e6
    assert mem >= 1000 + 3 * size_mb

"""Replay the FE gauge signal as measured records and check what the gauge analysis reports.

The FE gauge table (``results/fem/gauges_150Nm.csv``, from ``snakemake
results/fem/gauges_150Nm.csv``) is replayed at the 140 Hz reference for 2 s and,
scaled by K_V = 1.36, at 6533 Hz for 1 s, sampled at 100 kHz with Gaussian noise
(15 microstrain by default), one column per FE gauge, into
``results/benchmarks/gauge_records/``; the workflow then runs its gauge job on
them as user records (``snakemake --configfile`` setting
``analysis.gauges.measured_*_csv``). Prints the reported static peak-to-peak and
K_V against the truth, per gauge and on average::

    PYTHONPATH=$PWD .venv/bin/python benchmarks/gauge_records.py --noise 15 --drift 0.005
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from formats import gauges as gauges_file  # noqa: E402
from formats.table import write as write_table  # noqa: E402
from report.tsa import replay_record  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=str(ROOT / "results"))
    ap.add_argument("--noise", type=float, default=15.0, help="microstrain (std)")
    ap.add_argument("--drift", type=float, default=0.0, help="relative speed change over a record")
    ap.add_argument("--kv", type=float, default=1.36)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ref-s", type=float, default=2.0)
    ap.add_argument("--speed-s", type=float, default=1.0)
    a = ap.parse_args()
    res = Path(a.results)
    fe = gauges_file.read(res / "fem" / gauges_file.name(150))
    cols = sorted(gauges_file.gauge_columns(fe))
    truth = {c: float(np.ptp(fe[c])) for c in cols}
    tmp = res / "benchmarks" / "gauge_records"
    tmp.mkdir(parents=True, exist_ok=True)
    if True:
        recs = {}
        for label, f, dur, scale in (
            ("reference", 140.0, a.ref_s, 1.0),
            ("speed", 6533.3, a.speed_s, a.kv),
        ):
            table = {}
            for i, c in enumerate(cols):
                t, x = replay_record(
                    fe[gauges_file.ANGLE],
                    fe[c],
                    f,
                    dur,
                    56,
                    scale=scale,
                    noise_microstrain=a.noise,
                    drift=a.drift,
                    start_deg=37.0 + 5 * a.seed,
                    seed=a.seed * 10 + i + (100 if label == "speed" else 0),
                )
                table["time_s"] = t
                table[c] = x
            recs[label] = tmp / f"{label}.csv"
            write_table(recs[label], table)
        extra = tmp / "records.yaml"
        extra.write_text(
            "analysis:\n  gauges:\n"
            f"    measured_speed_csv: {json.dumps(str(recs['speed']))}\n"
            f"    measured_reference_csv: {json.dumps(str(recs['reference']))}\n"
        )
        out = res / "analysis" / "gauges" / "gauges.json"
        cmd = [
            sys.executable, "-m", "snakemake", "--cores", "1", "--configfile", "config.yaml",
            str(extra), "--", str(out.relative_to(ROOT)),
        ]  # fmt: skip
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        if r.returncode:
            print(r.stdout[-3000:], r.stderr[-3000:])
            return r.returncode
        m = json.loads(out.read_text())["measured"]
    print(f"noise {a.noise} microstrain, drift {a.drift}, seed {a.seed}")
    for c in cols:
        g = m["per_gauge"][c]
        pp = g["reference"]["pp_microstrain"]
        ci = g["reference"]["pp_ci_microstrain"]
        print(
            f"{c}: static pp {pp:.1f} (true {truth[c]:.1f}, {100 * (pp / truth[c] - 1):+.2f} %) "
            f"CI {ci[0]:.1f}-{ci[1]:.1f}"
            f"; K_V {g['kv']:.4f} (true {a.kv}, {100 * (g['kv'] / a.kv - 1):+.2f} %) "
            f"CI {g['kv_ci'][0]:.4f}-{g['kv_ci'][1]:.4f}"
        )
    t0, pp = truth[cols[0]], m["static_pp_microstrain"]
    print(
        f"mean: static pp {pp:.1f} ({100 * (pp / t0 - 1):+.2f} %), "
        f"K_V {m['kv']:.4f} ({100 * (m['kv'] / a.kv - 1):+.2f} %); samples per mesh period "
        f"{m['samples_per_mesh_period']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""pytest plugin of benchmarks/make_test.py: one JSON line per test, per worker.

Each line holds the test's id, the worker, its start and end (wall clock) and the CPU
time (user + system) that the worker and the processes it waited for spent in it, fixtures
included (a module fixture's teardown counts to the module's last test). Loaded with
``-p suite_times`` and this folder on PYTHONPATH; writes to ``$SUITE_TIMES_DIR``.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest


def _cpu() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    out = os.environ.get("SUITE_TIMES_DIR")
    t0, c0 = time.time(), _cpu()
    yield
    if not out:
        return
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    record = {"id": item.nodeid, "worker": worker, "t0": t0, "t1": time.time()}
    record["cpu"] = _cpu() - c0
    Path(out).mkdir(parents=True, exist_ok=True)
    with open(Path(out) / f"{worker}.jsonl", "a") as fh:
        fh.write(json.dumps(record) + "\n")

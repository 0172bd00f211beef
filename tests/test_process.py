"""A stage command's end without the interpreter's teardown (pipeline/process.py)."""

from __future__ import annotations

import os
import subprocess
import sys

from tests.conftest import ROOT


def test_exit_now_keeps_status_output_and_atexit_handlers():
    code = (
        "import atexit, sys\n"
        "from pipeline.process import exit_now\n"
        "atexit.register(lambda: print('handler ran'))\n"
        "print('unflushed', end='')\n"
        "sys.stderr.write('to stderr')\n"
        "exit_now(3)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 3
    assert proc.stdout == "unflushedhandler ran\n"
    assert proc.stderr == "to stderr"


def test_a_stage_command_keeps_its_exit_status():
    """Bad input is still status 2, with its message (main returns 2 to exit_now)."""
    proc = subprocess.run(
        [sys.executable, "-m", "dynamics", "steady", "--params", "[1]", "--geometry", "x",
         "--rig", "y", "--frequency-Hz", "6533", "--out-json", "unused.json"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert "--params of 'steady' must be a mapping" in proc.stderr


def _after_entry(module: str, then: str, env: dict | None = None) -> str:
    """The last line ``then`` prints after ``python -m module --help`` ran in its process."""
    code = (
        "import gc, os, runpy, sys\n"
        f"sys.argv = [{module!r}, '--help']\n"
        "try:\n"
        f"    runpy.run_module({module!r}, run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        f"{then}\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip().splitlines()[-1]


def test_every_stage_process_runs_one_blas_thread():
    """The stage's entry point sets it before NumPy loads BLAS (idle threads spin on 2 cores)."""
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    # (geometry's package imports NumPy before its __main__ runs: the Snakefile sets it)
    for stage in ("fem", "dynamics", "report", "sweeps", "report.unknowns_cli"):
        last = _after_entry(
            stage,
            "import numpy\n"
            "from threadpoolctl import threadpool_info\n"
            "print(os.environ.get('OPENBLAS_NUM_THREADS'),"
            " sorted({i['num_threads'] for i in threadpool_info()}))",
            env,
        )
        assert last == "1 [1]", (stage, last)


def test_every_stage_process_collects_garbage_rarely():
    from pipeline.process import COLLECT_EVERY

    for module in ("geometry", "fem", "dynamics", "report", "sweeps", "report.unknowns_cli"):
        last = _after_entry(module, "print(gc.get_threshold()[0])")
        assert last == str(COLLECT_EVERY), (module, last)


def test_rare_collections_still_free_cycles():
    """A cycle outlives 7 000 allocations (the default would collect it) but not more
    than the raised threshold; the older generations' thresholds stay Python's."""
    import gc
    import weakref

    from pipeline.process import COLLECT_EVERY, rare_collections

    class Node:
        pass

    before = gc.get_threshold()
    try:
        rare_collections()
        assert gc.get_threshold() == (COLLECT_EVERY, *before[1:])
        gc.collect()
        first = Node()
        first.other = Node()
        first.other.other = first  # reference counting alone never frees it
        alive = weakref.ref(first)
        del first
        keep = [[] for _ in range(7_000)]  # ten times the default threshold
        assert alive() is not None
        keep.extend([] for _ in range(COLLECT_EVERY))
        assert alive() is None
        del keep
    finally:
        gc.set_threshold(*before)


def test_one_blas_thread_keeps_what_the_caller_set(monkeypatch):
    from pipeline.process import BLAS_THREAD_VARIABLES, one_blas_thread

    for name in BLAS_THREAD_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    one_blas_thread()
    assert os.environ["OMP_NUM_THREADS"] == "2"
    assert os.environ["OPENBLAS_NUM_THREADS"] == os.environ["MKL_NUM_THREADS"] == "1"


def test_the_workflow_sets_one_blas_thread_before_anything_imports_numpy():
    lines = (ROOT / "Snakefile").read_text().splitlines()
    code = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    first_call = code.index("_one_blas_thread()")
    assert all(
        ln.startswith(("import os", "from pipeline.process import")) for ln in code[:first_call]
    ), code[:first_call]

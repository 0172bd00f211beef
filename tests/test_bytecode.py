"""The project's bytecode written ahead of its jobs (pipeline/bytecode.py)."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

from pipeline.bytecode import write_bytecode
from pipeline.params import PACKAGES
from tests.conftest import ROOT

NO_WRITES = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}


def _imports(cwd: Path, statement: str) -> tuple[str, str]:
    """stdout and the verbose import trace of ``statement`` run in a fresh interpreter."""
    proc = subprocess.run(
        [sys.executable, "-v", "-c", statement], cwd=cwd, env=NO_WRITES, capture_output=True,
        text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout, proc.stderr


def _package(root: Path, value: int) -> Path:
    pkg = root / "pkg"
    pkg.mkdir(exist_ok=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "mod.py").write_text(f"VALUE = {value}\n")
    return pkg / "mod.py"


def _from_bytecode(trace: str, source: Path) -> bool:
    return f"{importlib.util.cache_from_source(str(source))} matches {source}" in trace


def test_without_it_every_process_compiles_the_sources_again(tmp_path):
    """Why the module exists: PYTHONDONTWRITEBYTECODE leaves no bytecode for the next job."""
    mod = _package(tmp_path, 1)
    for _ in range(2):
        out, trace = _imports(tmp_path, "import pkg.mod; print(pkg.mod.VALUE)")
        assert out == "1\n" and not _from_bytecode(trace, mod)
    assert not (tmp_path / "pkg" / "__pycache__").exists()


def test_a_job_loads_the_written_bytecode_and_an_edit_is_seen(tmp_path):
    mod = _package(tmp_path, 1)
    assert write_bytecode(tmp_path, ["pkg"])
    out, trace = _imports(tmp_path, "import pkg.mod; print(pkg.mod.VALUE)")
    assert out == "1\n" and _from_bytecode(trace, mod)

    # an edit since: Python finds the bytecode stale and compiles the new source
    stamp = mod.stat().st_mtime_ns
    mod.write_text("VALUE = 22\n")
    os.utime(mod, ns=(stamp + 2_000_000_000, stamp + 2_000_000_000))
    out, trace = _imports(tmp_path, "import pkg.mod; print(pkg.mod.VALUE)")
    assert out == "22\n" and not _from_bytecode(trace, mod)
    # and the next write brings the bytecode up to date
    assert write_bytecode(tmp_path, ["pkg"])
    out, trace = _imports(tmp_path, "import pkg.mod; print(pkg.mod.VALUE)")
    assert out == "22\n" and _from_bytecode(trace, mod)


def test_a_module_that_does_not_compile_is_left_to_its_job(tmp_path):
    mod = _package(tmp_path, 3)
    (tmp_path / "pkg" / "broken.py").write_text("def f(:\n")
    assert write_bytecode(tmp_path, ["pkg", "missing_package"]) is False
    assert Path(importlib.util.cache_from_source(str(mod))).is_file()
    proc = subprocess.run(
        [sys.executable, "-c", "import pkg.broken"], cwd=tmp_path, env=NO_WRITES,
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert proc.returncode == 1 and "SyntaxError" in proc.stderr


def test_the_steady_command_loads_every_project_module_from_bytecode():
    assert write_bytecode()
    _, trace = _imports(ROOT, "import dynamics.__main__, dynamics.cli, dynamics.runs")
    loaded = [
        line.split(" from ", 1)[1].strip("'")
        for line in trace.splitlines()
        if line.startswith("# code object from ")
    ]
    project = [p for p in loaded if Path(p).is_relative_to(ROOT / "dynamics")]
    assert len(project) >= 5, loaded[-20:]
    compiled = [
        p
        for p in loaded
        if p.endswith(".py")
        and Path(p).is_relative_to(ROOT)
        and Path(p).relative_to(ROOT).parts[0] in PACKAGES
    ]
    assert compiled == [], compiled


def test_the_workflow_writes_the_bytecode_at_its_start(tmp_path):
    from tests.workflow_utils import copy_project

    work = copy_project(tmp_path / "work")
    for cache in work.glob("*/**/__pycache__"):
        for f in cache.glob("*.pyc"):
            f.unlink()
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--quiet"], cwd=work,
        env=NO_WRITES, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    for module in ("dynamics/runs.py", "dynamics/integrator.py", "fem/contact.py"):
        assert Path(importlib.util.cache_from_source(str(work / module))).is_file(), module
    shutil.rmtree(work)

"""A stage command's end without the interpreter's teardown (pipeline/process.py)."""

from __future__ import annotations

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

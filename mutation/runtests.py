"""Test command of one mutant: pytest with a fresh, empty numba cache directory.

``python mutation/runtests.py [--no-jit] PYTEST_ARGS...``. A fresh NUMBA_CACHE_DIR
means no kernel compiled from the unmutated source (or from another mutant) can
be loaded; ``--no-jit`` runs the kernels as plain Python instead.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile


def main(argv: list[str]) -> int:
    env = dict(os.environ)
    if argv and argv[0] == "--no-jit":
        env["NUMBA_DISABLE_JIT"] = "1"
        argv = argv[1:]
    cache = tempfile.mkdtemp(prefix="numba-mutant-")
    env["NUMBA_CACHE_DIR"] = cache
    try:
        cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *argv]
        return subprocess.call(cmd, env=env)
    finally:
        shutil.rmtree(cache, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

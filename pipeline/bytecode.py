"""The project's own bytecode, written before the jobs that import it.

Every workflow job is a fresh interpreter that imports 30-60 of the project's modules.
Python keeps their compiled form in ``__pycache__`` only where it may write it: with
``PYTHONDONTWRITEBYTECODE`` set (as in many container images, this machine's included)
every job compiled them again from their sources, 0.07 s of a 1 s steady job. The
Snakefile (at each start) and ``make test`` write them here first, for the modules whose
bytecode is missing or older than their source: 0.3 s once, then ~10 ms to find nothing
to do. Python still checks each module's source timestamp at import, so a module edited
since is compiled from its source (and not written) until the next run.

    python -m pipeline.bytecode
"""

from __future__ import annotations

import compileall
from collections.abc import Iterable
from pathlib import Path

from pipeline.params import PACKAGES, ROOT


def write_bytecode(root: Path = ROOT, packages: Iterable[str] = PACKAGES) -> bool:
    """Compile the modules of ``packages`` under ``root`` whose bytecode is missing or stale.

    Parameters
    ----------
    root
        The project folder.
    packages
        Top-level package folders; default: the project's (``pipeline.params.PACKAGES``).

    Returns
    -------
    bool
        Whether every module compiled. A module that does not (a syntax error, a folder
        that cannot be written) is left to the job importing it, which reports the error
        or compiles it in memory as Python always does.
    """
    ok = True
    for name in packages:
        folder = Path(root) / name
        if folder.is_dir():
            ok = bool(compileall.compile_dir(folder, quiet=2, workers=1)) and ok
    return ok


def main() -> int:
    """Write the project's bytecode; status 0 even where a module did not compile."""
    write_bytecode()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

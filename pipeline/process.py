"""A stage command's process: one BLAS thread, rare garbage collections, and its exit
without the interpreter's teardown."""

from __future__ import annotations

import atexit
import gc
import os
import sys
from typing import NoReturn

#: The thread-count variables of the BLAS and OpenMP builds NumPy and SciPy may load.
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def one_blas_thread() -> None:
    """Ask BLAS and OpenMP for one thread (unless the caller's environment says otherwise).

    Call it before NumPy is imported: the Snakefile does, for every job it starts, and
    so do the stages' entry points (:func:`start_stage`; ``geometry``'s package has
    loaded NumPy by then, so its commands get it from the workflow). Each job is serial
    and Snakemake runs one per core: a threaded BLAS starts a thread per core that
    spins while it waits, which took 0.2 s of CPU from a 1 s steady job (from the job
    beside it, on a 2-core machine), and oversubscribed dense solves were 10-50 times
    slower.
    """
    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")


#: Net allocations of container objects between two collections of Python's youngest
#: generation in a stage process (Python's default: 700).
COLLECT_EVERY = 500_000


def rare_collections() -> None:
    """Let Python's cyclic garbage collector run only every :data:`COLLECT_EVERY` allocations.

    Call it first in a stage process. A job builds its long-lived objects at start-up:
    170 000 containers in a steady run, mostly numba's typing and lowering registries,
    which at the default threshold the collector walked in 240 young and 2 full
    collections, 0.09-0.13 s of a 1 s job, and found nothing to free. Reference counting
    frees everything that is not in a cycle at once, whatever the threshold; what the
    collector still does here is collect the cycles a long job leaves (matplotlib's
    figures, for one) once per :data:`COLLECT_EVERY` allocations, where turning it off
    would never collect them, so the memory they hold stays bounded (each default job's
    peak memory within 8.5 MiB of the default threshold's, docs/performance.md).
    """
    gc.set_threshold(COLLECT_EVERY, *gc.get_threshold()[1:])


def start_stage() -> None:
    """What a stage process does before it imports its commands: :func:`rare_collections`
    and :func:`one_blas_thread`."""
    rare_collections()
    one_blas_thread()


def exit_now(status: int | None) -> NoReturn:
    """Exit with ``status`` once the atexit handlers have run and the streams are flushed.

    A command's outputs are written and closed (:mod:`pipeline.atomic`) before its handler
    returns; what the interpreter would do next is free every module's objects one by
    one, which took ~0.3-0.5 s of CPU after a steady run (numba's typing registries and
    LLVM objects: a fifth of the job, benchmarks/startup.py). An exception does not come
    here: it ends the process the usual way, with its traceback.
    """
    atexit._run_exitfuncs()  # e.g. the key trace of pipeline.params
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more to say there
            pass
    os._exit(int(status or 0))

"""The end of a stage command's process: its exit status, without the interpreter's teardown."""

from __future__ import annotations

import atexit
import os
import sys
from typing import NoReturn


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

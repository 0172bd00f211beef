"""The rerun matrix of the source modules: a comment line appended to every project module
reruns exactly the rules that import it (and what is downstream of them).

The companion of tests/test_rerun_matrix.py (the config keys), in a file of its own so
that the two halves of the matrix run on two workers at once, on copies of the same
finished matrix workflow (``matrix_workflow``, built once per session).
"""

from __future__ import annotations

import os

import pytest

from tests.conftest import ROOT
from tests.test_rerun_matrix import (  # noqa: F401 (fixtures)
    _compare,
    _dry,
    finished,
    matrix_workflow,
    rerun,
)


@pytest.mark.slow
def test_every_source_module_reruns_exactly_its_importers(finished):  # noqa: F811
    work, _ = finished
    failures = []
    for module in rerun.source_modules(ROOT):
        path = work / module
        assert path.is_file(), f"{module} is not in the scratch copy"
        text, stat = path.read_text(), path.stat()
        path.write_text(text + "\n# an edit\n")
        try:
            failure = _compare(module, _dry(work))
        finally:
            path.write_text(text)
            os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))
        if failure:
            failures.append(failure)
    assert not failures, "\n".join(failures)

"""The reduced reproduction of the publication on a copy of the session's tiny workflow.

Its own file (not tests/test_e2e.py) so that it can run on the other pytest worker.
"""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_reduced_reproduction_writes_every_row_and_leaves_the_default_untouched(
    tiny_workflow, tmp_path
):
    from tests.reproduction_workflow import run_and_check

    run_and_check(tiny_workflow, tmp_path / "paper")

"""The import closure of a command (a rule's code inputs), and the cache of parsed sources."""

from __future__ import annotations

import ast

import pytest

from pipeline import params

SOURCE = """
import os
from typing import TYPE_CHECKING
if TYPE_CHECKING:
    from fem import contact
else:
    import geometry.gear
try:
    import numpy
except ImportError:
    from dynamics import rig
def skipped():
    import report.kv
    def inner():
        import report.band
def kept():
    x = [i for i in range(3)]
    from formats import table
class Holder:
    def skipped(self):
        import report.frf
"""


def _visible(skip: frozenset[str]) -> set[str]:
    tree = ast.parse(SOURCE)
    return {
        name
        for names, within in params._import_statements(tree)
        if skip.isdisjoint(within)
        for name in names
    }


def test_import_statements_follow_blocks_and_skip_handlers():
    all_names = _visible(frozenset())
    assert {"os", "typing", "geometry.gear", "numpy", "dynamics", "dynamics.rig"} <= all_names
    assert {"report.kv", "report.band", "formats", "formats.table", "report.frf"} <= all_names
    # imports for type hints only never run
    assert "fem.contact" not in all_names and "fem" not in all_names
    # a skipped handler hides its nested functions' imports too, and methods of its name
    kept = _visible(frozenset({"skipped"}))
    assert {"report.kv", "report.band", "report.frf"}.isdisjoint(kept)
    assert {"formats.table", "geometry.gear", "dynamics.rig"} <= kept


def _clear():
    for fn in (params._module_imports, params.code):
        fn.cache_clear()
    params._statements_new.clear()


@pytest.mark.parametrize("state", ["missing", "corrupt", "stale"])
def test_closures_do_not_depend_on_the_cache(tmp_path, monkeypatch, state):
    cids = ["dynamics.cli:steady", "report.cli:summary", "fem.cli:condense"]
    cache = tmp_path / "import_statements.json"
    monkeypatch.setattr(params, "_STATEMENTS_FILE", cache)
    monkeypatch.setattr(params, "_statements_cache", None)
    _clear()
    fresh = {cid: params.code(cid) for cid in cids}
    params._save_statements()
    assert cache.is_file()
    if state == "corrupt":
        cache.write_text("{not json")
    elif state == "stale":
        # an entry of another text under a key no current source has changes nothing
        cache.write_text('{"0000": [[["report.kv"], []]]}')
    else:
        cache.unlink()
    monkeypatch.setattr(params, "_statements_cache", None)
    _clear()
    assert {cid: params.code(cid) for cid in cids} == fresh
    # and from the cache just written
    params._save_statements()
    monkeypatch.setattr(params, "_statements_cache", None)
    _clear()
    assert {cid: params.code(cid) for cid in cids} == fresh
    assert not params._statements_new  # every source came from the cache

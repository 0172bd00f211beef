"""Atomic result files: a failed writer leaves neither a result nor a temporary file."""

from __future__ import annotations

import os

import pytest

from pipeline import atomic


def test_success_moves_file_into_place_with_normal_permissions(tmp_path):
    out = tmp_path / "sub" / "a.json"
    atomic.write_json(out, {"x": 1.5})
    assert out.read_text().strip().startswith("{")
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask
    assert [p.name for p in out.parent.iterdir()] == ["a.json"]


def test_failure_leaves_nothing(tmp_path):
    out = tmp_path / "a.csv"
    with pytest.raises(RuntimeError), atomic.atomic_path(out) as tmp:
        tmp.write_text("half a tab")
        raise RuntimeError("killed mid-write")
    assert list(tmp_path.iterdir()) == []


def test_failure_keeps_previous_complete_result(tmp_path):
    out = tmp_path / "a.txt"
    atomic.write_text(out, "old, complete")
    with pytest.raises(ValueError), atomic.atomic_path(out) as tmp:
        tmp.write_text("new, partial")
        raise ValueError
    assert out.read_text() == "old, complete"


def test_nan_is_refused_in_json(tmp_path):
    with pytest.raises(ValueError):
        atomic.write_json(tmp_path / "a.json", {"k": float("nan")})
    assert not (tmp_path / "a.json").exists()

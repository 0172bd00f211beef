"""Shared test fixtures."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

# Two cores are shared by the whole suite: keep BLAS from oversubscribing them.
os.environ.setdefault("OMP_NUM_THREADS", "1")

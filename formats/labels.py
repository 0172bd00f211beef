"""The label of a number in a result file name: ``150.0`` -> ``"150"``, ``0.05`` -> ``"0.05"``.

The shortest ``%g`` form (six significant digits) without the ``+`` of an exponent, so
that producers, consumers and the rules' wildcards spell a torque, a frequency or a
swept value the same way.
"""

from __future__ import annotations


def number(x: float) -> str:
    """File-name label of a number: 150.0 -> '150', 6533.3 -> '6533.3', 1e7 -> '1e07'."""
    return f"{float(x):g}".replace("+", "")

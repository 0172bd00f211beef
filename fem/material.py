"""Isotropic elasticity in 2-D: plane strain, plane stress, generalized plane strain."""

from __future__ import annotations

from dataclasses import dataclass

ANALYSES = ("plane_strain", "plane_stress", "generalized_plane_strain")


@dataclass(frozen=True)
class Material:
    """Isotropic linear elastic material (SI units)."""

    E: float = 206e9
    nu: float = 0.3

    def lame(self) -> tuple[float, float]:
        """3-D Lame parameters (lambda, mu) in Pa."""
        lam = self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))
        mu = self.E / (2 * (1 + self.nu))
        return lam, mu

    def lame_2d(self, analysis: str) -> tuple[float, float]:
        """In-plane (lambda, mu) of the 2-D analysis.

        Generalized plane strain uses the plane-strain in-plane law; its uniform
        axial strain is an extra unknown added by :mod:`fem.elastic`.
        """
        lam, mu = self.lame()
        if analysis in ("plane_strain", "generalized_plane_strain"):
            return lam, mu
        if analysis == "plane_stress":
            return 2 * lam * mu / (lam + 2 * mu), mu
        raise ValueError(f"analysis must be one of {ANALYSES}, got {analysis!r}")

    def plane_strain_modulus(self) -> float:
        """E / (1 - nu^2), the modulus of line contact in plane strain."""
        return self.E / (1 - self.nu**2)

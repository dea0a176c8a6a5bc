"""Cross-section properties of the blade along its radius, in the rotating hub frame.

Axes: x radial, y in the rotor plane (lag), z along the rotor axis (flap). A section pitched by
alpha about x has its chord along (0, cos alpha, sin alpha). With I_flap = b t^3/12 (about the
chord) and I_lag = t b^3/12 (about the thickness direction) the area moments in hub axes are

    Iyy = int z^2 dA = I_lag sin^2 a + I_flap cos^2 a   (flap bending, with w'')
    Izz = int y^2 dA = I_lag cos^2 a + I_flap sin^2 a   (lag bending, with v'')
    Iyz = int y z dA = (I_lag - I_flap) sin a cos a     (flap-lag coupling)

Inboard of ``root_stiff_end_m`` EA, EI and GJ are multiplied by ``root_stiffness_factor`` (the mass
is not). Pitch applies outboard of the pitch bearing (everywhere when there is none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from h9.config import BladeConfig


@dataclass(frozen=True)
class Section:
    """Section properties of one element (SI units: N, N m^2, kg/m, kg m)."""

    EA: float
    EIyy: float
    EIzz: float
    EIyz: float
    GJ: float
    rhoA: float
    rhoIyy: float
    rhoIzz: float
    rhoIyz: float
    pitch_rad: float

    @property
    def rhoIp(self) -> float:
        """Polar mass moment per length rho (Iyy + Izz), kg m."""
        return self.rhoIyy + self.rhoIzz

    @property
    def trapeze_ratio_m2(self) -> float:
        """(Iyy + Izz) / A: multiplies the tension in the trapeze torsional stiffness."""
        return self.rhoIp / self.rhoA


def translational_only(sec: Section) -> Section:
    """The same section without rotary and polar inertia (mass of the beam axis only)."""
    return replace(sec, rhoIyy=0.0, rhoIzz=0.0, rhoIyz=0.0)


def pitch_at(blade: BladeConfig, pitch_deg: float, x: float) -> float:
    """Pitch angle (rad) of the section at radius x (m)."""
    start = blade.pitch_bearing_m if blade.pitch_bearing_m is not None else 0.0
    return math.radians(pitch_deg) if x > start else 0.0


def section_at(blade: BladeConfig, pitch_deg: float, x: float) -> Section:
    """Properties of the section at radius x (m)."""
    a = pitch_at(blade, pitch_deg, x)
    c2, s2, sc = math.cos(a) ** 2, math.sin(a) ** 2, math.sin(a) * math.cos(a)
    i_f, i_l = blade.inertia_flap_m4, blade.inertia_lag_m4
    iyy = i_l * s2 + i_f * c2
    izz = i_l * c2 + i_f * s2
    iyz = (i_l - i_f) * sc
    stiff = blade.root_stiffness_factor if x < blade.root_stiff_end_m else 1.0
    E, G, rho = blade.youngs_modulus_pa, blade.shear_modulus_pa, blade.density_kg_m3
    return Section(
        EA=stiff * E * blade.area_m2,
        EIyy=stiff * E * iyy,
        EIzz=stiff * E * izz,
        EIyz=stiff * E * iyz,
        GJ=stiff * G * blade.torsion_constant_m4,
        rhoA=rho * blade.area_m2,
        rhoIyy=rho * iyy,
        rhoIzz=rho * izz,
        rhoIyz=rho * iyz,
        pitch_rad=a,
    )


def centrifugal_tension(blade: BladeConfig, omega: float, x: float) -> float:
    """N(x) = Omega^2 int_x^L rhoA xi dxi (N) for the uniform mass distribution."""
    return 0.5 * omega**2 * blade.mass_per_length_kg_m * (blade.length_m**2 - x**2)

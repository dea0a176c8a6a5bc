"""LinearSystem: the linearized equations M q'' + D q' + K q = 0 that every analysis shares.

Both model sides (FEM in :mod:`h9.structure`, Exudyn in :mod:`h9.mbs`) produce one. Units: SI
(q in m or rad, M in kg or kg m^2, D in N s/m, K in N/m).

What every DOF is lives in its :class:`Dofs` table (``system.dofs``; the same columns are also
``system.dof_labels``, ``dof_family``, ``blade_index``, ``blade_dof``, ``dof_position_m``):

* ``labels``: a unique name, e.g. ``"b2.n17.w"`` (blade 2, node 17, flap displacement),
  ``"b1.flap_hinge"``, ``"fus.x"``, ``"susp.alpha"``;
* ``families``: what kind of motion it is, for mode labelling: ``"F"`` flap, ``"L"`` lag,
  ``"T"`` torsion, ``"S"`` axial (extension), ``"R"`` rigid body / fuselage, ``"U"`` suspension;
* ``blade_index``: 0 .. n_blades-1 for DOFs measured relative to a rotating blade, -1 for
  fixed-frame (fuselage, suspension) DOFs. Blade DOFs of equal ``blade_dof`` index are the same
  physical coordinate on different blades (what the multiblade transform needs);
* ``position_m``: radial position of the DOF's node along the blade (NaN off the blade).

``omega_rad_s`` is the main-rotor speed and ``blade_azimuths_rad`` the azimuth of every blade at the
instant the matrices were evaluated (frozen linearization).

Round-off test switch: with the environment variable ``H9_PERTURB_RTOL`` set (e.g. ``1e-13``; the test
suite's ``pytest --perturb 1e-13`` sets it), every LinearSystem built scales each entry of M, D and K by
(1 + rtol r), r in [-1, 1] pseudo-random, seeded by the matrix's name and shape (deterministic; the same
pattern for every matrix of a shape). r is symmetric, so symmetric parts stay symmetric (M) and skew
parts skew (gyroscopic D); zeros stay zero. Arrays a system already holds are not perturbed again when
passed on (:meth:`LinearSystem.with_matrices`, ``dataclasses.replace``, :meth:`LinearSystem.load`). Read
in :func:`perturbation_rtol` only; unset, empty or 0: off. Results that change by more than their
tolerance under it depend on round-off.
"""

from __future__ import annotations

import os
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

FAMILIES = ("F", "L", "T", "S", "R", "U")

PERTURB_ENV = "H9_PERTURB_RTOL"
_perturbed: weakref.WeakValueDictionary[int, np.ndarray] = weakref.WeakValueDictionary()
"""Arrays the switch produced (by id), so that a system passing them on does not perturb them twice."""


def perturbation_rtol() -> float:
    """The round-off test switch (module docstring): relative size from ``H9_PERTURB_RTOL``, 0 when off."""
    value = os.environ.get(PERTURB_ENV, "").strip()
    return float(value) if value else 0.0


def _perturb(a: np.ndarray, name: str, rtol: float) -> np.ndarray:
    """``a`` scaled entry by entry by 1 + rtol r, r symmetric in [-1, 1] seeded by ``name`` and the shape."""
    if _perturbed.get(id(a)) is a:
        return a
    n = a.shape[0]
    r = np.random.default_rng([n, "MDK".index(name)]).uniform(-1.0, 1.0, (n, n))
    r = np.triu(r) + np.triu(r, 1).T
    out = a * (1.0 + rtol * r)
    _perturbed[id(out)] = out
    return out


class NotFinite(ValueError):
    """M, D, K (or the first-order form M^-1 K, M^-1 D) hold NaN or inf: the model's data are not
    physical (a unit slip such as a density of 1e-300 kg/m^3)."""


@dataclass(frozen=True, eq=False)
class Dofs:
    """The DOF table of a system (see module docstring): one entry per DOF in every column."""

    labels: tuple[str, ...]
    families: tuple[str, ...]
    blade_index: np.ndarray
    blade_dof: np.ndarray
    position_m: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.labels)
        for name in ("families", "blade_index", "blade_dof", "position_m"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} has {len(getattr(self, name))} entries, expected {n}")
        bad = set(self.families) - set(FAMILIES)
        if bad:
            raise ValueError(f"unknown DOF families {sorted(bad)}; allowed {FAMILIES}")
        if len(set(self.labels)) != n:
            raise ValueError("DOF labels are not unique")

    def __len__(self) -> int:
        return len(self.labels)

    def __add__(self, other: Dofs) -> Dofs:
        """Both tables, this one first."""
        return Dofs(self.labels + other.labels, self.families + other.families,
                    np.r_[self.blade_index, other.blade_index], np.r_[self.blade_dof, other.blade_dof],
                    np.r_[self.position_m, other.position_m])

    @classmethod
    def fixed(cls, labels: Sequence[str], families: Sequence[str]) -> Dofs:
        """Fixed-frame DOFs (blade_index and blade_dof -1, no blade position)."""
        n = len(labels)
        return cls(tuple(labels), tuple(families), np.full(n, -1), np.full(n, -1), np.full(n, np.nan))

    @classmethod
    def blade(cls, names: Sequence[str], families: Sequence[str], position_m: Sequence[float]) -> Dofs:
        """The DOFs of one blade, named without the blade prefix (blade_dof 0, 1, ...)."""
        n = len(names)
        return cls(tuple(names), tuple(families), np.zeros(n, dtype=int), np.arange(n), np.asarray(position_m, float))

    def on_blades(self, n_blades: int) -> Dofs:
        """``n_blades`` copies of this one-blade table, labelled ``b1.NAME`` ... ``bN.NAME``."""
        n = len(self)
        return Dofs(tuple(f"b{k + 1}.{name}" for k in range(n_blades) for name in self.labels),
                    self.families * n_blades, np.repeat(np.arange(n_blades), n), np.tile(self.blade_dof, n_blades),
                    np.tile(self.position_m, n_blades))


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """M q'' + D q' + K q = 0 with labelled DOFs (see module docstring)."""

    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    dofs: Dofs
    omega_rad_s: float = 0.0
    blade_azimuths_rad: tuple[float, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)
    at_azimuth: Callable[[float], LinearSystem] | None = field(default=None, repr=False)
    """Optional: the same model linearized with blade 1 at another azimuth (for Floquet)."""

    def __post_init__(self) -> None:
        n = self.M.shape[0]
        for name in ("M", "D", "K"):
            a = getattr(self, name)
            if a.shape != (n, n):
                raise ValueError(f"{name} has shape {a.shape}, expected ({n}, {n})")
            if not np.all(np.isfinite(a)):
                raise NotFinite(f"{name} contains NaN or inf")
        if len(self.dofs) != n:
            raise ValueError(f"the DOF table has {len(self.dofs)} entries, expected {n}")
        rtol = perturbation_rtol()
        if rtol:
            for name in ("M", "D", "K"):
                object.__setattr__(self, name, _perturb(getattr(self, name), name, rtol))

    dof_labels = property(lambda self: self.dofs.labels, doc="unique DOF names (Dofs.labels)")
    dof_family = property(lambda self: self.dofs.families, doc="DOF families (Dofs.families)")
    blade_index = property(lambda self: self.dofs.blade_index, doc="blade of every DOF, -1 fixed frame")
    blade_dof = property(lambda self: self.dofs.blade_dof, doc="index of a blade DOF within its blade")
    dof_position_m = property(lambda self: self.dofs.position_m, doc="radius of a blade DOF (m)")

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    @property
    def n_blades(self) -> int:
        return len(self.blade_azimuths_rad)

    @property
    def speed_hz(self) -> float:
        return self.omega_rad_s / (2.0 * np.pi)

    def index(self, label: str) -> int:
        """Position of the DOF called ``label``."""
        try:
            return self.dof_labels.index(label)
        except ValueError:
            raise KeyError(f"no DOF labelled {label!r}") from None

    def with_matrices(self, M: np.ndarray, D: np.ndarray, K: np.ndarray, **changes: Any) -> LinearSystem:
        """Copy with new matrices (same DOFs) and ``changes`` to other fields.

        ``at_azimuth`` is dropped (None) unless ``changes`` gives one: the old one would rebuild the model
        without the new matrices. Without it Floquet refuses the copy (NotApplicable) and MBC skips its
        time-variance check."""
        return replace(self, M=M, D=D, K=K, **{"at_azimuth": None, **changes})

    def state_matrix(self) -> np.ndarray:
        """First-order form x' = A x with x = [q, q']."""
        n = self.n_dof
        Minv_K = np.linalg.solve(self.M, self.K)
        Minv_D = np.linalg.solve(self.M, self.D)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv_K
        A[n:, n:] = -Minv_D
        if not np.all(np.isfinite(A)):
            raise NotFinite("M^-1 K or M^-1 D is not finite: the mass is far too small for the stiffness "
                            "(check the units of density, inertia and stiffness)")
        return A

    def save(self, path: str) -> None:
        """Write M, D, K and the DOF table to an ``.npz`` file."""
        d = self.dofs
        np.savez_compressed(
            path, M=self.M, D=self.D, K=self.K, dof_labels=np.array(d.labels), dof_family=np.array(d.families),
            blade_index=d.blade_index, blade_dof=d.blade_dof, dof_position_m=d.position_m,
            omega_rad_s=self.omega_rad_s, blade_azimuths_rad=np.array(self.blade_azimuths_rad),
        )

    @classmethod
    def load(cls, path: str) -> LinearSystem:
        """Read a system written by :meth:`save`."""
        d = np.load(path)
        M, D, K = d["M"], d["D"], d["K"]
        for a in (M, D, K):  # as saved: not perturbed again (module docstring)
            _perturbed[id(a)] = a
        dofs = Dofs(tuple(str(s) for s in d["dof_labels"]), tuple(str(s) for s in d["dof_family"]),
                    d["blade_index"], d["blade_dof"], d["dof_position_m"])
        return cls(M=M, D=D, K=K, dofs=dofs, omega_rad_s=float(d["omega_rad_s"]),
                   blade_azimuths_rad=tuple(float(a) for a in d["blade_azimuths_rad"]))

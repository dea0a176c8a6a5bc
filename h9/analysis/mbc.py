"""Multiblade (Coleman) coordinates: the time-invariant fixed-frame form of a rotor with N >= 3 blades.

For each blade coordinate j (equal ``blade_dof`` on every blade) the N blade values are written as

  q_kj = z_0j + sum_{m=1}^{(N-1)//2} (z_mc,j cos m psi_k + z_ms,j sin m psi_k) + [N even] z_d,j (-1)^k,

psi_k = psi_k0 + Omega t the azimuth of blade k (in the sense of rotation). With q = T(psi) z and
T' = dT/dpsi the equations M q'' + D q' + K q = 0 become

  M_z = T^T M T,   D_z = T^T (D T + 2 Omega M T'),   K_z = T^T (K T + Omega D T' + Omega^2 M T''),

time-invariant for identical, equally spaced blades even with an anisotropic fixed frame. Their
eigenvalues are the Floquet exponents with fixed-frame frequencies. For dissimilar blades they stay
periodic, so a system whose ``meta["identical_blades"]`` is False is refused (Floquet applies).
Fixed-frame DOFs keep their labels; blade DOF ``b{k}.REST`` becomes ``coll.REST``, ``cyc{m}c.REST``,
``cyc{m}s.REST`` or ``diff.REST``.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np
import scipy.sparse as sp

from h9.analysis.errors import NotApplicable
from h9.linear import LinearSystem
from h9.modes import Modes, family_energy, label_modes, solve

Frame = Literal["fixed", "rotating"]
TIME_VARIANCE_TOL = 1e-4
"""Largest relative change of M_z, D_z, K_z between two azimuths accepted as time-invariant. The
ground-resonance model gives 1e-15, both H9 sides 1e-12; finite-difference noise can give more (an
earlier Exudyn H9: 2e-6); a blade with a 1% different lag damper on the ground-resonance model: 2e-4."""


def harmonics(n_blades: int) -> list[tuple[str, int]]:
    """The multiblade coordinates of an N-blade rotor as (name, harmonic m) in transform order."""
    out = [("coll", 0)]
    for m in range(1, (n_blades - 1) // 2 + 1):
        out += [(f"cyc{m}c", m), (f"cyc{m}s", m)]
    if n_blades % 2 == 0:
        out.append(("diff", 0))
    return out


def coleman_columns(azimuths_rad: np.ndarray, derivative: int = 0) -> np.ndarray:
    """N x N matrix: row k = blade k, column = multiblade coordinate; d^derivative/dpsi^derivative."""
    psi = np.asarray(azimuths_rad, dtype=float)
    n = len(psi)
    cols = []
    for name, m in harmonics(n):
        if name == "coll":
            col = np.full(n, 1.0 if derivative == 0 else 0.0)
        elif name == "diff":
            col = (-1.0) ** np.arange(n) * (1.0 if derivative == 0 else 0.0)
        else:
            phase = m * psi + derivative * np.pi / 2 + (0.0 if name.endswith("c") else -np.pi / 2)
            col = m**derivative * np.cos(phase)
        cols.append(col)
    return np.column_stack(cols)


DISSIMILAR = ("MBC is exact only for identical blades, and this rotor's blades differ: use floquet "
              "(--analysis floquet)")
"""Why MBC refuses a rotor whose ``meta["identical_blades"]`` is False (one line)."""


def unsuitable(system: LinearSystem) -> str | None:
    """Why the MBC analysis does not apply to ``system`` (None: it does): the transform cannot be built
    (:func:`transform_unsuitable`), or the blades are not identical (``meta["identical_blades"]`` False:
    the multiblade system would still be periodic)."""
    reason = transform_unsuitable(system)
    if reason is None and system.meta.get("identical_blades") is False:
        return DISSIMILAR
    return reason


def transform_unsuitable(system: LinearSystem) -> str | None:
    """Why the multiblade transform cannot be built for ``system`` (None: it can; identical blades or not)."""
    n = system.n_blades
    if n < 3:
        return (f"the multiblade transform needs >= 3 blades, this system has {n}; use floquet "
                "(or frozen, exact for blades on a fixed hub)")
    psi = np.asarray(system.blade_azimuths_rad)
    gap = np.angle(np.exp(1j * (psi - psi[0] - 2.0 * np.pi * np.arange(n) / n)))
    if np.max(np.abs(gap)) > 1e-9:
        return "the multiblade transform needs equally spaced blades (azimuth 2 pi k / N apart)"
    bi = np.asarray(system.blade_index)
    bd = np.asarray(system.blade_dof)
    ref = sorted(bd[bi == 0])
    for k in range(1, n):
        if sorted(bd[bi == k]) != ref:
            return f"blade {k + 1} does not have the same blade DOFs as blade 1"
    return None


def transform(system: LinearSystem, derivative: int = 0) -> sp.csr_matrix:
    """The sparse n_dof x n_dof matrix d^j T / dpsi^j (q = T z) at the system's azimuths."""
    reason = transform_unsuitable(system)
    if reason:
        raise NotApplicable(reason)
    n = system.n_dof
    bi = np.asarray(system.blade_index)
    bd = np.asarray(system.blade_dof)
    C = coleman_columns(np.asarray(system.blade_azimuths_rad), derivative)
    rows, cols, vals = [], [], []
    fixed = np.flatnonzero(bi < 0)
    if derivative == 0:
        rows += list(fixed)
        cols += list(fixed)
        vals += [1.0] * len(fixed)
    for j in np.unique(bd[bi >= 0]):
        idx = np.array([np.flatnonzero((bi == k) & (bd == j))[0] for k in range(system.n_blades)])
        r, c = np.meshgrid(idx, idx, indexing="ij")  # row: blade k's DOF; column: coordinate slot
        rows += list(r.ravel())
        cols += list(c.ravel())
        vals += list(C.ravel())
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def _labels(system: LinearSystem) -> tuple[tuple[str, ...], np.ndarray]:
    """MBC DOF labels and harmonic number per DOF (0 for fixed-frame, collective, differential)."""
    names = harmonics(system.n_blades)
    labels = list(system.dof_labels)
    harm = np.zeros(system.n_dof, dtype=int)
    bi = np.asarray(system.blade_index)
    for i in np.flatnonzero(bi >= 0):
        name, m = names[bi[i]]
        rest = labels[i].split(".", 1)[1] if "." in labels[i] else str(system.blade_dof[i])
        labels[i] = f"{name}.{rest}"
        harm[i] = m
    return tuple(labels), harm


def _matrices(system: LinearSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    T, T1, T2 = (transform(system, d) for d in range(3))
    w = system.omega_rad_s
    M, D, K = system.M, system.D, system.K
    MT1 = np.asarray(M @ T1)
    Mz = np.asarray(T.T @ np.asarray(M @ T))
    Dz = np.asarray(T.T @ (np.asarray(D @ T) + 2.0 * w * MT1))
    Kz = np.asarray(T.T @ (np.asarray(K @ T) + w * np.asarray(D @ T1) + w**2 * np.asarray(M @ T2)))
    return Mz, Dz, Kz


def time_variance(system: LinearSystem, other: LinearSystem) -> float:
    """Largest relative difference of the MBC matrices of two instants of the same rotor."""
    a, b = _matrices(system), _matrices(other)
    return max(float(np.max(np.abs(x - y)) / max(np.max(np.abs(x)), 1e-300)) for x, y in zip(a, b))


def mbc_system(system: LinearSystem, check: bool = True) -> LinearSystem:
    """The time-invariant multiblade system of ``system`` (see module docstring).

    With ``check`` it raises NotApplicable (a subclass of ValueError) where MBC does not apply
    (:func:`unsuitable`: the transform cannot be built, or ``meta["identical_blades"]`` is False), and
    for a system that has ``at_azimuth`` the transform is repeated at another instant: if the matrices
    change by more than TIME_VARIANCE_TOL (dissimilar blades that do not say so, blades whose
    coefficients depend on the azimuth in a way MBC cannot remove, or an ``at_azimuth`` that does not
    rebuild this system) it raises NotApplicable too. Without ``at_azimuth`` (e.g. after
    :meth:`LinearSystem.with_matrices`) that check is skipped. The measured variance is in
    ``meta["mbc_time_variance"]`` (NaN if not checked). ``check=False`` only builds the transform
    (:func:`transform_unsuitable`), for any blades.
    """
    if check and (reason := unsuitable(system)):
        raise NotApplicable(reason)
    Mz, Dz, Kz = _matrices(system)
    variance = float("nan")
    if check and system.at_azimuth is not None:
        psi1 = system.blade_azimuths_rad[0]
        variance = time_variance(system, system.at_azimuth(psi1 + 0.7 * 2.0 * np.pi / system.n_blades))
        if variance > TIME_VARIANCE_TOL:
            raise NotApplicable(f"the multiblade system is not time-invariant (relative change {variance:.1e}); "
                                "the blades are not identical (or at_azimuth does not rebuild this system): "
                                "use floquet")
    labels, harm = _labels(system)
    meta = {**system.meta, "analysis": "mbc", "mbc_harmonic": harm, "mbc_time_variance": variance}
    dofs = dataclasses.replace(system.dofs, labels=labels, blade_index=np.full(system.n_dof, -1))
    return system.with_matrices(Mz, Dz, Kz, dofs=dofs, meta=meta, at_azimuth=None)


def _harmonic_groups(z_system: LinearSystem) -> tuple[np.ndarray, list[tuple[int, np.ndarray, np.ndarray]]]:
    """DOFs of harmonic 0, and per harmonic m >= 1 the paired (cos, sin) DOF positions."""
    harm = np.asarray(z_system.meta["mbc_harmonic"])
    labels = z_system.dof_labels
    index = {lab: i for i, lab in enumerate(labels)}
    pairs: dict[int, tuple[list[int], list[int]]] = {}
    for i in np.flatnonzero(harm > 0):
        head, rest = labels[i].split(".", 1)
        if head.endswith("c"):
            c, s = pairs.setdefault(int(harm[i]), ([], []))
            c.append(i)
            s.append(index[f"{head[:-1]}s.{rest}"])
    return np.flatnonzero(harm == 0), [(m, np.array(c), np.array(s)) for m, (c, s) in pairs.items()]


def rotating_shift(z_system: LinearSystem, eigenvalues: np.ndarray, shapes: np.ndarray) -> np.ndarray:
    """Eigenvalues moved to the rotating frame: lambda + i s m Omega for each mode's dominant harmonic.

    Cyclic coordinates (z_c, z_s) of harmonic m move the blades as e^{(lambda + i m Omega) t} with
    amplitude (z_c - i z_s)/2 and as e^{(lambda - i m Omega) t} with (z_c + i z_s)/2. Per mode the
    harmonic group with the largest kinetic-energy weight a^H M_z a (the measure the mode labels use)
    decides, and within it the stronger of the two directions; fixed-frame DOFs, collective and
    differential count as harmonic 0 (no shift). Frequencies come back as |Im| >= 0.
    """
    M = z_system.M
    zero, groups = _harmonic_groups(z_system)
    M0 = M[np.ix_(zero, zero)]
    out = np.array(eigenvalues, dtype=complex)
    for col, lam in enumerate(eigenvalues):
        v = shapes[:, col]
        best, shift = float(np.real(v[zero].conj() @ M0 @ v[zero])), 0
        for m, c, s in groups:
            Mcc = M[np.ix_(c, c)]
            energy = {}
            for sign in (1, -1):
                amp = 0.5 * (v[c] - sign * 1j * v[s])
                energy[sign] = 2.0 * float(np.real(amp.conj() @ Mcc @ amp))  # sums to z_c^H M z_c + z_s^H M z_s
            if energy[1] + energy[-1] > best:
                best, shift = energy[1] + energy[-1], m * max(energy, key=energy.get)
        lam_r = lam + 1j * shift * z_system.omega_rad_s
        out[col] = complex(lam_r.real, abs(lam_r.imag))
    return out


def analyse(system: LinearSystem, n_modes: int | None = None, frame: Frame = "fixed") -> Modes:
    """Modes of the multiblade system: fixed-frame frequencies, or shifted into the rotating frame."""
    z = mbc_system(system)
    modes = solve(z, n_modes)
    if frame == "fixed":
        return modes
    lam = rotating_shift(z, modes.eigenvalues, modes.shapes)
    order = np.lexsort((np.abs(lam), np.abs(lam.imag)))
    shapes = modes.shapes[:, order]
    energy = family_energy(z, shapes)
    return Modes(lam[order], shapes, energy, label_modes(lam[order], energy))

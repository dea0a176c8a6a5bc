"""Modal reduction of a rotor LinearSystem for Floquet: fixed-frame DOFs kept, blades on their own modes.

Each blade's coordinates (relative to the rotating hub) are replaced by the lowest complex modes of
that blade with the fixed-frame DOFs held: the blade's diagonal blocks (M_bb, D_bb, K_bb) at the
system's instant, the rotating blade on a fixed hub (see :func:`blade_modes`). The same basis serves every blade and
every azimuth (blade blocks of identical blades do not depend on the azimuth in mixed coordinates),
so the reduced system is again a periodic rotor system with ``at_azimuth``, and MBC and Floquet both
apply to it. Fixed-interface modes only (no static correction), so converge it in the mode count.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from h9.analysis.errors import NotApplicable
from h9.canonical import NULL_DELTA
from h9.linear import FAMILIES, Dofs, LinearSystem
from h9.modes import solve


def blade_modes(system: LinearSystem, n_modes: int) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Basis of blade 1's lowest ``n_modes`` hub-fixed complex modes: DOF positions, columns, families.

    The columns span the real and imaginary displacement parts of the modes of (M_bb, D_bb, K_bb),
    M-orthonormalised, so gyroscopic (Coriolis) coupling inside the blade is represented exactly.
    """
    bi = np.asarray(system.blade_index)
    idx = np.flatnonzero(bi == 0)
    idx = idx[np.argsort(np.asarray(system.blade_dof)[idx])]
    M, D, K = (a[np.ix_(idx, idx)] for a in (system.M, system.D, system.K))
    blade = LinearSystem(M=M, D=D, K=K, dofs=Dofs.blade(tuple(str(i) for i in idx),
                                                         tuple(np.asarray(system.dof_family)[idx]),
                                                         np.full(len(idx), np.nan)))
    shapes = solve(blade, min(n_modes, len(idx)), method="dense").shapes
    raw = np.hstack([shapes.real, shapes.imag])
    L = np.linalg.cholesky(0.5 * (M + M.T))
    u, sv, _ = np.linalg.svd(L.T @ raw, full_matrices=False)
    phi = sla.solve_triangular(L.T, u[:, sv > 1e-8 * sv[0]], lower=False)
    fam = np.asarray(blade.dof_family)
    families = []
    for j in range(phi.shape[1]):
        energy = [float(phi[fam == f, j] @ M[np.ix_(fam == f, fam == f)] @ phi[fam == f, j]) for f in FAMILIES]
        families.append(FAMILIES[int(np.argmax(energy))])
    return idx, phi, tuple(families)


def projected(B: np.ndarray, A: np.ndarray) -> np.ndarray:
    """B^T A B with the entries that are round-off of the product set to 0: at most NULL_DELTA times
    (|B|^T |A| |B|)_ij (the hinge modes of a blade at rest give K entries of 1e-10 that are only that,
    and the zero-mode test of the reduced system, :func:`h9.canonical.null_columns`, cannot see it)."""
    out = B.T @ A @ B
    absB = np.abs(B)
    out[np.abs(out) <= NULL_DELTA * (absB.T @ np.abs(A) @ absB)] = 0.0
    return out


def reduce(system: LinearSystem, n_blade_modes: int) -> LinearSystem:
    """The system on its fixed-frame DOFs plus the basis of ``n_blade_modes`` complex modes per blade
    (up to twice as many real coordinates, labels ``b{k}.m{j}``). ``meta["reduction_basis"]`` maps
    reduced coordinates back to the full ones (x = B y), for shapes comparable across speeds."""
    bi = np.asarray(system.blade_index)
    bd = np.asarray(system.blade_dof)
    n_blade_dofs = int(np.sum(bi == 0))
    if system.n_blades == 0:
        raise NotApplicable("blade_modes (--blade-modes) needs a model with blades")
    if not 1 <= n_blade_modes <= n_blade_dofs:
        raise NotApplicable(f"blade_modes (--blade-modes) must be 1 ... {n_blade_dofs} (a blade's DOFs), "
                            f"got {n_blade_modes}")
    ref, phi, fam = blade_modes(system, n_blade_modes)
    order_dof = bd[ref]
    fixed = np.flatnonzero(bi < 0)
    n_b, r = system.n_blades, phi.shape[1]
    basis = np.zeros((system.n_dof, len(fixed) + n_b * r))
    basis[fixed, np.arange(len(fixed))] = 1.0
    for k in range(n_b):
        rows = np.array([np.flatnonzero((bi == k) & (bd == j))[0] for j in order_dof])
        cols = len(fixed) + k * r + np.arange(r)
        basis[np.ix_(rows, cols)] = phi
    dofs = (Dofs.fixed([system.dof_labels[i] for i in fixed], [system.dof_family[i] for i in fixed])
            + Dofs.blade([f"m{j + 1}" for j in range(r)], fam, np.full(r, np.nan)).on_blades(n_b))

    def project(s: LinearSystem) -> LinearSystem:
        B = basis
        return LinearSystem(
            M=projected(B, s.M), D=projected(B, s.D), K=projected(B, s.K), dofs=dofs, omega_rad_s=s.omega_rad_s,
            blade_azimuths_rad=s.blade_azimuths_rad,
            meta={**s.meta, "reduced_blade_modes": r, "full_n_dof": s.n_dof, "reduction_basis": B},
            at_azimuth=None if s.at_azimuth is None else (lambda psi: project(s.at_azimuth(psi))),
        )

    return project(system)

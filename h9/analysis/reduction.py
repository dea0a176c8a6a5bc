"""Modal reduction of a rotor LinearSystem for Floquet: fixed-frame DOFs kept, blades on their own modes.

Each blade's coordinates (relative to the rotating hub) are replaced by the lowest complex modes of
that blade with the fixed-frame DOFs held: the blade's diagonal blocks (M_bb, D_bb, K_bb) at the
system's instant, the rotating blade on a fixed hub (see :func:`blade_modes`). In mixed coordinates a
blade's own blocks do not depend on the azimuth, so each basis serves every azimuth, and the reduced
system is again a periodic rotor system with ``at_azimuth``: Floquet applies, and MBC where the blades
are identical.

* Identical blades (``meta["identical_blades"]`` not False): blade 1's basis serves every blade.
* Dissimilar blades: every distinct blade (blocks equal to BLOCK_RTOL count as one) gets its own basis,
  computed once. All bases have the width of the widest (a narrower one is extended by the blade's next
  modes), and each is rotated to match blade 1's as closely as possible (orthogonal Procrustes in blade
  1's mass metric; the span is unchanged), so that reduced coordinate j is nearly the same shape on every
  blade, as the fixed-frame frequency resolution of Floquet (multiblade coordinates) assumes.

Fixed-interface modes only (no static correction), so converge it in the mode count.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from h9.analysis.errors import NotApplicable
from h9.canonical import NULL_DELTA, degenerate_runs
from h9.linear import FAMILIES, Dofs, LinearSystem
from h9.modes import solve

BLOCK_RTOL = 1e-9
"""Blade blocks (M_bb, D_bb, K_bb) whose entries differ by at most this times their largest entry are the
same blade (identical blades differ by round-off, 1e-13 under the test switch; a blade with another damper,
mass or stiffness by far more)."""

RANK_RTOL = 1e-8
"""Basis columns below this (relative to the strongest) are linearly dependent and dropped."""

STIFF_RATIO = 100.0
"""A hub-fixed mode whose displacement shape has a Rayleigh frequency sqrt(x^H K x / x^H M x) above this
times the |lambda| of the n-th slowest mode is a relaxation mode (a stiff part relaxing through a damper,
lambda ~ -k/c, shape of next to no mass: a lag damper of 20 000 N m s/rad on the H9 blade has one at
-186 rad/s whose shape oscillates at 1.2e7 rad/s) and is not taken into the basis: projected on second-order
coordinates it becomes a spurious oscillator at its Rayleigh frequency (1.2e7 rad/s: millions of Floquet
steps). Undamped and lightly damped blades have none (Rayleigh frequency = |lambda|)."""


def _blade_dofs(system: LinearSystem, blade: int) -> np.ndarray:
    """Positions of blade ``blade``'s DOFs (0-based), in blade_dof order."""
    bi = np.asarray(system.blade_index)
    idx = np.flatnonzero(bi == blade)
    return idx[np.argsort(np.asarray(system.blade_dof)[idx])]


def _blocks(system: LinearSystem, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return tuple(a[np.ix_(idx, idx)] for a in (system.M, system.D, system.K))


def _blade_shapes(system: LinearSystem, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every hub-fixed mode of the blade on DOFs ``idx``: displacement shapes in frequency order
    (:func:`h9.modes.solve`) and the order slowest first (|lambda|; stable). The slowest, not the lowest
    frequencies: a damped blade has real eigenvalues (frequency 0), and those of its stiff local modes (a
    lag damper on the hinge DOF, whose own inertia is tiny) lie near -1e6 rad/s."""
    M, D, K = _blocks(system, idx)
    blade = LinearSystem(M=M, D=D, K=K, dofs=Dofs.blade(tuple(str(i) for i in idx),
                                                         tuple(np.asarray(system.dof_family)[idx]),
                                                         np.full(len(idx), np.nan)))
    modes = solve(blade, method="dense")
    return modes.shapes, modes.eigenvalues


def _slowest(lam: np.ndarray, n_modes: int) -> np.ndarray:
    """Indices of the ``n_modes`` eigenvalues of smallest |lambda|, with any of the same |lambda| after them
    (one eigenvalue, :func:`h9.canonical.degenerate_runs`), in their order in ``lam``. For undamped
    (gyroscopic) blades, whose eigenvalues are imaginary, the lowest ``n_modes`` frequencies."""
    order = np.argsort(np.abs(lam), kind="stable")
    size = np.abs(lam[order]).astype(complex)
    cut = next(j for _, j in degenerate_runs(size) if j >= min(n_modes, len(lam)))
    return np.sort(order[:cut])


def _without_relaxation(shapes: np.ndarray, lam: np.ndarray, M: np.ndarray, K: np.ndarray, n_modes: int
                        ) -> tuple[np.ndarray, np.ndarray]:
    """The modes without the relaxation modes (:data:`STIFF_RATIO`)."""
    scale = np.sort(np.abs(lam))[min(n_modes, len(lam)) - 1]
    mass = np.einsum("ij,ij->j", shapes.conj(), M @ shapes).real
    stiffness = np.abs(np.einsum("ij,ij->j", shapes.conj(), K @ shapes))
    keep = stiffness <= (STIFF_RATIO * scale) ** 2 * mass
    return shapes[:, keep], lam[keep]


def blade_modes(system: LinearSystem, n_modes: int, blade: int = 0, width: int | None = None
                ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Basis of blade ``blade``'s (0-based) ``n_modes`` slowest hub-fixed complex modes (:func:`_slowest`):
    DOF positions, columns, families.

    The columns span the real and imaginary displacement parts of the modes of (M_bb, D_bb, K_bb),
    M-orthonormalised, so gyroscopic (Coriolis) coupling inside the blade is represented exactly.
    ``width``: at least that many columns (at most the blade's DOF count), the extra ones from the blade's
    next modes (:func:`_extended`).
    """
    idx = _blade_dofs(system, blade)
    M, _, K = _blocks(system, idx)
    every, lam = _blade_shapes(system, idx)
    every, lam = _without_relaxation(every, lam, M, K, n_modes)
    shapes = every[:, _slowest(lam, n_modes)]
    raw = np.hstack([shapes.real, shapes.imag])
    L = np.linalg.cholesky(0.5 * (M + M.T))
    u, sv, _ = np.linalg.svd(L.T @ raw, full_matrices=False)
    phi = sla.solve_triangular(L.T, u[:, sv > RANK_RTOL * sv[0]], lower=False)
    if width is not None and phi.shape[1] < min(width, len(idx)):
        phi = _extended(phi, every[:, _slowest(lam, len(lam))], L, min(width, len(idx)))
    fam = np.asarray(system.dof_family)[idx]
    families = []
    for j in range(phi.shape[1]):
        energy = [float(phi[fam == f, j] @ M[np.ix_(fam == f, fam == f)] @ phi[fam == f, j]) for f in FAMILIES]
        families.append(FAMILIES[int(np.argmax(energy))])
    return idx, phi, tuple(families)


def _extended(phi: np.ndarray, shapes: np.ndarray, L: np.ndarray, width: int) -> np.ndarray:
    """``phi`` (M-orthonormal, M = L L^T) extended to ``width`` columns: the real, then the imaginary part
    of each of ``shapes`` in turn (all the blade's modes, slowest first), M-orthogonalised against the
    columns so far and kept where that leaves more than RANK_RTOL of it (modes already spanned leave nothing)."""
    y = L.T @ phi  # Euclidean-orthonormal columns
    for j in range(shapes.shape[1]):
        for part in (shapes[:, j].real, shapes[:, j].imag):
            if y.shape[1] >= width:
                return sla.solve_triangular(L.T, y, lower=False)
            v = L.T @ part
            size = np.linalg.norm(v)
            for _ in range(2):  # Gram-Schmidt, repeated once for orthogonality to round-off
                v = v - y @ (y.T @ v)
            if np.linalg.norm(v) > RANK_RTOL * size:
                y = np.column_stack([y, v / np.linalg.norm(v)])
    return sla.solve_triangular(L.T, y, lower=False)


def _aligned(phi: np.ndarray, ref: np.ndarray, M_ref: np.ndarray) -> np.ndarray:
    """``phi`` times the orthogonal Q that brings it closest to ``ref`` in the M_ref metric (Procrustes:
    Q = U V^T of phi^T M_ref ref = U S V^T); same span, still orthonormal in its own mass metric."""
    u, _, vt = np.linalg.svd(phi.T @ M_ref @ ref)
    return phi @ (u @ vt)


def _same_blocks(a: tuple[np.ndarray, ...], b: tuple[np.ndarray, ...]) -> bool:
    """Blade blocks equal to BLOCK_RTOL."""
    return all(float(np.max(np.abs(x - y), initial=0.0)) <= BLOCK_RTOL * float(np.max(np.abs(x), initial=0.0))
               for x, y in zip(a, b))


def blade_bases(system: LinearSystem, n_modes: int) -> tuple[list[np.ndarray], list[np.ndarray], tuple[str, ...]]:
    """Per blade its DOF positions (blade_dof order) and basis columns, and the columns' families (blade
    1's): one basis for identical blades, one per distinct blade otherwise (module docstring)."""
    n_b = system.n_blades
    rows = [_blade_dofs(system, k) for k in range(n_b)]
    if system.meta.get("identical_blades") is not False:
        _, phi, fam = blade_modes(system, n_modes)
        return rows, [phi] * n_b, fam
    blocks = [_blocks(system, r) for r in rows]
    first = [next(g for g in range(k + 1) if _same_blocks(blocks[g], blocks[k])) for k in range(n_b)]
    bases = {g: blade_modes(system, n_modes, g) for g in sorted(set(first))}
    width = max(phi.shape[1] for _, phi, _ in bases.values())
    bases = {g: b if b[1].shape[1] == width else blade_modes(system, n_modes, g, width) for g, b in bases.items()}
    ref = bases[0][1]
    phis = {g: phi if g == 0 else _aligned(phi, ref, blocks[0][0]) for g, (_, phi, _) in bases.items()}
    return rows, [phis[g] for g in first], bases[0][2]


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
    (up to twice as many real coordinates, labels ``b{k}.m{j}``; see the module docstring for dissimilar
    blades). ``meta["reduction_basis"]`` maps reduced coordinates back to the full ones (x = B y), for
    shapes comparable across speeds."""
    bi = np.asarray(system.blade_index)
    n_blade_dofs = int(np.sum(bi == 0))
    if system.n_blades == 0:
        raise NotApplicable("blade_modes (--blade-modes) needs a model with blades")
    if not 1 <= n_blade_modes <= n_blade_dofs:
        raise NotApplicable(f"blade_modes (--blade-modes) must be 1 ... {n_blade_dofs} (a blade's DOFs), "
                            f"got {n_blade_modes}")
    rows, phis, fam = blade_bases(system, n_blade_modes)
    fixed = np.flatnonzero(bi < 0)
    n_b, r = system.n_blades, phis[0].shape[1]
    basis = np.zeros((system.n_dof, len(fixed) + n_b * r))
    basis[fixed, np.arange(len(fixed))] = 1.0
    for k in range(n_b):
        cols = len(fixed) + k * r + np.arange(r)
        basis[np.ix_(rows[k], cols)] = phis[k]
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

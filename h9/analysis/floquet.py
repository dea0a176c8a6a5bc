"""Floquet analysis of a periodic rotor system: monodromy matrix over one rotor revolution.

x' = A(t) x, x = [q, q'], A periodic with T = 2 pi / Omega (blade 1 at psi0 + Omega t). The monodromy
matrix Phi(T) is integrated with the sixth-order Magnus method (three Gauss points per step, exact
exponentials). Its eigenvalues mu give the characteristic exponents lambda = ln(mu) / T, whose
imaginary part is only defined modulo Omega. The frequency is resolved from the harmonic content of
the eigen-solution x(t) = e^{lambda t} p(t) (p T-periodic): the harmonic h of p that carries the most
kinetic energy decides, lambda + i h Omega (equally strong ones: HARMONIC_TIE). The coordinates in which
that is judged set the frame:

* ``fixed``: multiblade coordinates z = T(psi)^-1 q (any N >= 3 equally spaced blades, identical or
  not), so modes come out at fixed-frame frequencies, as MBC gives them. Dissimilar blades: modes that
  no harmonic dominates, such as one blade's own, have no fixed-frame frequency of their own; they get
  one by the rule of HARMONIC_TIE. Where such modes are nearly degenerate (blade modes a damper hardly
  touches: multipliers 2e-7 apart on the H9 with one lag damper out) their eigenvectors, and with them
  the harmonic, can follow round-off (one of 69 modes under a 1e-13 perturbation); the rotating frame
  has no such choice (the same H9: every mode within 2e-8);
* ``rotating``: the model's own mixed coordinates (blade DOFs relative to the rotating hub, fixed-frame
  DOFs inertial), as the frozen analysis reports them. Rotors with N < 3 or unequally spaced blades
  always use these.

Modes that decay by more than 1 / MULTIPLIER_FLOOR per revolution (Re lambda < ln(MULTIPLIER_FLOOR) / T:
-138 1/s on the H9 at 6 Hz, strongly damped lag-hinge motion) have multipliers at the round-off of Phi(T),
so their exponents are noise (near ln(eps) / T, at any frequency): they are left out, and :func:`analyse`
says so (AnalysisWarning).

Cost: one step costs three evaluations of A and an exponential of the 2n x 2n state matrix, and the
step rule h max|eig A| <= 0.5 sets the number of steps per revolution: some hundred to a few thousand
for a reduced H9, hundreds of thousands when stiff modes stay in (axial blade modes near 1e6 rad/s).
:func:`analyse` estimates the run time from both (:func:`step_seconds`, :func:`cost`) and refuses
anything above ``budget_s`` (default BUDGET_S) before integrating; reduce large systems first with
:func:`h9.analysis.reduction.reduce` (results/stability/floquet_cost.md has measured H9 costs).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg as sla
from threadpoolctl import threadpool_limits

from h9.analysis import mbc
from h9.analysis.errors import AnalysisWarning, NotApplicable
from h9.analysis.periodic import PeriodicSystem
from h9.linear import LinearSystem
from h9.modes import Modes, from_eigenpairs

Frame = Literal["fixed", "rotating"]

BUDGET_S = 120.0
"""Default largest estimated monodromy run time (s) :func:`analyse` accepts: two minutes on one core."""

N_SAMPLES = 32
"""Default number of samples of Phi(t) per revolution (the step count is a multiple of it)."""

_STEP_S_N2, _STEP_S_N3 = 2e-7, 6e-10
"""s per Magnus step = a N^2 + c N^3 (N states): fitted to the best of 3 single-BLAS-thread runs at the
rule's step on a 2-core Xeon, within 30 % from N = 104 to 1964 (0.0038, 0.013, 0.027, 0.053, 0.13,
0.25, 5.4 s at N = 104, 204, 294, 384, 554, 704, 1964); a N^2 is the coefficient series and overhead."""

MULTIPLIER_FLOOR = 1e-10
"""Multipliers below this times the largest are round-off of the monodromy matrix, not modes (module
docstring): its eigenvalues carry errors near 1e-16 of its norm, so this floor leaves the kept ones
accurate to about 1e-6 relative."""

HARMONIC_TIE = 1e-3
"""Harmonics whose kinetic-energy shares of a mode lie within this of the largest are equally strong; of
those, the one nearest the eigenvector's own velocity/displacement estimate decides, and where that ties too
(to HARMONIC_TIE), the lowest frequency (:func:`exponents`). Dissimilar blades have such modes, which
round-off would otherwise order: one blade's own has equal shares in every multiblade harmonic (the estimate,
their energy-weighted mean, picks harmonic 0: its rotating frequency); a standing pattern over the blades has
equal shares at +h and -h (the lower of omega +- h Omega; a conjugate pair stays one)."""

LEFT_OUT = (f"Floquet leaves out the modes that decay by more than a factor {1 / MULTIPLIER_FLOOR:.0e} per "
            "revolution: their multipliers are round-off of the monodromy matrix (all such modes are stable)")
"""The AnalysisWarning of :func:`analyse` when modes are left out (one line, the same at every speed)."""

_GAUSS = (0.5 - math.sqrt(15.0) / 10.0, 0.5, 0.5 + math.sqrt(15.0) / 10.0)


@dataclass(frozen=True)
class Monodromy:
    """Phi(T) and the displacement rows of Phi(t_j) at ``n_samples`` equal steps t_j = j T / n_samples."""

    matrix: np.ndarray
    samples: np.ndarray
    """shape (n_samples, n_dof, 2 n_dof)"""
    period_s: float


def _comm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a @ b - b @ a


def magnus6_step(A1: np.ndarray, A2: np.ndarray, A3: np.ndarray, h: float) -> np.ndarray:
    """exp(Omega) of one sixth-order Magnus step from A at the three Gauss points (Blanes et al. 2009)."""
    a1 = h * A2
    a2 = math.sqrt(15.0) * h / 3.0 * (A3 - A1)
    a3 = 10.0 * h / 3.0 * (A3 - 2.0 * A2 + A1)
    c1 = _comm(a1, a2)
    c2 = -_comm(a1, 2.0 * a3 + c1) / 60.0
    omega = a1 + a3 / 12.0 + _comm(-20.0 * a1 - a3 + c1, a2 + c2) / 240.0
    return sla.expm(omega)


def _period_s(system: LinearSystem) -> float:
    """One revolution (s); NotApplicable at rest."""
    if not system.omega_rad_s > 0:
        raise NotApplicable("Floquet analysis needs a turning rotor (speed > 0); at rest the system is "
                            "time-invariant: use frozen")
    return 2.0 * math.pi / system.omega_rad_s


def spectral_radius(A: np.ndarray) -> float:
    """max |eig A| (rad/s for a state matrix)."""
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def steps_per_revolution(rho: float, period_s: float, n_samples: int = N_SAMPLES) -> int:
    """The step rule: the smallest multiple of n_samples (at least 2 n_samples) with h * rho <= 0.5."""
    return max(2, math.ceil(rho * period_s / 0.5 / n_samples)) * n_samples


def step_seconds(n_states: int) -> float:
    """Estimated time (s) of one Magnus step on ``n_states`` first-order states, one core."""
    return _STEP_S_N2 * n_states**2 + _STEP_S_N3 * n_states**3


def monodromy(periodic: PeriodicSystem, n_steps: int | None = None, n_samples: int = N_SAMPLES) -> Monodromy:
    """Integrate Phi' = A(t) Phi, Phi(0) = I over one revolution (``n_steps`` Magnus steps).

    By default n_steps is :func:`steps_per_revolution` of max|eig A(psi0)|. No cost check: see :func:`analyse`.
    """
    base = periodic.base
    w = base.omega_rad_s
    T = _period_s(base)
    psi0 = periodic.psi0
    if n_steps is None:
        n_steps = steps_per_revolution(spectral_radius(periodic.state_matrix(psi0)), T, n_samples)
    if n_steps % n_samples:
        raise ValueError(f"n_steps ({n_steps}) must be a multiple of n_samples ({n_samples})")
    n = base.n_dof
    h = T / n_steps
    phi = np.eye(2 * n)
    samples = np.empty((n_samples, n, 2 * n))
    every = n_steps // n_samples
    # many small dense products: BLAS threads cost more than they give (10x slower measured on 2 busy cores)
    with threadpool_limits(limits=1, user_api="blas"):
        for step in range(n_steps):
            if step % every == 0:
                samples[step // every] = phi[:n]
            A1, A2, A3 = (periodic.state_matrix(psi0 + w * h * (step + c)) for c in _GAUSS)
            phi = magnus6_step(A1, A2, A3, h) @ phi
    return Monodromy(phi, samples, T)


def _coordinates(system: LinearSystem, frame: Frame, psi: np.ndarray) -> list[np.ndarray] | None:
    """Per sample time, the inverse multiblade transform (fixed frame), or None (mixed coordinates)."""
    if frame == "rotating" or mbc.transform_unsuitable(system):
        return None
    out = []
    for p in psi:
        shifted = system.with_matrices(system.M, system.D, system.K,
                                       blade_azimuths_rad=tuple(a + p for a in system.blade_azimuths_rad))
        out.append(np.linalg.inv(mbc.transform(shifted).toarray()))
    return out


def _clusters(mu: np.ndarray, tol: float = 1e-7) -> list[np.ndarray]:
    """Index groups of (numerically) equal multipliers, |mu_i - mu_j| <= tol |mu_i| (1e-9 split the
    five-blade groups of the reduced H9 under a 1e-13 perturbation of M, D, K)."""
    left = list(np.argsort(mu.real))
    out = []
    while left:
        i = left.pop(0)
        group = [i] + [j for j in left if abs(mu[j] - mu[i]) <= tol * abs(mu[i])]
        left = [j for j in left if j not in group]
        out.append(np.array(group))
    return out


def exponents(system: LinearSystem, mono: Monodromy, frame: Frame = "fixed") -> tuple[np.ndarray, np.ndarray]:
    """Resolved characteristic exponents (rad/s) and displacement eigenvectors at t = 0: all 2n but those
    whose multipliers lie below MULTIPLIER_FLOOR times the largest (module docstring).

    Equal multipliers (say the collective and the reactionless modes of a rotor, whose exponents
    differ by multiples of i Omega) share an eigenspace in which ``eig`` returns arbitrary mixtures;
    there the basis is rotated to diagonalise the harmonic number sum_h h P_h^H M P_h against the
    energy, which separates the harmonics again before each vector's dominant one is taken.
    """
    mu, V = np.linalg.eig(mono.matrix)
    kept = np.abs(mu) >= MULTIPLIER_FLOOR * np.max(np.abs(mu))
    mu, V = mu[kept], V[:, kept]
    T = mono.period_s
    w = system.omega_rad_s
    lam = np.log(mu.astype(complex)) / T
    n_s = mono.samples.shape[0]
    t = T * np.arange(n_s) / n_s
    harm = np.fft.fftfreq(n_s, d=1.0 / n_s)  # only to separate clusters
    Tinv = _coordinates(system, frame, w * t)
    M = np.asarray(mbc.mbc_system(system, check=False).M) if Tinv is not None else system.M
    groups = _clusters(mu)
    for idx in groups:
        lam[idx] = np.mean(lam[idx])
    q = np.einsum("jnk,km->jnm", mono.samples, V)  # (n_s, n_dof, 2n): q_j = Phi(t_j) v
    if Tinv is not None:
        q = np.array([Ti @ qj for Ti, qj in zip(Tinv, q)])
    P = np.fft.fft(q * np.exp(-np.outer(t, lam))[:, None, :], axis=0) / n_s  # P[h]: e^{(lambda+ihOmega)t}
    for idx in (c for c in groups if len(c) > 1):
        Pc = P[:, :, idx]
        E = np.einsum("hik,ij,hjl->hkl", Pc.conj(), M, Pc)
        G, W = E.sum(axis=0), np.einsum("h,hkl->kl", harm, E)
        _, C = sla.eigh(0.5 * (W + W.conj().T), 0.5 * (G + G.conj().T))
        P[:, :, idx] = Pc @ C
        V[:, idx] = V[:, idx] @ C
    energy = np.real(np.einsum("hik,ij,hjk->hk", P.conj(), M, P))
    # the samples fix the dominant harmonic only modulo n_s; the eigenvector's own velocity/displacement
    # ratio at t = 0 (exact for a time-invariant system) picks the alias nearest to it
    q0, qd0 = V[: system.n_dof], V[system.n_dof :]
    if Tinv is not None:  # z = T^-1 q, z' = T^-1 (q' - Omega T' z)
        q0 = Tinv[0] @ q0
        qd0 = Tinv[0] @ (qd0 - w * (mbc.transform(system, 1) @ q0))
    ratio = np.einsum("ik,ij,jk->k", q0.conj(), M, qd0) / np.einsum("ik,ij,jk->k", q0.conj(), M, q0)
    k_est = (ratio.imag - lam.imag) / w
    aliases = harm[:, None] + n_s * np.round((k_est[None, :] - harm[:, None]) / n_s)  # nearest k_est, per class
    share = energy / np.where(energy.sum(axis=0) > 0, energy.sum(axis=0), 1.0)
    distance = np.where(share >= share.max(axis=0) - HARMONIC_TIE, np.abs(aliases - k_est), np.inf)
    frequency = np.where(distance <= distance.min(axis=0) + HARMONIC_TIE, np.abs(lam.imag + w * aliases), np.inf)
    harmonic = aliases[np.argmin(frequency, axis=0), np.arange(len(lam))]
    resolved = lam + 1j * w * harmonic
    # a lone real multiplier has a real eigenvector, whose harmonics +-h tie: its frequency's sign is
    # arbitrary, take it >= 0. Equal ones were rotated above into vectors of definite harmonic, e.g. the
    # reactionless pair of an overdamped lag motion (z_c +- i z_s at +-2 Omega): one conjugate pair, one mode
    lone = np.zeros(len(mu), dtype=bool)
    lone[[c[0] for c in groups if len(c) == 1]] = True
    real_lone = lone & (np.abs(mu.imag) <= 1e-12 * np.abs(mu))
    resolved[real_lone] = resolved[real_lone].real + 1j * np.abs(resolved[real_lone].imag)
    return resolved, V[: system.n_dof]


def _duration(seconds: float) -> str:
    for unit, size in (("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.1f} {unit}"
    return f"{seconds:.2g} s"


def cost(system: LinearSystem, n_steps: int | None = None, limit_s: float = math.inf) -> tuple[int, float, float]:
    """(steps, estimated seconds, spectral radius in rad/s) of the monodromy integration of ``system``.

    Steps as :func:`monodromy` takes them (``n_steps``, or the step rule at the system's own azimuth). When
    even the fewest steps the rule allows (2 N_SAMPLES) exceed ``limit_s``, that lower bound is returned with
    rho = NaN, without the eigenvalues (seconds on the full H9).
    """
    per_step = step_seconds(2 * system.n_dof)
    if n_steps is not None:
        return n_steps, n_steps * per_step, math.nan
    if 2 * N_SAMPLES * per_step > limit_s:
        return 2 * N_SAMPLES, 2 * N_SAMPLES * per_step, math.nan
    rho = spectral_radius(system.state_matrix())
    steps = steps_per_revolution(rho, _period_s(system))
    return steps, steps * per_step, rho


def _check_cost(system: LinearSystem, n_steps: int | None, budget_s: float) -> None:
    """NotApplicable if the integration is estimated to take longer than ``budget_s``."""
    _period_s(system)
    steps, seconds, rho = cost(system, n_steps, budget_s)
    if seconds <= budget_s:
        return
    n = 2 * system.n_dof
    if n_steps is not None:
        why = f"{steps} Magnus steps (n_steps)"
    elif math.isnan(rho):
        why = f"at least {steps} Magnus steps (the fewest it takes)"
    else:
        why = (f"{steps:,} Magnus steps per revolution (step rule h |lambda| <= 0.5; stiffest mode "
               f"|lambda| = {rho:.3g} rad/s)")
    msg = (f"Floquet on {n} states is impractical here: {why}, est. {_duration(seconds)} at "
           f"{step_seconds(n):.2g} s per step (budget {_duration(budget_s)}, floquet.analyse budget_s); ")
    if system.n_blades and np.all(system.blade_index >= 0):
        msg += ("this system has only blade DOFs (blades on a fixed hub), so it is time-invariant in the "
                "rotating frame and the frozen analysis is exact: use frozen")
        if system.n_blades >= 3:
            msg += " (or mbc for fixed-frame frequencies)"
    else:
        msg += ("use mbc, or " if mbc.unsuitable(system) is None else "")
        msg += ("reduce the blades to a few modes first (h9.analysis.reduction.reduce, or --blade-modes R on "
                "the command line)")
    raise NotApplicable(msg)


def analyse(system: LinearSystem, n_modes: int | None = None, frame: Frame = "fixed",
            n_steps: int | None = None, budget_s: float = BUDGET_S) -> Modes:
    """Floquet modes of ``system`` (needs ``at_azimuth``), frequencies resolved in ``frame``.

    Shapes are the displacement part of the Floquet eigenvector at t = 0 in the model's coordinates.
    Modes whose multipliers are round-off are left out, with an AnalysisWarning (:data:`LEFT_OUT`).
    ``budget_s``: largest estimated integration time (s, :func:`cost`) accepted, else NotApplicable
    before integrating; ``math.inf`` accepts anything.
    """
    _check_cost(system, n_steps, budget_s)
    periodic = PeriodicSystem.from_system(system)
    mono = monodromy(periodic, n_steps)
    lam, vec = exponents(system, mono, frame)
    if len(lam) < 2 * system.n_dof:
        warnings.warn(LEFT_OUT, AnalysisWarning, stacklevel=2)
    return from_eigenpairs(system, lam, vec, n_modes)

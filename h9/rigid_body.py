"""Rigid-body math shared by both model sides: cross-product matrix, 6 x 6 mass matrix, principal axes, angles."""

from __future__ import annotations

import numpy as np


def skew(v: np.ndarray) -> np.ndarray:
    """[v]x, the matrix with [v]x a = v x a."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rigid_body_mass(mass: float, cg: np.ndarray, inertia_cg: np.ndarray) -> np.ndarray:
    """6 x 6 mass matrix for DOFs (translation d of the origin, small rotation theta) of a rigid body.

    The CG moves by d + theta x cg = d - [cg]x theta; ``inertia_cg`` (kg m^2) is about the CG.
    """
    c = skew(cg)
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * c
    M[3:, :3] = mass * c
    M[3:, 3:] = inertia_cg - mass * c @ c
    return M


def principal_axes(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (ascending, kg m^2) and axes (columns, right-handed, each nearest its basic axis sense)."""
    vals, vecs = np.linalg.eigh(0.5 * (inertia + inertia.T))
    for j in range(3):
        if vecs[j, j] < 0:
            vecs[:, j] = -vecs[:, j]
    if np.linalg.det(vecs) < 0:
        vecs[:, 2] = -vecs[:, 2]
    return vals, vecs


def kardan_angles_deg(R: np.ndarray) -> tuple[float, float, float]:
    """Angles (alpha, beta, gamma) of R = R_z(gamma) R_y(beta) R_x(alpha) (extrinsic x-y-z), degrees."""
    beta = np.arcsin(-R[2, 0])
    alpha = np.arctan2(R[2, 1], R[2, 2])
    gamma = np.arctan2(R[1, 0], R[0, 0])
    return tuple(float(np.degrees(a)) for a in (alpha, beta, gamma))


def euler_zxz_deg(R: np.ndarray) -> tuple[float, float, float]:
    """Angles (psi, theta, phi) of R = R_z(psi) R_x(theta) R_z(phi), degrees."""
    theta = np.arccos(np.clip(R[2, 2], -1.0, 1.0))
    psi = np.arctan2(R[0, 2], -R[1, 2])
    phi = np.arctan2(R[2, 0], R[2, 1])
    return tuple(float(np.degrees(a)) for a in (psi, theta, phi))

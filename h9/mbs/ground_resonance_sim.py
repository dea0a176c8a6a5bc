"""Nonlinear time simulation of the Coleman ground-resonance model in Exudyn.

An independent check of the linear periodic model in :mod:`h9.structure.rigid_rotor`: Exudyn
derives the full nonlinear equations itself from an ``ObjectKinematicTree`` (no linearization, no
small angles): two prismatic joints carry the support masses (x then y, or y then x, so each axis
moves its own mass plus the chain behind it), a revolute hub joint is driven at constant speed by a
velocity-level coordinate constraint psi' = Omega, and each blade hangs on a revolute lag joint at
its hinge offset, with its centre of mass S/m outboard and its inertia I about the hinge (blade k from
``cfg.rigid_blades[k]``: mass, first moment, inertia, hinge offset, lag spring and damper). Springs
and dampers are the joints' P and D control terms (no velocity offsets: the lag and support joints
have no reference speed, and the hub has no damper). Integration: generalized-alpha.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from h9.config import ModelConfig


@dataclass(frozen=True)
class Trajectory:
    """Time history in the LinearSystem's DOF order (hub.x, hub.y, b1.lag_hinge, ...)."""

    time_s: np.ndarray
    q: np.ndarray
    """shape (n_times, 2 + n_blades): m and rad"""


def simulate(cfg: ModelConfig, speed_hz: float, q0: np.ndarray, v0: np.ndarray, end_time_s: float,
             step_s: float = 1e-3, spectral_radius: float = 0.9) -> Trajectory:
    """Integrate from q0, v0 (hub x, y in m and m/s; lag angles relative to the hub, rad, rad/s)."""
    blades, hub = cfg.rigid_blades, cfg.hub_support
    if not blades or hub is None:
        raise ValueError("a ground-resonance simulation needs [rigid_blade] and [hub_support]")
    n = cfg.rotor.n_blades
    omega = 2.0 * math.pi * speed_hz
    x_first = hub.mass_x_kg >= hub.mass_y_kg
    axes = [0, 1] if x_first else [1, 0]
    support_mass = [hub.mass_x_kg, hub.mass_y_kg]
    stiffness = [hub.stiffness_x_n_m, hub.stiffness_y_n_m]
    damping = [hub.damping_x_ns_m, hub.damping_y_ns_m]
    inner, outer = axes
    r_cg = [b.first_moment_kg_m / b.mass_kg for b in blades]
    i_cg = [b.inertia_kg_m2 - b.mass_kg * r**2 for b, r in zip(blades, r_cg)]
    psi0 = [math.radians(cfg.rotor.azimuth_deg) + 2.0 * math.pi * k / n for k in range(n)]

    joint_types = [exu.JointType.PrismaticX if inner == 0 else exu.JointType.PrismaticY,
                   exu.JointType.PrismaticY if outer == 1 else exu.JointType.PrismaticX,
                   exu.JointType.RevoluteZ] + [exu.JointType.RevoluteZ] * n
    eye = np.eye(3)
    tiny = 1e-9 * np.eye(3)
    transformations = [eye, eye, eye] + [_rot_z(p) for p in psi0]
    offsets = [[0.0] * 3] * 3 + [[b.hinge_offset_m * math.cos(p), b.hinge_offset_m * math.sin(p), 0.0]
                                 for b, p in zip(blades, psi0)]
    masses = [support_mass[inner] - support_mass[outer], support_mass[outer], 0.0] + [b.mass_kg for b in blades]
    coms = [[0.0] * 3] * 3 + [[r, 0.0, 0.0] for r in r_cg]
    inertias = [tiny, tiny, tiny] + [np.diag([1e-6 * i + 1e-9, i, i]) for i in i_cg]
    p_gain = [stiffness[inner], stiffness[outer], 0.0] + [b.lag_stiffness_nm_rad for b in blades]
    d_gain = [damping[inner], damping[outer], 0.0] + [b.lag_damping_nms_rad for b in blades]

    order = [inner, outer]  # tree coordinate i (i < 2) is the LinearSystem DOF order[i]
    tq0 = np.zeros(3 + n)
    tv0 = np.zeros(3 + n)
    tq0[:2], tv0[:2] = [q0[a] for a in order], [v0[a] for a in order]
    tv0[2] = omega
    tq0[3:], tv0[3:] = q0[2:], v0[2:]

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * (3 + n), initialCoordinates=list(tq0),
                                           initialCoordinates_t=list(tv0), numberOfODE2Coordinates=3 + n))
    mbs.AddObject(eii.ObjectKinematicTree(
        nodeNumber=node, jointTypes=joint_types, linkParents=[-1, 0, 1] + [2] * n,
        jointTransformations=exu.Matrix3DList(transformations), jointOffsets=exu.Vector3DList(offsets),
        linkInertiasCOM=exu.Matrix3DList(inertias), linkCOMs=exu.Vector3DList(coms), linkMasses=masses,
        jointPControlVector=p_gain, jointDControlVector=d_gain,
        jointPositionOffsetVector=[0.0] * (3 + n), jointVelocityOffsetVector=[0.0] * (3 + n),
    ))
    ground = mbs.AddNode(eii.NodePointGround())
    m_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    m_hub = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=2))
    mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[m_ground, m_hub], offset=omega, velocityLevel=True))
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()

    settings = exu.SimulationSettings()
    steps = round(end_time_s / step_s)
    settings.timeIntegration.numberOfSteps = steps
    settings.timeIntegration.endTime = steps * step_s
    settings.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    settings.timeIntegration.newton.relativeTolerance = 1e-12
    settings.timeIntegration.newton.absoluteTolerance = 1e-14
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = step_s
    exu.SolveDynamic(mbs, settings)

    data = mbs.GetSensorStoredData(sensor)
    t, c = data[:, 0], data[:, 1:]
    if np.max(np.abs(c[:, 2] - omega * t)) > 1e-8 * max(1.0, omega * t[-1]):
        raise RuntimeError("the hub did not turn at constant speed")
    q = np.empty((len(t), 2 + n))
    q[:, order[0]], q[:, order[1]] = c[:, 0], c[:, 1]
    q[:, 2:] = c[:, 3:]
    return Trajectory(t, q)


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def growth_rate(time_s: np.ndarray, signal: np.ndarray, harmonic_rad_s: float = 0.0,
                n_harmonics: int = 0) -> tuple[float, float]:
    """Fit signal = e^{sigma t} sum_k (a_k cos (w + k W) t + b_k sin (w + k W) t), k = -n ... n (W =
    ``harmonic_rad_s``, n = ``n_harmonics``; n = 0 is one damped sinusoid); return (sigma 1/s, w rad/s).

    A Floquet solution e^{lambda t} p(t) with p of period 2 pi / W has this form: a dissimilar rotor's
    hub motion carries the harmonics k = +-1, +-2 ... of the rotor speed W, which a single sinusoid
    cannot follow (its sigma is then off by a few percent). w is the component the start value found,
    determined modulo W. Start values come from the signal alone (zero crossings for w, the log of
    the local peaks for sigma); a nonlinear least-squares fit with the a_k, b_k eliminated (variable
    projection) refines them.
    """
    from scipy.optimize import least_squares

    s = np.asarray(signal, dtype=float)
    t = np.asarray(time_s, dtype=float)
    up = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    w0 = 2.0 * math.pi / np.mean(np.diff(t[up]))
    peaks = [i for i in range(1, len(s) - 1) if s[i] > s[i - 1] and s[i] >= s[i + 1] and s[i] > 0]
    sigma0 = np.polyfit(t[peaks], np.log(s[peaks]), 1)[0]
    scale = np.max(np.abs(s))
    shifts = harmonic_rad_s * np.arange(-n_harmonics, n_harmonics + 1)

    def residual(p: np.ndarray) -> np.ndarray:
        phase = np.outer(t, p[1] + shifts)
        basis = np.exp(p[0] * t)[:, None] * np.hstack([np.cos(phase), np.sin(phase)])
        coef, *_ = np.linalg.lstsq(basis, s, rcond=None)
        return (basis @ coef - s) / scale

    fit = least_squares(residual, [sigma0, w0], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return float(fit.x[0]), float(fit.x[1])

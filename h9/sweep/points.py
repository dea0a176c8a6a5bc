"""One sweep point: build the LinearSystem at one rotor speed, analyse it, classify the modes.

A point is described by a picklable :class:`PointTask` so that it can run in another process or on a
dask worker. The rotor-speed shortcut lives here too: where the model's matrices are exactly quadratic
in the rotor speed (M, D, K = X0 + Omega X1 + Omega^2 X2, e.g. K = K0 + Omega^2 K2 and D = Omega G for
blades on a fixed hub), three builds determine them for every speed. The fit is accepted only if it
reproduces an independent fourth build to ``SHORTCUT_RTOL``; otherwise every point is built directly.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.linalg as sla
from threadpoolctl import ThreadpoolController

import h9
from h9 import config
from h9.analysis import analyse
from h9.analysis.errors import AnalysisWarning
from h9.config import ModelConfig
from h9.linear import LinearSystem
from h9.modes import Modes

Builder = Callable[[ModelConfig, float], LinearSystem]
"""A model side: (configuration, rotor speed in Hz) -> LinearSystem. Must be picklable (module level)."""

SHORTCUT_RTOL = 1e-9
"""Largest accepted error of the quadratic fit, relative to the largest matrix entry."""

FIT_FRACTIONS = (0.0, 0.5, 1.0)
"""Fit speeds as fractions of the sweep's top speed; the check speed is CHECK_FRACTION of it."""
CHECK_FRACTION = 0.3137


def default_builder(method: str) -> Builder:
    """The model side for ``method`` (``fem`` or ``mbs``) as a picklable builder."""
    from functools import partial

    from h9.build import linear_system

    return partial(linear_system, method=method)


def builder_name(builder: Builder) -> str:
    """A stable name for a builder (part of the cache key)."""
    func = getattr(builder, "func", builder)
    kw = getattr(builder, "keywords", {}) or {}
    extra = ",".join(f"{k}={v}" for k, v in sorted(kw.items()))
    return f"{func.__module__}.{func.__qualname__}({extra})"


POINT_CODE = ("config.py", "linear.py", "modes.py", "build.py", "analysis", "structure", "mbs",
              "sweep/points.py", "sweep/cache.py")
"""The parts of h9 a point's result depends on (files or packages, relative to h9/)."""


def code_fingerprint() -> str:
    """Hash of the source of POINT_CODE: results of changed model code never come out of the cache."""
    root = Path(h9.__file__).parent
    h = hashlib.sha256(h9.__version__.encode())
    for part in POINT_CODE:
        target = root / part
        for path in sorted(target.rglob("*.py")) if target.is_dir() else [target]:
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class PointTask:
    """Everything one point needs: model, speed (Hz), model side, analysis, number of modes.

    Floquet needs the model at other azimuths (``LinearSystem.at_azimuth``), so it never uses the
    shortcut. ``blade_modes``: reduce every blade to that many hub-fixed modes before the analysis
    (:func:`h9.analysis.reduction.reduce`; what makes Floquet practical on the H9).
    """

    cfg: ModelConfig
    speed_hz: float
    builder: Builder
    analysis: str = "frozen"
    n_modes: int = 30
    top_speed_hz: float = 0.0
    """The sweep's top speed (Hz): sets the shortcut's fit speeds; 0 disables the shortcut."""
    shortcut: bool = True
    fingerprint: str = field(default="", compare=False)
    blade_modes: int | None = None

    def case_key(self) -> str:
        """Hash of what defines the model (configuration, builder, code), not the speed."""
        payload = {
            "config": config.to_dict(self.cfg),
            "builder": builder_name(self.builder),
            "code": self.fingerprint or code_fingerprint(),
        }
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]

    def key(self) -> str:
        """Cache key of this point: the case plus speed, analysis and number of modes."""
        payload = [self.case_key(), repr(float(self.speed_hz)), self.analysis, self.n_modes]
        if self.blade_modes is not None:
            payload.append(self.blade_modes)
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:32]


@dataclass(frozen=True)
class PointResult:
    """The modes at one speed and their rotor classification (``""`` for single blades).

    ``modes.shapes`` are kept in mass-weighted coordinates M^(1/2) x: their plain MAC is the
    mass-weighted MAC, under which distinct modes are (nearly) orthogonal, as tracking needs.
    """

    speed_hz: float
    modes: Modes
    rotor_class: tuple[str, ...]
    shortcut: bool
    warnings: tuple[str, ...] = ()
    """the analysis warnings (:class:`h9.analysis.errors.AnalysisWarning`) the point raised, each once:
    a worker process cannot show them, so the sweep does (:func:`h9.sweep.fan.campbell`)"""


class SpeedPolynomial:
    """M, D, K of one case as exact quadratic polynomials in the rotor speed Omega (rad/s)."""

    def __init__(self, template: LinearSystem, coeffs: dict[str, np.ndarray]):
        self.template = template
        self.coeffs = coeffs  # name -> (3, n, n): X0, X1, X2

    @classmethod
    def fit(cls, builder: Builder, cfg: ModelConfig, top_speed_hz: float) -> SpeedPolynomial | None:
        """Fit from three builds and check against a fourth; None if the model is not quadratic."""
        speeds = [f * top_speed_hz for f in FIT_FRACTIONS]
        systems = [builder(cfg, s) for s in speeds]
        omegas = 2 * np.pi * np.array(speeds)
        vander_inv = np.linalg.inv(np.vander(omegas, 3, increasing=True))
        coeffs = {}
        top = omegas[-1]
        for name in ("M", "D", "K"):
            stack = np.stack([getattr(s, name) for s in systems])
            c = np.tensordot(vander_inv, stack, axes=1)
            scale = max(float(np.max(np.abs(c[k]))) * top**k for k in range(3))
            for k in (1, 2):  # round-off of the fit, not physics: below the matrices' own precision
                c[k][np.abs(c[k]) * top**k < 64 * np.finfo(float).eps * scale] = 0.0
            coeffs[name] = c
        poly = cls(systems[-1], coeffs)
        check = builder(cfg, CHECK_FRACTION * top_speed_hz)
        return poly if poly.error(check) <= SHORTCUT_RTOL else None

    def matrices(self, omega: float) -> dict[str, np.ndarray]:
        w = np.array([1.0, omega, omega**2])
        return {name: np.tensordot(w, c, axes=1) for name, c in self.coeffs.items()}

    def error(self, exact: LinearSystem) -> float:
        """Largest entry error of the fit at ``exact``'s speed, relative to the largest entry."""
        fit = self.matrices(exact.omega_rad_s)
        err = 0.0
        for name, a in fit.items():
            b = getattr(exact, name)
            err = max(err, float(np.max(np.abs(a - b))) / max(float(np.max(np.abs(b))), 1e-300))
        return err

    def at(self, speed_hz: float) -> LinearSystem:
        omega = 2 * np.pi * speed_hz
        m = self.matrices(omega)
        return self.template.with_matrices(m["M"], m["D"], m["K"], omega_rad_s=omega, at_azimuth=None)


_BLAS: ThreadpoolController | None = None
"""Per process: the threadpoolctl controller of :func:`single_blas` (made at its first use)."""


def single_blas() -> AbstractContextManager:
    """A context manager that runs BLAS single-threaded, from one controller per process: a fresh
    ``threadpool_limits`` scans the loaded libraries every time (2 ms a point, 9 ms on a busy machine)."""
    global _BLAS
    if _BLAS is None:
        _BLAS = ThreadpoolController()
    return _BLAS.limit(limits=1, user_api="blas")


_POLYNOMIALS: dict[str, SpeedPolynomial | None] = {}
"""Per process: fitted polynomials by case key (a worker fits each case once)."""


def polynomial(task: PointTask) -> SpeedPolynomial | None:
    """The case's speed polynomial (fitted once per process), or None if the shortcut is off or fails.

    The fit runs with single-threaded BLAS wherever it is called (the parent fits it for forked workers):
    the thread count changes round-off, which the Exudyn side's difference quotients lift to ~1e-8.
    """
    if not (task.shortcut and task.top_speed_hz > 0 and task.analysis != "floquet"):
        return None
    key = task.case_key()
    if key not in _POLYNOMIALS:
        with single_blas():
            _POLYNOMIALS[key] = SpeedPolynomial.fit(task.builder, task.cfg, task.top_speed_hz)
    return _POLYNOMIALS[key]


def system_at(task: PointTask) -> tuple[LinearSystem, bool]:
    """The LinearSystem of ``task`` and whether the shortcut produced it."""
    poly = polynomial(task)
    if poly is not None:
        return poly.at(task.speed_hz), True
    return task.builder(task.cfg, task.speed_hz), False


CLASS_TIE = 1e-3
"""Shares of the blade energy per blade harmonic (:func:`rotor_class`) closer than this are equal. A mode of
one blade alone (dissimilar blades) has equal shares in every harmonic, moved by 1e-4 where another
blade's mode lies within 1e-7 of its frequency (the computed vectors mix in proportion to round-off over
the gap); the identical H9's closest pair of classes is 1.8e-4 apart (a fuselage mode at rest, 5.R), every
blade mode's more than 1e-2."""


def rotor_class(system: LinearSystem, shapes: np.ndarray) -> tuple[str, ...]:
    """Multiblade character of each mode: collective, cyclic, reactionless or differential.

    The blade DOFs of each mode are Fourier-analysed over the blade number: harmonic 0 is collective,
    1 and N-1 cyclic, N/2 (even N) differential, the rest reactionless. Empty strings for N < 3. The
    harmonic with the largest share of the blade energy decides; shares within CLASS_TIE of it count as
    equal, and the lowest of them decides.
    """
    n = system.n_blades
    if n < 3:
        return ("",) * shapes.shape[1]
    order = np.lexsort((system.blade_dof, system.blade_index))
    on_blade = order[system.blade_index[order] >= 0]
    per_blade = shapes[on_blade].reshape(n, -1, shapes.shape[1])  # blade, blade DOF, mode
    energy = np.sum(np.abs(np.fft.fft(per_blade, axis=0)) ** 2, axis=1)  # harmonic, mode
    share = energy / np.where(energy.sum(axis=0) > 0, energy.sum(axis=0), 1.0)
    out = []
    for k in np.argmax(share >= share.max(axis=0) - CLASS_TIE, axis=0):
        k = min(k, n - k)
        out.append("collective" if k == 0 else "cyclic" if k == 1 else
                   "differential" if 2 * k == n else "reactionless")
    return tuple(out)


def mass_weighted(system: LinearSystem, shapes: np.ndarray) -> np.ndarray:
    """M^(1/2) x for every shape (Cholesky factor; symmetric square root if M is only semi-definite)."""
    try:
        return sla.cholesky(system.M, check_finite=False) @ shapes
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(0.5 * (system.M + system.M.T))
        return (v * np.sqrt(np.clip(w, 0.0, None))) @ (v.T @ shapes)


def compute_point(task: PointTask) -> PointResult:
    """Build, analyse and classify one point (runs in a worker).

    BLAS runs single-threaded: sweeps parallelise over points (``jobs``), and multi-threaded BLAS on
    these small matrices is several times slower on a busy machine. MBC shapes are in multiblade
    coordinates already, so they are not classified over the blades. Analysis warnings are returned
    in the result, not shown.
    """
    with single_blas(), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AnalysisWarning)
        system, used = system_at(task)
        # with blade_modes the shapes come back in the full coordinates (the same at every speed)
        modes = analyse(system, task.analysis, task.n_modes, blade_modes=task.blade_modes)
        weighted = mass_weighted(system, modes.shapes)
    for w in caught:  # catch_warnings(record=True) keeps every warning: the others are shown as usual
        if not issubclass(w.category, AnalysisWarning):
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    notes = tuple(dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, AnalysisWarning)))
    classes = rotor_class(system, modes.shapes) if task.analysis != "mbc" else ("",) * len(modes)
    weighted = Modes(modes.eigenvalues, weighted, modes.family_energy, modes.labels)
    return PointResult(task.speed_hz, weighted, classes, used, notes)

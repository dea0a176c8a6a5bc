"""Python API of the flap-response module: derivative sweeps, a Results object, argument parsing.

>>> from h9.flap import derivatives
>>> res = derivatives(P=[float("inf")], gamma=[5.0], mu=[0.0])
>>> round(res.records[0]["CT_theta0"], 4)  # B^3 / 6 with tip loss B = 0.97
0.1521
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from h9.config import ModelConfig, parse_number_list
from h9.flap.aero import Aerodynamics
from h9.flap.balance import Response, solve
from h9.flap.blade import FlapModes
from h9.flap.tables import Grid

LOADS = ("CT", "CL", "CM")
INPUTS = ("theta0", "theta_s", "theta_c", "alpha_c")
DERIVATIVES = tuple(f"{load}_{x}" for load in LOADS for x in INPUTS)
"""The 12 response derivatives of Appendix C, per rad, per blade (C / (sigma a))."""
KEYS = ("P", "gamma", "mu", "theta_q", *DERIVATIVES)


def parse_list(text: str, name: str) -> list[float]:
    """``"a,b,c"`` or ``"START:STOP:STEP"`` (STOP included) -> floats; ``inf`` / ``-inf`` allowed.

    Raises ValueError (a ConfigError) naming ``name`` on bad input.
    """
    return parse_number_list(text, name)


@dataclass
class FlapResults:
    """Response derivatives of a sweep: one record per parameter combination (keys :data:`KEYS`).

    ``responses[i]`` holds the full harmonics (modal coordinates, CT, CL, CM, root loads) of record i.
    """

    records: list[dict[str, float]]
    responses: list[Response] = field(repr=False)
    settings: dict[str, object] = field(default_factory=dict)

    def to_json(self) -> str:
        """JSON text; P = inf and theta_q = -inf are written as Infinity / -Infinity (as Python's json reads them)."""
        return json.dumps({**self.settings, "results": self.records}, indent=1)

    def to_csv(self) -> str:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=list(KEYS), lineterminator="\n", extrasaction="ignore")
        writer.writeheader()
        writer.writerows(self.records)
        return buf.getvalue()

    def save(self, path: str | Path) -> Path:
        """Write ``.json`` or ``.csv`` (by suffix)."""
        path = Path(path)
        if path.suffix not in (".json", ".csv"):
            raise ValueError(f"save: use a .json or .csv file name, got {path.name}")
        path.write_text(self.to_json() if path.suffix == ".json" else self.to_csv())
        return path

    def write(self, directory: str | Path, stem: str = "flap") -> list[Path]:
        """``stem.json``, ``stem.csv`` and the figure ``stem.png`` in ``directory`` (created); the paths."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        paths = [self.save(directory / f"{stem}.json"), self.save(directory / f"{stem}.csv")]
        self.plot(directory / f"{stem}.png")
        return [*paths, directory / f"{stem}.png"]

    def plot(self, path: str | Path | None = None, title: str = "") -> object:
        """The 12 derivatives over mu, one line per (P, gamma, theta_q); saved to ``path`` if given."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 4, figsize=(14, 8.5), sharex=True)
        groups: dict[tuple[float, float, float], list[dict[str, float]]] = {}
        for rec in self.records:
            groups.setdefault((rec["P"], rec["gamma"], rec["theta_q"]), []).append(rec)
        for (p, g, q), recs in groups.items():
            recs = sorted(recs, key=lambda r: r["mu"])
            mu = [r["mu"] for r in recs]
            for ax, key in zip(axes.ravel(), DERIVATIVES):
                ax.plot(mu, [r[key] for r in recs], marker=".", label=f"P={p:g}, γ={g:g}, θq={q:g}")
        for ax, key in zip(axes.ravel(), DERIVATIVES):
            ax.set_title(key, fontsize=9)
            ax.grid(alpha=0.3)
        for ax in axes[-1]:
            ax.set_xlabel("advance ratio μ")
        axes[0, 0].legend(fontsize=7)
        what = ", ".join(f"{k} {v}" for k, v in self.settings.items() if k in ("blade", "modes", "harmonics"))
        fig.suptitle(title or f"flap response derivatives (per rad, per blade); {what}", fontsize=10)
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110)
            plt.close(fig)
        return fig


def _record(p: float, gamma: float, mu: float, theta_q: float, resp: Response) -> dict[str, float]:
    d = resp.derivatives()
    return {"P": p, "gamma": gamma, "mu": mu, "theta_q": theta_q, **{k: d[k] for k in DERIVATIVES}}


def _check(name: str, values: Iterable[float], ok: Callable[[float], bool], what: str) -> None:
    for v in values:
        if not ok(v):
            raise ValueError(f"{name}: {what}, got {v:g}")


def mu_limit(n_harmonics: int) -> float:
    """Largest advance ratio accepted with ``n_harmonics`` harmonics N: 1.6 for N < 6, 2 from N = 6 on.

    Against a converged solution (30 harmonics, 256 azimuth points) for P = 1 ... 1.5, gamma = 5 ... 15,
    theta_q = 0, the worst derivative of each load is off by (relative to that load's largest):
    N = 3 (the report's): 21 % at mu = 1 (its last table), 20 % at 1.6 (its last study), 68 % at 1.8,
    211 % at 2; N = 6: 6 % at 1.8, 20 % at 2, 150 % at 2.5. The bound is no accuracy guarantee: near a
    resonance (P = 1.15, gamma = 15, theta_q = -2) N = 3 is already 46 % off at mu = 1.4.
    """
    return 1.6 if n_harmonics < 6 else 2.0


def _check_counts(n_modes: int, n_harmonics: int, n_points: int) -> None:
    if not 1 <= n_modes <= 5:
        raise ValueError(f"modes: must be 1..5, got {n_modes}")
    if not 1 <= n_harmonics < n_points // 2:
        raise ValueError(f"harmonics: must be 1..{n_points // 2 - 1}, got {n_harmonics}")


def _check_mu(mu: Iterable[float], n_harmonics: int) -> None:
    top = mu_limit(n_harmonics)
    more = "" if top >= 2.0 else "; 6 or more harmonics allow 2"
    _check("mu", mu, lambda v: 0 <= v <= top + 1e-9,
           f"must lie in 0 ... {top:g} (N = {n_harmonics} harmonics do not converge beyond{more})")


def derivatives(P: Sequence[float], gamma: Sequence[float], mu: Sequence[float],
                theta_q: Sequence[float] = (0.0,), *, n_modes: int = 2, n_harmonics: int = 3, n_points: int = 32,
                aero: Aerodynamics | None = None, n_elements: int = 32,
                coefficient_harmonics: int | None = None) -> FlapResults:
    """Appendix C derivatives of the uniform cantilever blade for every combination of the inputs.

    ``P``: first rotating flap frequency per rev (>= 1; ``inf`` = no flapping); ``gamma``: Lock number;
    ``mu``: advance ratio, 0 ... :func:`mu_limit` (1.6 for N < 6 harmonics, else 2); ``theta_q``: pitch-flap
    coupling of mode 1 (theta_q2 = 0.16 theta_q1; may be -inf). Blade modes come from h9's FE beam
    (:func:`h9.flap.blade_modes.uniform_cantilever`). ``coefficient_harmonics``: see
    :func:`h9.flap.balance.solve` (default: the report's [Pi]). ValueError messages start with the input's name.
    """
    from h9.flap.blade_modes import uniform_cantilever

    _check_counts(n_modes, n_harmonics, n_points)
    _check("P", P, lambda v: v >= 1.0, "must be >= 1 (or inf)")
    _check("gamma", gamma, lambda v: 0 < v < math.inf, "must be positive and finite")
    _check_mu(mu, n_harmonics)
    _check("theta_q", theta_q, lambda v: v < math.inf, "must be finite or -inf")
    blades: dict[float, FlapModes | None] = {}
    for p in P:
        try:
            blades[p] = None if math.isinf(p) else uniform_cantilever(float(p), n_modes, n_elements)
        except ValueError as err:  # P just above 1: the clamped FE beam cannot be that soft
            raise ValueError(f"P: {str(err).split(': ', 1)[-1]}, got {p:g}") from None
    records, responses = [], []
    for p, g, q, m in itertools.product(P, gamma, theta_q, mu):
        resp = solve(blades[p], g, m, q, n_harmonics=n_harmonics, n_points=n_points, aero=aero,
                     coefficient_harmonics=coefficient_harmonics)
        records.append(_record(p, g, m, q, resp))
        responses.append(resp)
    return FlapResults(records, responses, {"blade": "uniform cantilever (FEM)", "modes": n_modes,
                                            "harmonics": n_harmonics, "azimuth_points": n_points})


def lock_number(cfg: ModelConfig, air_density_kg_m3: float = 1.225, lift_slope_per_rad: float = 5.73) -> float:
    """gamma = rho a c R^4 / I_b of the configured blade (chord = blade width, I_b = m R^3 / 3, uniform)."""
    if cfg.blade is None:
        raise ValueError("lock_number needs a [blade] section")
    b = cfg.blade
    inertia = b.mass_per_length_kg_m * b.length_m**3 / 3.0
    return air_density_kg_m3 * lift_slope_per_rad * b.width_m * b.length_m**4 / inertia


def blade_derivatives(cfg: ModelConfig, speed_hz: float, mu: Sequence[float], *, gamma: float | None = None,
                      n_modes: int = 2, n_harmonics: int = 3, n_points: int = 32,
                      aero: Aerodynamics | None = None) -> tuple[FlapResults, FlapModes]:
    """Derivatives of a configured blade (e.g. the H9's) over ``mu``, with its own FE flap modes.

    ``gamma`` defaults to :func:`lock_number` (sea-level air, a = 5.73). The record's ``P`` is the
    blade's first flap frequency per rev, ``theta_q`` its built-in coupling of mode 1 (delta3, torsion).
    ``mu`` as in :func:`derivatives`. ValueError messages start with the input's name.
    """
    from h9.flap.blade_modes import configured_blade

    if cfg.blade is None:
        raise ValueError(f"cfg: {cfg.source or cfg.name} has no [blade] section (a {cfg.kind} model)")
    if not 0 < speed_hz < math.inf:
        raise ValueError(f"speed_hz: must be positive and finite, got {speed_hz}")
    _check_counts(n_modes, n_harmonics, n_points)
    if gamma is not None:
        _check("gamma", [gamma], lambda v: 0 < v < math.inf, "must be positive and finite")
    _check_mu(mu, n_harmonics)
    try:
        modes = configured_blade(cfg, speed_hz, n_modes)
    except ValueError as err:  # the blade has fewer flap modes than asked for
        raise ValueError(f"modes: {err}") from None
    g = lock_number(cfg) if gamma is None else gamma
    p, q = float(modes.frequencies[0]), float(modes.pitch_coupling[0])
    responses = [solve(modes, g, m, 0.0, n_harmonics=n_harmonics, n_points=n_points, aero=aero) for m in mu]
    records = [_record(p, g, m, q, r) for m, r in zip(mu, responses)]
    settings = {"blade": modes.source, "speed_hz": speed_hz, "modes": n_modes, "harmonics": n_harmonics,
                "flap_frequencies_per_rev": np.round(modes.frequencies, 6).tolist(),
                "pitch_coupling": np.round(modes.pitch_coupling, 6).tolist()}
    return FlapResults(records, responses, settings), modes


def reproduce(table: Grid, **options: object) -> np.ndarray:
    """h9's values on the grid of a report table, shape ``table.shape`` (rows x mu), per rad, per blade.

    ``options`` go to :func:`derivatives` (n_modes, n_harmonics, aero ...); the defaults are the
    report's Appendix C model. Works for withheld tables too (:func:`h9.flap.tables.grid`).
    """
    return reproduce_all([table], **options)[0]


def reproduce_all(grids: Sequence[Grid], **options: object) -> list[np.ndarray]:
    """:func:`reproduce` for several tables; tables with the same (P, theta_q, gamma, mu) share one solve."""
    solved: dict[tuple[float, float, float, tuple[float, ...]], list[dict[str, float]]] = {}
    out = []
    for g in grids:
        values = np.empty(g.shape)
        for i, row in enumerate(g.rows):
            if g.row_name == "P":
                p, q = float(row), g.fixed["theta_q"]
            else:
                p, q = g.fixed["P"], float(row)
            key = (p, q, g.gamma, tuple(g.mu))
            if key not in solved:
                solved[key] = derivatives([p], [g.gamma], list(g.mu), [q], **options).records  # type: ignore[arg-type]
            values[i] = [r[g.quantity] for r in solved[key]]
        out.append(values)
    return out


_ARGUMENTS = {"P": "--P", "gamma": "--gamma", "mu": "--mu", "theta_q": "--theta-q", "modes": "--modes",
              "harmonics": "--harmonics", "speed_hz": "--speed", "cfg": "--model"}
"""API input names -> ``h9 flap`` arguments, for the messages of :func:`from_arguments`."""


def _as_argument(err: ValueError) -> ValueError:
    """``theta_q: ...`` from the API as ``--theta-q: ...``; other messages unchanged."""
    name, sep, rest = str(err).partition(": ")
    return ValueError(f"{_ARGUMENTS[name]}: {rest}") if sep and name in _ARGUMENTS else err


def from_arguments(mu: str, P: str | None = None, gamma: str | None = None, theta_q: str | None = None, *,
                   model: ModelConfig | None = None, speed_hz: float | None = None, n_modes: int = 2,
                   n_harmonics: int = 3, alpha_c: str = "report") -> FlapResults:
    """``h9 flap`` in one call: LIST strings in, results out; ValueError messages start with the argument
    (``--mu: ...``).

    Without ``model``: the report's uniform cantilever over every (P, gamma, theta_q, mu); theta_q defaults
    to 0. With a model (a configuration with a [blade]): that blade's own modes at ``speed_hz`` over mu;
    gamma (one value) defaults to its :func:`lock_number`; P and theta_q are the blade's own, so giving
    them is an error. mu: see :func:`mu_limit`.
    """
    if alpha_c not in ("report", "uniform"):
        raise ValueError(f"--alpha-c: must be report or uniform, got {alpha_c!r}")
    aero = Aerodynamics(alpha_c=alpha_c)  # type: ignore[arg-type]
    mus = parse_list(mu, "--mu")
    if model is None:
        if speed_hz is not None:
            raise ValueError("--speed: only with --model (the report's dimensionless blade has no rotor speed)")
        if P is None or gamma is None:
            raise ValueError(f"--{'P' if P is None else 'gamma'}: required (or give --model)")
        ps, gammas = parse_list(P, "--P"), parse_list(gamma, "--gamma")
        qs = parse_list(theta_q, "--theta-q") if theta_q is not None else [0.0]
        try:
            return derivatives(ps, gammas, mus, qs, n_modes=n_modes, n_harmonics=n_harmonics, aero=aero)
        except ValueError as err:
            raise _as_argument(err) from None
    if model.blade is None:
        raise ValueError(f"--model: {model.source or model.name} has no [blade] section (h9 flap needs an "
                         f"elastic blade; this is a {model.kind} model)")
    if P is not None:
        raise ValueError("--P: not with --model (the blade's modes set P)")
    if theta_q is not None:
        raise ValueError("--theta-q: not with --model (the blade's own coupling, from delta3 and its torsion, "
                         "is used)")
    if speed_hz is None or not 0 < speed_hz < math.inf:
        raise ValueError(f"--speed: a positive rotor speed in Hz is needed with --model, got {speed_hz}")
    g = None
    if gamma is not None:
        values = parse_list(gamma, "--gamma")
        if len(values) != 1 or not 0 < values[0] < math.inf:
            raise ValueError(f"--gamma: one positive Lock number with --model, got {gamma!r}")
        g = values[0]
    try:
        res, _ = blade_derivatives(model, speed_hz, mus, gamma=g, n_modes=n_modes, n_harmonics=n_harmonics,
                                   aero=aero)
    except ValueError as err:
        raise _as_argument(err) from None
    return res

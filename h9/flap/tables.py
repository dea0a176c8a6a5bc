"""The report's Appendix C tables (NASA TN D-7856): Tables 2-25 (Lock number 5) as package data, and
the grids of Tables 2-49.

Each table is one derivative over a grid of a row parameter (P, the flap frequency per rev, or
theta_q1, the pitch-flap coupling of mode 1) and the advance ratio mu = 0.0 ... 1.0. Cells the OCR
could not read are NaN; cells repaired from the OCR are flagged (see ``doubtful.csv``).

Tables 26-49 (Lock number 10) are withheld: only their layout is known (the constants below, from the
report's Appendix C), so :func:`grid` gives their grids without values.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

_DATA = "reference/data/nasa_tn_d7856"

QUANTITIES = ("CT_theta0", "CL_theta0", "CM_theta0", "CT_theta_s", "CL_theta_s", "CM_theta_s",
              "CT_theta_c", "CL_theta_c", "CM_theta_c", "CT_alpha_c", "CL_alpha_c", "CM_alpha_c")
"""The derivatives of each group of 12 tables, in the report's order (T, L, M for theta0, theta_s,
theta_c, alpha_c); per rad, per blade (C / (sigma a))."""
MU = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
"""The advance ratios (columns) of every table."""
P_ROWS = (1.00, 1.02, 1.04, 1.08, 1.12, 1.16, 1.20, 1.24, 1.28, 1.34, 1.40, 1.50, 1.60, 1.70, 1.80, 1.90, 2.00,
          2.10, 2.20, 2.60, 3.00, 5.00, np.inf)
"""Rows of the P tables (2-13 and 26-37; theta_q = 0): first flap frequency per rev, inf = no flapping."""
THETA_Q_ROWS_GAMMA10 = (0.5, 0.4, 0.3, 0.2, 0.1, 0.0, -0.1, -0.2, -0.3, -0.4, -0.5, -0.6, -0.7, -0.8, -0.9, -1.0,
                        -1.1, -1.2, -1.4, -2.0, -3.0, -10.0, -np.inf)
"""Rows of Tables 38-49 (P = 1.15): theta_q1, pitch per unit mode-1 deflection (rad); those of Tables 14-25
(0.8 ... -1.1, -1.4, -3, -inf) come with their data."""
WITHHELD = range(26, 50)
"""Tables 26-49, Lock number 10: 26-37 rows P (theta_q = 0), 38-49 rows theta_q1 (P = 1.15)."""
WITHHELD_GAMMA = 10.0
"""The Lock number of Tables 26-49 (dimensionless)."""


@dataclass(frozen=True)
class Grid:
    """Where an Appendix C table is defined: rows ``rows`` of ``row_name`` and advance ratios ``mu``."""

    number: int
    quantity: str
    """derivative name, e.g. ``CT_theta0`` (the CLI/JSON key)"""
    gamma: float
    row_name: str
    """``"P"`` (with theta_q1 = 0) or ``"theta_q"`` (with P = 1.15)"""
    rows: np.ndarray
    mu: np.ndarray

    @property
    def fixed(self) -> dict[str, float]:
        """The parameters held fixed: theta_q = 0 for P rows, P = 1.15 for theta_q rows."""
        return {"theta_q": 0.0} if self.row_name == "P" else {"P": 1.15}

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, advance ratios)."""
        return len(self.rows), len(self.mu)


@dataclass(frozen=True)
class Table(Grid):
    """One shipped Appendix C table: ``values[i, k]`` at row ``rows[i]`` and advance ratio ``mu[k]``."""

    values: np.ndarray
    repaired: np.ndarray
    """bool, same shape: the cell was repaired from an OCR error (not printed as is)"""


def _read(name: str) -> list[list[str]]:
    text = resources.files("h9").joinpath(f"{_DATA}/{name}").read_text()
    return [row for row in csv.reader(line for line in text.splitlines() if not line.startswith("#")) if row]


@cache
def table(number: int) -> Table:
    """Table ``number`` (2 ... 25)."""
    index = {int(r[0]): r for r in _read("index.csv")[1:]}
    if number not in index:
        raise ValueError(f"no Table {number}; available: {min(index)}..{max(index)}")
    rows = _read(f"table_{number:02d}.csv")
    header, body = rows[0], rows[1:]
    mu = np.array([float(h.split("=")[1]) for h in header[1:]])
    values = np.array([[float(c) if c.strip() else np.nan for c in r[1:]] for r in body])
    row_values = np.array([float(r[0]) for r in body])
    repaired = np.zeros(values.shape, dtype=bool)
    for t, label, mu_s, status, *_ in _read("doubtful.csv"):
        if int(t) == number and status.startswith("repaired"):
            i = int(np.argmin(np.abs(row_values - float(label)))) if np.isfinite(float(label)) else \
                int(np.flatnonzero(row_values == float(label))[0])
            repaired[i, int(np.argmin(np.abs(mu - float(mu_s))))] = True
    return Table(number, index[number][1], float(index[number][2]), header[0], row_values, mu, values, repaired)


def numbers() -> list[int]:
    """The table numbers shipped."""
    return sorted(int(r[0]) for r in _read("index.csv")[1:])


@cache
def grid(number: int) -> Grid:
    """The grid of Table ``number`` (2 ... 49): a shipped table as read (a :class:`Table`), a withheld one
    (26 ... 49) from the report's layout, without values."""
    if number not in WITHHELD:
        return table(number)
    group, k = divmod(number - WITHHELD.start, len(QUANTITIES))
    rows = P_ROWS if group == 0 else THETA_Q_ROWS_GAMMA10
    return Grid(number, QUANTITIES[k], WITHHELD_GAMMA, ("P", "theta_q")[group], np.array(rows), np.array(MU))

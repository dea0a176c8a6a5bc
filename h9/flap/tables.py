"""The report's Appendix C tables (NASA TN D-7856, Tables 2-25, Lock number 5) as package data.

Each table is one derivative over a grid of a row parameter (P, the flap frequency per rev, or
theta_q1, the pitch-flap coupling of mode 1) and the advance ratio mu = 0.0 ... 1.0. Cells the OCR
could not read are NaN; cells repaired from the OCR are flagged (see ``doubtful.csv``).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

_DATA = "reference/data/nasa_tn_d7856"


@dataclass(frozen=True)
class Table:
    """One Appendix C table: ``values[i, k]`` at row ``rows[i]`` and advance ratio ``mu[k]``."""

    number: int
    quantity: str
    """derivative name, e.g. ``CT_theta0`` (the CLI/JSON key)"""
    gamma: float
    row_name: str
    """``"P"`` (with theta_q1 = 0) or ``"theta_q"`` (with P = 1.15)"""
    rows: np.ndarray
    mu: np.ndarray
    values: np.ndarray
    repaired: np.ndarray
    """bool, same shape: the cell was repaired from an OCR error (not printed as is)"""

    @property
    def fixed(self) -> dict[str, float]:
        """The parameters held fixed: theta_q = 0 for P rows, P = 1.15 for theta_q rows."""
        return {"theta_q": 0.0} if self.row_name == "P" else {"P": 1.15}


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

"""The paper's eigenvalue tables (Tables 3-5, 7, 8) as package data.

Columns per row: ``mode`` (label such as "2.F" for Tables 3-5, the mode number for 7 and 8), and for the
three tools of the paper ``fem_*`` (GYRBLAD, FEM, 32 elements), ``mbs_*`` (SIMPACK, 64 bodies) and
``fembs_*`` (NASTRAN-SIMPACK): ``damping`` (-), ``freq_hz`` (Hz), ``diff_pct`` (% to GYRBLAD).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

TABLES = {
    3: ("blade_articulated", 0.0, {"rotor.pitch_deg": 0.0, "rotor.delta3_deg": -30.0},
        "articulated non-rotating single blade, n = 0 Hz, delta3 = -30 deg, alpha0 = 0 deg"),
    4: ("blade_articulated", 6.0, {"rotor.pitch_deg": 30.0, "rotor.delta3_deg": -30.0},
        "articulated rotating single blade, n = 6 Hz, delta3 = -30 deg, alpha0 = 30 deg"),
    5: ("blade_clamped", 6.0, {"rotor.pitch_deg": 0.0},
        "clamped homogeneous rotating single blade, n = 6 Hz, alpha0 = 0 deg"),
    7: ("h9", 0.0, {}, "H9, non-rotating rotor, delta3 = -15 deg, alpha0 = 15 deg, soft orthotropic"),
    8: ("h9", 6.0, {}, "H9, rotating rotor n = 6 Hz (tail rotor 34.3 Hz), soft orthotropic"),
}
"""Table number -> (bundled model name, main-rotor speed in Hz, overrides, caption)."""

TOOLS = ("fem", "mbs", "fembs")
TOOL_NAMES = {"fem": "GYRBLAD (FEM)", "mbs": "SIMPACK (MBS)", "fembs": "NASTRAN-SIMPACK (FEMBS)"}


@dataclass(frozen=True)
class PaperRow:
    """One row of a paper table; ``freq_hz[tool]`` and ``damping[tool]`` for tool in TOOLS."""

    mode: str
    freq_hz: dict[str, float]
    damping: dict[str, float]


def paper_table(number: int) -> list[PaperRow]:
    """Rows of the paper's Table ``number`` (3, 4, 5, 7 or 8)."""
    if number not in TABLES:
        raise KeyError(f"no paper table {number}; available: {sorted(TABLES)}")
    text = resources.files("h9.reference").joinpath(f"data/h9_paper/table{number}.csv").read_text()
    rows = []
    for r in csv.DictReader(text.splitlines()):
        rows.append(PaperRow(
            mode=r["mode"],
            freq_hz={t: float(r[f"{t}_freq_hz"]) for t in TOOLS},
            damping={t: float(r[f"{t}_damping"]) for t in TOOLS},
        ))
    return rows

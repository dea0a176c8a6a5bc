"""The fan PNGs of a sweep, and the drawn curves stored so that ``h9 plot`` redraws them without the sweep.

Fans are drawn along continuous branches (:meth:`h9.sweep.fan.CaseFan.drawn`) at every computed speed,
refinement points included, coloured by each point's count-conserving family; ``campbell.csv`` has
neither (tracks, requested speeds, the paper's labels), so :func:`h9.sweep.fan.write` also stores the
curves in ``fan_lines.csv`` (:data:`LINES_COLUMNS`: one row per case, branch and computed speed; floats
to 17 digits) and :func:`read` rebuilds them from it and ``campbell.json``: the same pixels.

Files: ``fan_frequency.png`` and ``fan_damping.png`` for a single case; for several, one pair per case
named by :func:`h9.sweep.cases.case_slugs` (``fan_delta3_deg_-30_frequency.png``) and the overlay of all
cases, one colour each (``fan_overlay_frequency.png``, ``fan_overlay_damping.png``).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from h9.sweep.cases import Case, case_slugs

LINES_FILE = "fan_lines.csv"
LINES_COLUMNS = ("case", "branch", "speed_hz", "frequency_hz", "damping_ratio", "family")


@dataclass
class CaseLines:
    """What the fans of one case draw: ``values`` are n_branches x n_points (Hz, -), NaN where absent."""

    case: Case
    heading: str
    """model, method and analysis (:func:`heading`)"""
    n_blades: int
    speeds_hz: np.ndarray
    names: list[str]
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    families: np.ndarray
    """family letter per branch and point ("" where absent)"""

    @property
    def title(self) -> str:
        """The heading, and the case unless it is ``base``."""
        return self.heading + ("" if self.case.name == "base" else f": {self.case.name}")


def heading(meta: dict) -> str:
    """Model, method and analysis of a sweep (``campbell.json``, :attr:`h9.sweep.fan.Fan.meta`)."""
    return f"{meta['model']} ({meta['method']}, {meta['analysis']})"


def write_lines(lines: list[CaseLines], path: str | Path) -> Path:
    """``fan_lines.csv`` of the cases' curves (module docstring)."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(LINES_COLUMNS)
        for cl in lines:
            for b, name in enumerate(cl.names):
                for p in np.flatnonzero(np.isfinite(cl.frequency_hz[b])):
                    w.writerow((cl.case.name, name, repr(float(cl.speeds_hz[p])), repr(float(cl.frequency_hz[b, p])),
                                repr(float(cl.damping_ratio[b, p])), cl.families[b, p]))
    return path


def read(out_dir: str | Path) -> list[CaseLines]:
    """The curves of a finished fan from ``out_dir``'s ``campbell.json`` and ``fan_lines.csv``.

    Raises FileNotFoundError when either is missing (older versions of h9 wrote no ``fan_lines.csv``).
    """
    from h9 import config

    out = Path(out_dir)
    meta = json.loads((out / "campbell.json").read_text())
    rows: dict[str, dict[str, dict[float, tuple[float, float, str]]]] = {}
    with (out / LINES_FILE).open(newline="") as fh:
        for r in csv.DictReader(fh):
            rows.setdefault(r["case"], {}).setdefault(r["branch"], {})[float(r["speed_hz"])] = (
                float(r["frequency_hz"]), float(r["damping_ratio"]), r["family"])
    base = config.from_dict(meta["config"])
    lines = []
    for entry in meta["cases"]:
        case = Case(entry["name"], entry["set"])
        branches = rows.get(case.name, {})
        speeds = np.array(sorted({s for b in branches.values() for s in b}))
        shape = (len(branches), len(speeds))
        f, z, fam = np.full(shape, np.nan), np.full(shape, np.nan), np.full(shape, "", dtype=object)
        for b, points in enumerate(branches.values()):
            cols = np.searchsorted(speeds, list(points))
            f[b, cols], z[b, cols], fam[b, cols] = zip(*points.values())
        cfg = base.replace(**case.overrides) if case.overrides else base
        lines.append(CaseLines(case, heading(meta), cfg.rotor.n_blades, speeds, list(branches), f, z, fam))
    return lines


def draw(lines: list[CaseLines], out_dir: str | Path, operating_hz: float | None = None,
         fmax: float | None = None) -> list[Path]:
    """Frequency and damping PNGs of every case, and their overlay for two cases or more (module docstring);
    ``fmax`` (Hz) limits the frequency axis and the modes of the damping fans (default: just above the
    highest frequency)."""
    from h9 import plots

    stems = ["fan"] if len(lines) == 1 else [f"fan_{s}" for s in case_slugs([cl.case for cl in lines])]
    paths = []
    for cl, stem in zip(lines, stems):
        paths += plots.fan_pngs(cl.speeds_hz, cl.frequency_hz, cl.damping_ratio, cl.names, out_dir, title=cl.title,
                                n_blades=cl.n_blades, operating_hz=operating_hz, fmax=fmax, stem=stem,
                                families=cl.families)
    if len(lines) > 1:
        blades = {cl.n_blades for cl in lines}
        paths += plots.overlay_pngs([cl.case.name for cl in lines], [cl.speeds_hz for cl in lines],
                                    [cl.frequency_hz for cl in lines], [cl.damping_ratio for cl in lines], out_dir,
                                    title=lines[0].heading, n_blades=blades.pop() if len(blades) == 1 else 1,
                                    operating_hz=operating_hz, fmax=fmax)
    return paths

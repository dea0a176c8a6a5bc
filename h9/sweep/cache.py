"""On-disk cache of finished sweep points: one ``.npz`` file per point, named by its key.

The key (:meth:`h9.sweep.points.PointTask.key`) hashes the whole configuration, the model side, the
analysis, the number of modes, the speed and h9's source code, so a changed configuration or code never
reads a stale entry. Files are written to a temporary name and renamed, so a killed sweep leaves only
complete entries behind.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from h9.modes import Modes
from h9.sweep.points import PointResult


class Cache:
    """A directory of finished points."""

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.directory / f"{key}.npz"

    def get(self, key: str) -> PointResult | None:
        """The cached point, or None if absent or unreadable."""
        path = self.path(key)
        if not path.is_file():
            return None
        try:
            with np.load(path) as d:
                modes = Modes(d["eigenvalues"], d["shapes"], d["family_energy"],
                              tuple(str(s) for s in d["labels"]))
                return PointResult(float(d["speed_hz"]), modes, tuple(str(s) for s in d["rotor_class"]),
                                   bool(d["shortcut"]), tuple(str(s) for s in d["warnings"]))
        except (OSError, ValueError, KeyError):
            return None

    def put(self, key: str, result: PointResult) -> None:
        """Store ``result`` atomically."""
        tmp = self.directory / f".{key}.{os.getpid()}.tmp.npz"
        m = result.modes
        np.savez(tmp, speed_hz=result.speed_hz, eigenvalues=m.eigenvalues, shapes=m.shapes,
                 family_energy=m.family_energy, labels=np.array(m.labels, dtype=str),
                 rotor_class=np.array(result.rotor_class, dtype=str), shortcut=result.shortcut,
                 warnings=np.array(result.warnings, dtype=str))
        os.replace(tmp, self.path(key))

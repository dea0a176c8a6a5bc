"""Rotor-speed and parameter sweeps (Campbell and stability fans).

Modules, in data-flow order: :mod:`~h9.sweep.cases` (what to run), :mod:`~h9.sweep.points` (one
speed: build, analyse, classify; the exact quadratic-in-speed shortcut), :mod:`~h9.sweep.cache`
(finished points on disk), :mod:`~h9.sweep.executors` (serial, processes, dask),
:mod:`~h9.sweep.tracking` (MAC + Hungarian mode tracking), :mod:`~h9.sweep.fan` (the sweep, with step
refinement, and its campbell.csv / campbell.json output), :mod:`~h9.sweep.figures` (the fan PNGs and
fan_lines.csv, what ``h9 plot`` redraws them from), :mod:`~h9.sweep.bands` (unstable speed bands, bands.csv).
"""

from h9.sweep.cases import Case, grid, load_study, parse_sets, parse_speeds, parse_values, study_or_none
from h9.sweep.fan import CaseFan, Fan, campbell, write, write_pngs
from h9.sweep.tracking import Tracks, track

__all__ = ["Case", "CaseFan", "Fan", "Tracks", "campbell", "grid", "load_study", "parse_sets", "parse_speeds",
           "parse_values", "study_or_none", "track", "write", "write_pngs"]

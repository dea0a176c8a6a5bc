"""What a sweep runs: rotor speeds crossed with parameter cases, from the CLI or a study file.

* ``parse_speeds("0:8:0.1")`` -> speeds in Hz, both ends included;
* ``parse_values("1,10,100")`` -> a list of TOML values (a single value is a one-element list);
* :func:`grid` crosses parameter lists into :class:`Case` objects (dotted configuration keys);
* :func:`load_study` reads a study file::

      model = "blade_articulated.toml"     # relative to the study file
      speeds = "0:8:0.1"                   # or a list of numbers
      method = "fem"                       # optional: analysis, n_modes, labels as well
      [[case]]                             # any number of cases; or a [grid] table of lists
      name = "alpha0 = 15"
      set = { "rotor.pitch_deg" = 15.0 }
"""

from __future__ import annotations

import itertools
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from h9.analysis import ANALYSES
from h9.build import METHODS
from h9.config import ConfigError, parse_number_list, parse_value
from h9.modes import LABEL_RULES


@dataclass(frozen=True)
class Case:
    """One parameter combination: dotted-key overrides of the model configuration."""

    name: str
    overrides: dict[str, Any] = field(default_factory=dict)


def parse_speeds(text: str) -> np.ndarray:
    """``START:STOP:STEP`` (Hz, STOP included) or a comma list of speeds."""
    speeds = np.array(parse_number_list(text, "--speeds"))
    if not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise ConfigError(f"speeds must be finite and >= 0 Hz, got {text!r}", key="--speeds")
    return np.round(speeds, 12)


def parse_values(raw: str, key: str = "--set") -> list[Any]:
    """A comma list of TOML values (commas inside brackets or quotes do not split)."""
    parts, depth, quote, cur = [], 0, "", ""
    for ch in raw:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        cur += ch
    parts.append(cur)
    return [parse_value(p.strip(), key) for p in parts]


def parse_sets(items: list[str]) -> dict[str, list[Any]]:
    """``["rotor.delta3_deg=0,-15", ...]`` -> {key: [values]}."""
    out: dict[str, list[Any]] = {}
    for text in items:
        if "=" not in text:
            raise ConfigError(f"--set expects KEY=VALUE[,VALUE...], got {text!r}", key="--set")
        key, raw = (s.strip() for s in text.split("=", 1))
        if not key:
            raise ConfigError(f"--set expects KEY=VALUE[,VALUE...], got {text!r}", key="--set")
        out[key] = parse_values(raw, key)
    return out


def grid(sets: dict[str, list[Any]]) -> list[Case]:
    """Every combination of the value lists; a single combination is named ``base`` if empty."""
    if not sets:
        return [Case("base")]
    keys = list(sets)
    cases = []
    for combo in itertools.product(*(sets[k] for k in keys)):
        overrides = dict(zip(keys, combo))
        cases.append(Case(",".join(f"{k}={v}" for k, v in overrides.items()), overrides))
    return cases


@dataclass(frozen=True)
class Study:
    """A study file: model path, speeds, cases and run options."""

    model: Path
    speeds_hz: np.ndarray
    cases: list[Case]
    options: dict[str, Any]


STUDY_OPTIONS = ("method", "analysis", "n_modes", "labels")
_STUDY_CHOICES = {"method": METHODS, "analysis": ANALYSES, "labels": LABEL_RULES}


def load_study(path: str | Path) -> Study:
    """Read a study TOML file (see the module docstring). Raises :class:`ConfigError`."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ConfigError(f"cannot read study file: {err}", file=path) from None
    unknown = set(data) - {"model", "speeds", "case", "grid", *STUDY_OPTIONS}
    if unknown:
        raise ConfigError(f"unknown keys {sorted(unknown)}", file=path, key=sorted(unknown)[0])
    for key in ("model", "speeds"):
        if key not in data:
            raise ConfigError("is required but missing", file=path, key=key)
    speeds = data["speeds"]
    speeds_hz = parse_speeds(speeds if isinstance(speeds, str) else ",".join(str(s) for s in speeds))
    cases = [Case(str(c.get("name", f"case {i + 1}")), dict(c.get("set", {})))
             for i, c in enumerate(data.get("case", []))]
    if "grid" in data:
        cases += grid({k: (v if isinstance(v, list) else [v]) for k, v in data["grid"].items()})
    options = {k: data[k] for k in STUDY_OPTIONS if k in data}
    for key, choices in _STUDY_CHOICES.items():
        if key in options and options[key] not in choices:
            raise ConfigError(f"must be one of {list(choices)}, got {options[key]!r}", file=path, key=key)
    n = options.get("n_modes")
    if n is not None and (not isinstance(n, int) or isinstance(n, bool) or n < 1):
        raise ConfigError(f"must be a positive integer, got {n!r}", file=path, key="n_modes")
    model = (path.parent / str(data["model"])).resolve()
    if not model.is_file():
        raise ConfigError(f"model file {model} not found (relative to the study file)", file=path, key="model")
    return Study(model, speeds_hz, cases or [Case("base")], options)


def study_or_none(path: str | Path) -> Study | None:
    """The study in ``path`` if it is a study file (top-level ``model`` and ``speeds``), else None."""
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
        return None
    return load_study(path) if "speeds" in data and isinstance(data.get("model"), str) else None


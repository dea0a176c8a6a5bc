"""What a sweep runs: rotor speeds crossed with parameter cases, from the CLI or a study file.

* ``parse_speeds("0:8:0.1")`` -> speeds in Hz, both ends included;
* ``parse_values("1,10,100")`` -> a list of TOML values (a single value is a one-element list);
* :func:`grid` crosses parameter lists into :class:`Case` objects (dotted configuration keys);
* :func:`load_study` reads a study file::

      model = "blade_articulated.toml"     # relative to the study file, or a bundled model name
      speeds = "0:8:0.1"                   # or "a,b,c", or a list of numbers
      method = "fem"                       # optional: analysis, n_modes, labels as well
      [[case]]                             # any number of cases (unique names); and/or a [grid] table of lists
      name = "alpha0 = 15"
      set = { "rotor.pitch_deg" = 15.0 }

  :func:`study_or_none` tells a study file (any top-level key of :data:`STUDY_KEYS`) from a model file.
"""

from __future__ import annotations

import itertools
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from h9.analysis import ANALYSES
from h9.build import METHODS
from h9.config import (
    ConfigError,
    _suggest,
    bundled_model,
    bundled_models,
    parse_number_list,
    parse_value,
    split_override,
)
from h9.modes import LABEL_RULES


@dataclass(frozen=True)
class Case:
    """One parameter combination: dotted-key overrides of the model configuration."""

    name: str
    overrides: dict[str, Any] = field(default_factory=dict)


def case_slugs(cases: list[Case]) -> list[str]:
    """File-name parts of the cases, from their overrides: ``delta3_deg_-30`` for ``rotor.delta3_deg=-30``
    (each key's last part and its value, joined by ``_``; the name for a case without overrides), only
    characters of ``[A-Za-z0-9._-]``. A slug that several cases would share gets the case's number (``_2``),
    and if that still repeats one, every case is ``case_K``."""
    def text(value: Any) -> str:
        return f"{value:g}" if isinstance(value, float) else str(value)

    raw = ["_".join(f"{k.rsplit('.', 1)[-1]}_{text(v)}" for k, v in c.overrides.items()) or c.name for c in cases]
    slugs = [re.sub(r"[^A-Za-z0-9._-]+", "_", s.replace("+", "")).strip("_") or "case" for s in raw]
    out = [f"{s}_{k}" if slugs.count(s) > 1 else s for k, s in enumerate(slugs, 1)]
    return out if len(set(out)) == len(out) else [f"case_{k}" for k in range(1, len(cases) + 1)]


def parse_speeds(text: str) -> np.ndarray:
    """``START:STOP:STEP`` (Hz, STOP included) or a comma list of speeds."""
    return _speeds(text, "--speeds", None)


def _speeds(value: Any, key: str, file: Path | None) -> np.ndarray:
    """Speeds in Hz from a string (as :func:`parse_speeds`) or a list of numbers; errors name ``key``."""
    if isinstance(value, str):
        try:
            values = parse_number_list(value, key)
        except ConfigError as err:
            raise ConfigError(err.detail, file=file, key=key) from None
    elif isinstance(value, list) and value and all(_is_number(v) for v in value):
        values = [float(v) for v in value]
    else:
        raise ConfigError(f'must be "START:STOP:STEP", a comma list "a,b,c" or a non-empty list of numbers (Hz), '
                          f"got {value!r}", file=file, key=key)
    speeds = np.array(values, dtype=float)
    if not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise ConfigError(f"speeds must be finite and >= 0 Hz, got {value!r}", file=file, key=key)
    speeds = np.round(speeds, 12)
    if len(np.unique(speeds)) < len(speeds):
        raise ConfigError(f"speeds must be distinct, got {value!r}", file=file, key=key)
    return speeds


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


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
        key, raw = split_override(text)
        if key in out:
            raise ConfigError("given twice; give its values as one comma list (KEY=a,b)", key=f"--set {key}")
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
STUDY_KEYS = ("model", "speeds", "case", "grid", *STUDY_OPTIONS)
"""Top-level keys of a study file; a model file has none of them (only ``name`` and its sections)."""
CASE_KEYS = ("name", "set")
_STUDY_CHOICES = {"method": METHODS, "analysis": ANALYSES, "labels": LABEL_RULES}
_SET_EXAMPLE = 'set = { "rotor.pitch_deg" = 15.0 }'


def load_study(path: str | Path) -> Study:
    """Read a study TOML file (see the module docstring). Raises :class:`ConfigError`."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ConfigError(f"cannot read study file: {err}", file=path) from None
    return _study(data, path)


def _study(data: dict[str, Any], path: Path) -> Study:
    """Check and convert the parsed study file ``path``."""
    for key in data:
        if key not in STUDY_KEYS:
            hint = _suggest(key, STUDY_KEYS) or f"; a study file has {', '.join(STUDY_KEYS)}"
            raise ConfigError(f"unknown key{hint}", file=path, key=key)
    for key in ("model", "speeds"):
        if key not in data:
            raise ConfigError("is required but missing", file=path, key=key)
    speeds_hz = _speeds(data["speeds"], "speeds", path)
    named = _cases(data.get("case", []), path)
    if "grid" in data:
        named += [("grid", case) for case in _grid(data["grid"], path)]
    _check_unique(named, path)
    options = {k: data[k] for k in STUDY_OPTIONS if k in data}
    for key, choices in _STUDY_CHOICES.items():
        if key in options and options[key] not in choices:
            raise ConfigError(f"must be one of {list(choices)}, got {options[key]!r}", file=path, key=key)
    n = options.get("n_modes")
    if n is not None and (not isinstance(n, int) or isinstance(n, bool) or n < 1):
        raise ConfigError(f"must be a positive integer, got {n!r}", file=path, key="n_modes")
    model = _model(data["model"], path)
    return Study(model, speeds_hz, [case for _, case in named] or [Case("base")], options)


def _cases(value: Any, path: Path) -> list[tuple[str, Case]]:
    """The ``[[case]]`` tables as (key of the case's name, case)."""
    if not isinstance(value, list):
        hint = " (write [[case]], not [case])" if isinstance(value, dict) else ""
        raise ConfigError(f"must be an array of tables, one [[case]] per case{hint}, got {value!r}",
                          file=path, key="case")
    named = []
    for i, table in enumerate(value, 1):
        key = f"case[{i}]"
        if not isinstance(table, dict):
            raise ConfigError(f"must be a table with name and set, got {table!r}", file=path, key=key)
        for name in table:
            if name not in CASE_KEYS:
                hint = _suggest(name, CASE_KEYS) or f"; a case has {', '.join(CASE_KEYS)}"
                raise ConfigError(f"unknown key{hint}", file=path, key=f"{key}.{name}")
        name = table.get("name", f"case {i}")
        if not isinstance(name, str) or not name.strip():
            raise ConfigError(f"must be a non-empty string, got {name!r}", file=path, key=f"{key}.name")
        sets = table.get("set", {})
        if not isinstance(sets, dict):
            raise ConfigError(f"must be a table of dotted keys, e.g. {_SET_EXAMPLE}, got {sets!r}",
                              file=path, key=f"{key}.set")
        named.append((f"{key}.name", Case(name, _flatten(sets, f"{key}.set", path))))
    return named


def _grid(value: Any, path: Path) -> list[Case]:
    """The ``[grid]`` table's combinations (none for an empty table)."""
    if not isinstance(value, dict):
        raise ConfigError(f'must be a table of value lists, e.g. [grid] "rotor.pitch_deg" = [0.0, 15.0], '
                          f"got {value!r}", file=path, key="grid")
    sets = {}
    for key, values in _flatten(value, "grid", path).items():
        sets[key] = values if isinstance(values, list) else [values]
        if not sets[key]:
            raise ConfigError("must not be an empty list", file=path, key=f"grid.{key}")
    return grid(sets) if sets else []


def _flatten(table: dict[str, Any], key: str, path: Path) -> dict[str, Any]:
    """Dotted keys of a TOML table: ``{rotor.pitch_deg = 15}`` (nested) as ``{"rotor.pitch_deg": 15}``."""
    out: dict[str, Any] = {}
    for name, value in table.items():
        items = ({f"{name}.{k}": v for k, v in _flatten(value, key, path).items()} if isinstance(value, dict)
                 else {name: value})
        for dotted, v in items.items():
            if dotted in out:
                raise ConfigError(f"{dotted} is given twice", file=path, key=key)
            out[dotted] = v
    return out


def _check_unique(named: list[tuple[str, Case]], path: Path) -> None:
    """Case names must differ: they tell the CSV rows of the cases apart."""
    seen: dict[str, str] = {}
    for key, case in named:
        if case.name in seen:
            raise ConfigError(f"case name {case.name!r} is used twice (also by {seen[case.name]}); "
                              "the cases' CSV rows could not be told apart", file=path, key=key)
        seen[case.name] = key


def _model(value: Any, path: Path) -> Path:
    """The model file: relative to the study file ``path``, else a bundled model name (as ``config.load``)."""
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"must be a string (a model file relative to the study file, or a bundled model "
                          f"name), got {value!r}", file=path, key="model")
    local = (path.parent / value).resolve()
    if local.is_file():
        return local
    bundled = bundled_model(value)  # not config.resolve_model: it would try the working directory first
    if bundled is not None:
        return bundled
    name = Path(value)
    raise ConfigError(f"model file {local} not found (relative to the study file), nor a bundled model"
                      f"{_suggest(name.stem, bundled_models())}; bundled models: {', '.join(bundled_models())}",
                      file=path, key="model")


def study_or_none(path: str | Path) -> Study | None:
    """The study in ``path`` if it is a study file, else None (the caller loads ``path`` as a model).

    A study file has a top-level key of :data:`STUDY_KEYS` (``model``, ``speeds``, ``case``, ``grid`` or a
    run option); then :func:`load_study` reports what is wrong with it. None also when ``path`` is not a
    readable TOML file (a bundled model name, a missing file, a TOML syntax error): ``config.load`` then
    reports the problem, naming the file.
    """
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
        return None
    return _study(data, Path(path)) if data.keys() & set(STUDY_KEYS) else None

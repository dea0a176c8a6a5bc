"""The ``h9`` command line: ``h9 modes | compare | campbell | plot | mode-shape | flap``.

Every subcommand is a thin layer over the Python API. Bad input (configuration, arguments) prints one
line ``h9: error: ...`` to stderr and exits with 2. Implausible input (:class:`h9.config.PlausibilityWarning`)
and results that are no answer to the usual question (:class:`h9.analysis.errors.AnalysisWarning`, e.g. the
frozen damping of a two-bladed rotor on a moving hub) print ``h9: warning: ...`` to stderr and go into JSON
output (and a sweep's campbell.json) under ``"warnings"``.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import math
import re
import sys
import threading
import time
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn

from threadpoolctl import threadpool_limits

from h9 import __version__, config
from h9.analysis import ANALYSES, FRAMES
from h9.analysis.errors import AnalysisWarning, NotApplicable
from h9.build import METHODS
from h9.linear import NotFinite
from h9.modes import LABEL_RULES

DEFAULTS = {"method": "fem", "analysis": "frozen", "labels": "paper"}
"""Defaults of the run options that a study file may also set."""

DEFAULT_MODES_LARGE = 60
"""Modes reported by default for systems of more than 600 DOFs (the helicopter); smaller ones: all."""


MAX_FRAMES = 360
"""Most frames of a mode-shape animation (one per degree of the vibration cycle)."""


class UsageError(Exception):
    """Bad command-line input; reported as one line, exit code 2."""


SHOWN_WARNINGS: tuple[type[Warning], ...] = (config.PlausibilityWarning, AnalysisWarning)
"""The warnings the CLI reports as ``h9: warning: ...`` (others keep Python's default display)."""

_WARNINGS: list[str] = []
"""The shown warnings of the running command, in order, each once (:func:`main` resets them)."""


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """``warnings.showwarning`` of the CLI: SHOWN_WARNINGS once each as ``h9: warning: ...`` on stderr."""
    if not issubclass(category, SHOWN_WARNINGS):
        _default_show_warning(message, category, filename, lineno, file, line)
    elif str(message) not in _WARNINGS:
        _WARNINGS.append(str(message))
        print(f"h9: warning: {message}", file=sys.stderr)


_default_show_warning = warnings.showwarning


def with_warnings(doc: dict[str, Any]) -> dict[str, Any]:
    """A JSON document with the command's warnings so far added under ``"warnings"``."""
    return {**doc, "warnings": list(_WARNINGS)}


STEP_NOTE_S = 3.0
"""A step of a command running longer than this (s) says so on stderr (a log file shows what runs)."""


@contextlib.contextmanager
def _step(text: str, start: float) -> Iterator[None]:
    """Run a step; if it takes over :data:`STEP_NOTE_S`, print ``text ... [T s]`` then and ``text: done
    [T s]`` at its end (T since ``start``, s). Fast steps and errors print nothing more than the error."""
    fired: list[bool] = []

    def note() -> None:
        fired.append(True)
        print(f"{text} ... [{time.perf_counter() - start:.0f} s]", file=sys.stderr, flush=True)

    timer = threading.Timer(STEP_NOTE_S, note)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
    if fired:
        print(f"{text}: done [{time.perf_counter() - start:.0f} s]", file=sys.stderr, flush=True)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message}")


def _add_model_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help=f"model TOML file, or a bundled model name ({', '.join(config.bundled_models())})")
    _add_method_analysis(p)
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a configuration value, e.g. rotor.pitch_deg=15 (VALUE in TOML syntax)")


def _add_method_analysis(p: argparse.ArgumentParser) -> None:
    p.add_argument("--method", choices=METHODS, default=DEFAULTS["method"],
                   help="model side: fem (numpy, default), mbs (Exudyn, rigid-segment blades) or fembs (Exudyn, "
                        "modally reduced flexible blades)")
    p.add_argument("--analysis", choices=ANALYSES, default=DEFAULTS["analysis"],
                   help="frozen (the paper's, default), mbc (multiblade coordinates) or floquet")


def _out_dir(text: str) -> Path:
    """The output directory ``text``, created now (before any computing), or a UsageError naming --out."""
    path = Path(text)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise UsageError(f"--out {text}: cannot create the directory ({err.strerror or err})") from None
    return path


def _speed_hz(text: str) -> float:
    """argparse type of a rotor speed: a finite number >= 0 (Hz)."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0 Hz, got {text!r}")
    return value


def _model_speed(args: argparse.Namespace) -> float:
    """``--speed`` (Hz) if given, else the model file's own: a BModes ``.bmi`` file's rot_rpm * rpm_mult, else 0."""
    if args.speed is not None:
        return args.speed
    path = config.resolve_model(args.model)
    if path.suffix.lower() == ".bmi":
        from h9.bmodes import bmi_model

        return bmi_model(path)[1]
    return 0.0


def _positive_hz(text: str) -> float:
    """argparse type of a frequency limit: a finite number > 0 (Hz)."""
    try:
        value = _speed_hz(text)
    except argparse.ArgumentTypeError:
        value = 0.0
    if value == 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0 Hz, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    """argparse type of a count: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def _add_label_rule(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--labels", choices=LABEL_RULES, default=DEFAULTS["labels"],
                   help=f"{what}: the paper's (largest energy share, default) or conserved (family counts of "
                        "a veering pair kept, as mode tracking names tracks)")


def _add_blade_modes(p: argparse.ArgumentParser) -> None:
    p.add_argument("--blade-modes", dest="blade_modes", type=_positive_int, default=None, metavar="R",
                   help="reduce every blade to its R lowest hub-fixed complex modes first (makes --analysis "
                        "floquet practical on the H9: R = 4 to 10)")


# --------------------------------------------------------------------------------------------------
# h9 modes
# --------------------------------------------------------------------------------------------------


def _cmd_modes(args: argparse.Namespace) -> int:
    from h9.analysis import analyse
    from h9.build import linear_system
    from h9.compare import fixed, signed

    if args.n is not None and args.n < 1:
        raise UsageError(f"--n must be a positive integer, got {args.n}")
    if args.frame != "fixed" and args.analysis == "frozen":
        raise UsageError(f"--frame {args.frame}: only with --analysis mbc or floquet (the frozen analysis has "
                         "one frame: blades relative to the hub, fuselage and suspension inertial)")
    cfg = config.load(args.model, config.parse_overrides(args.set))
    args.speed = _model_speed(args)
    config.check_speeds(cfg, [args.speed])  # plausibility (issue 13): error or h9: warning
    system = linear_system(cfg, args.speed, args.method)
    if args.blade_modes is not None:
        from h9.analysis.reduction import reduce

        system = reduce(system, args.blade_modes)
    if args.n is not None and args.n > system.n_dof:
        raise UsageError(f"--n {args.n}: the model has {system.n_dof} DOFs, so at most {system.n_dof} modes")
    n_modes = args.n if args.n is not None else (DEFAULT_MODES_LARGE if system.n_dof > 600 else None)
    modes = analyse(system, args.analysis, n_modes=n_modes, frame=args.frame)
    records = modes.with_labels(args.labels).records()
    aero = system.meta.get("aero")  # blade aerodynamics ([aero]): Lock number and hover trim
    if args.format == "json":
        doc = {"model": cfg.name, "method": args.method, "analysis": args.analysis,
               "speed_hz": args.speed, **({"aero": aero} if aero else {}), "modes": records}
        print(json.dumps(with_warnings(doc), indent=1))
    elif args.format == "csv":
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(records[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(records)
        print(buf.getvalue(), end="")
    else:
        print(f"{cfg.name}: method {args.method}, analysis {args.analysis}, main rotor {args.speed:g} Hz")
        if aero:
            print(f"aero: Lock number {aero['lock_number']:.4g}; hover trim C_T {aero['thrust_coefficient']:.5f}, "
                  f"lambda {aero['inflow_ratio']:.5f} ({aero['inflow']}), thrust {aero['thrust_n'] / 1e3:.1f} kN"
                  + (f", coning {aero['coning_deg']:.3f} deg" if "coning_deg" in aero else ""))
        print(f"{'mode':>5} {'label':>7} {'frequency [Hz]':>15} {'damping [-]':>12} {'Re lambda [1/s]':>16}")
        for r in records:
            print(f"{r['index']:5d} {r['label']:>7} {r['frequency_hz']:15.4f} {fixed(r['damping_ratio'], 5):>12} "
                  f"{signed(r['real_per_s'], 5):>16}")
    return 0


# --------------------------------------------------------------------------------------------------
# h9 compare
# --------------------------------------------------------------------------------------------------


def _cmd_compare(args: argparse.Namespace) -> int:
    from h9.compare import compare_table

    if args.analysis != "frozen":
        raise UsageError(f"--analysis {args.analysis}: the paper's tables are frozen-time results, so h9 compare "
                         f"runs the frozen analysis only (exact modes: h9 modes MODEL --analysis {args.analysis})")
    number = int(args.table.removeprefix("table"))
    comp = compare_table(number, args.method)
    if args.format == "csv":
        rows = comp.rows()
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        print(buf.getvalue(), end="")
    else:
        print(comp.markdown(), end="")
    return 0


# --------------------------------------------------------------------------------------------------
# h9 flap
# --------------------------------------------------------------------------------------------------


def _cmd_flap(args: argparse.Namespace) -> int:
    from h9.flap.api import from_arguments

    if args.set and not args.model:
        raise UsageError("--set: only with --model (the report's uniform blade has no model file)")
    cfg = config.load(args.model, config.parse_overrides(args.set)) if args.model else None
    try:
        res = from_arguments(args.mu, args.P, args.gamma, args.theta_q, model=cfg, speed_hz=args.speed,
                             n_modes=args.modes, n_harmonics=args.harmonics, alpha_c=args.alpha_c)
    except ValueError as err:  # from_arguments' messages start with the argument ("--mu: ...")
        raise UsageError(str(err)) from None
    if args.out is None:
        print(res.to_json() if args.format == "json" else res.to_csv(), end="\n" if args.format == "json" else "")
        return 0
    for path in res.write(_out_dir(args.out)):
        print(path)
    return 0


# --------------------------------------------------------------------------------------------------
# h9 campbell, h9 mode-shape
# --------------------------------------------------------------------------------------------------


def _cmd_campbell(args: argparse.Namespace) -> int:
    from h9 import sweep

    if args.jobs < 1 or (args.n is not None and args.n < 1):
        raise UsageError("--jobs and --n must be positive integers")
    study = sweep.study_or_none(args.model)
    if study is not None:
        cfg, speeds, cases, opts = config.load(study.model), study.speeds_hz, study.cases, _study_options(args, study)
        for case in cases:  # validate every case before the sweep starts; errors name the study file
            try:
                cfg.replace(**case.overrides)
            except config.ConfigError as err:
                raise config.ConfigError(f"{err.key}: {err.detail}" if err.key else err.detail, file=args.model,
                                         key=f"case {case.name!r}") from None
    else:
        cfg = config.load(args.model)
        if args.speeds is None:
            raise UsageError("--speeds START:STOP:STEP is required (or give a study file)")
        speeds = sweep.parse_speeds(args.speeds)
        cases, opts = sweep.grid(sweep.parse_sets(args.set or [])), {"method": args.method, "analysis": args.analysis,
                                                               "labels": args.labels}
        for case in cases:  # validate every combination before the sweep starts
            cfg.replace(**case.overrides)
    for case in cases:  # plausibility (issue 13): error or h9: warning
        config.check_speeds(cfg.replace(**case.overrides), speeds, "--speeds", case.overrides)
    n_modes = args.n or opts.pop("n_modes", None) or (60 if cfg.kind == "helicopter" else 30)
    opts.pop("n_modes", None)
    out = _out_dir(args.out)
    scheduler = _scheduler(args.scheduler) if args.scheduler is not None else None
    try:
        fan = sweep.campbell(cfg, speeds, cases, n_modes=n_modes, jobs=args.jobs, scheduler=scheduler,
                             cache_dir=None if args.no_cache else out / ".h9cache", follow=args.follow,
                             progress=not args.quiet, blade_modes=args.blade_modes, **opts)
    except NotApplicable as err:  # the analysis does not apply (e.g. Floquet on the full H9)
        raise UsageError(f"--analysis {opts['analysis']}: {err}") from None
    finally:
        if scheduler is not None:
            scheduler.close()
    fan.meta["warnings"] = with_warnings({})["warnings"]  # plausibility and analysis warnings into campbell.json
    paths = [*sweep.write(fan, out), *sweep.write_pngs(fan, out, operating_hz=args.operating_speed, fmax=args.fmax)]
    p = fan.meta["points"]
    print(f"{len(speeds)} speeds x {len(cases)} case(s): {p['computed']} points computed, {p['cached']} from the "
          f"cache, {p['refinement']} refinement points, {sum(fan.meta['flagged'].values())} flagged steps, "
          f"{sum(fan.meta['veerings'].values())} veerings, {fan.meta['seconds']:.1f} s", file=sys.stderr)
    for path in [*paths, _write_bands(out, [case.name for case in cases])]:
        print(path)
    return 0


def _write_bands(out: Path, cases: list[str]) -> Path:
    """``bands.csv`` of ``out/campbell.csv`` (:mod:`h9.sweep.bands`); the summary goes to stderr, as stdout
    lists the written files."""
    from h9.sweep import bands

    found = bands.from_csv(out / "campbell.csv")
    print(bands.summary(found, cases), file=sys.stderr)
    return bands.write(found, out / bands.BANDS_FILE)


def _cmd_plot(args: argparse.Namespace) -> int:
    from h9.sweep import figures

    out = Path(args.dir)
    try:
        lines = figures.read(out)
    except FileNotFoundError as err:
        name = Path(err.filename or "").name
        hint = ("rerun h9 campbell with --out DIR: its points come from DIR/.h9cache" if name == figures.LINES_FILE
                else "not an output directory of h9 campbell")
        raise UsageError(f"{args.dir}: no {name} ({hint})") from None
    for path in [*figures.draw(lines, out, args.operating_speed, args.fmax),
                 _write_bands(out, [cl.case.name for cl in lines])]:
        print(path)
    return 0


def _add_fan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--operating-speed", type=_speed_hz, default=6.0, help="rotor speed marked in the fans (Hz)")
    p.add_argument("--fmax", type=_positive_hz, default=None, help="upper frequency limit of the fans (Hz)")


def _study_options(args: argparse.Namespace, study: Any) -> dict[str, Any]:
    """Run options of a study file, with the command line's where the file does not set them.

    The file's speeds and cases are its own: --speeds and --set are refused. An option given on the
    command line with a value other than its default must not contradict the file.
    """
    for flag, given in (("--speeds", args.speeds), ("--set", args.set)):
        if given:
            raise UsageError(f"{flag}: not with a study file ({args.model} sets speeds and cases)")
    opts = {key: getattr(args, key) for key in DEFAULTS}
    for key, value in study.options.items():
        if key in opts and opts[key] not in (DEFAULTS[key], value):
            raise UsageError(f"--{key} {opts[key]}: the study file {args.model} sets {key} = {value!r}")
        if key == "n_modes" and args.n is not None and args.n != value:
            raise UsageError(f"--n {args.n}: the study file {args.model} sets n_modes = {value}")
    return {**opts, **study.options}


def _scheduler(address: str) -> Any:
    """A dask.distributed Client connected to ``address``, or a UsageError naming --scheduler."""
    try:
        from distributed import Client
    except ImportError:
        raise UsageError("--scheduler needs dask.distributed: pip install -e \".[dist]\"") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, ValueError, TypeError) as err:
        raise UsageError(f"--scheduler {address!r}: cannot connect ({str(err).splitlines()[0]})") from None


def _cmd_mode_shape(args: argparse.Namespace) -> int:
    from h9.analysis import analyse
    from h9.build import linear_system
    from h9.plots import mode_shape_files

    if args.mode < 1:
        raise UsageError(f"--mode must be a positive integer, got {args.mode}")
    if not 2 <= args.frames <= MAX_FRAMES:
        raise UsageError(f"--frames must be 2 ... {MAX_FRAMES}, got {args.frames}")
    from h9.geometry import drawable

    out = _out_dir(args.out)
    start = time.perf_counter()
    cfg = config.load(args.model, config.parse_overrides(args.set))
    args.speed = _model_speed(args)
    config.check_speeds(cfg, [args.speed])
    with _step(f"mode-shape: building {cfg.name} ({args.method}, {args.speed:g} Hz)", start):
        system = linear_system(cfg, args.speed, args.method)
    if not drawable(system):
        raise UsageError(f"{args.model}: a {cfg.kind} model has no elastic blades to draw a mode shape of")
    n_modes = args.mode + 4 if system.n_dof > 600 else None
    with _step(f"mode-shape: analysing {system.n_dof} DOFs ({args.analysis})", start):
        modes = analyse(system, args.analysis, n_modes=n_modes, blade_modes=args.blade_modes)
    if args.mode > len(modes):
        raise UsageError(f"--mode {args.mode}: the model has {len(modes)} modes")
    with _step(f"mode-shape: drawing mode {args.mode} (PNG, GIF of {args.frames} frames, GLB)", start):
        paths = mode_shape_files(cfg, system, modes, args.mode - 1, out, frames=args.frames)
    for path in paths:
        print(path)
    return 0


# --------------------------------------------------------------------------------------------------


_NEGATIVE_LIST = re.compile(r"^-(inf|\d|\.\d)")
"""Arguments that argparse must read as values (negative numbers and lists), not as options."""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="h9", description="Structural dynamics of a free-flying helicopter (H9).")
    parser.add_argument("--version", action="version", version=f"h9 {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("modes", help="eigenfrequencies, damping and labels at one rotor speed")
    _add_model_options(p)
    p.add_argument("--frame", choices=FRAMES, default="fixed",
                   help="mbc/floquet frequencies in the fixed frame, or blade modes shifted into the rotating one")
    p.add_argument("--speed", type=_speed_hz, default=None,
                   help="main-rotor speed n in Hz (default: a .bmi file's rot_rpm x rpm_mult, else 0)")
    p.add_argument("--n", type=int, default=None,
                   help="number of lowest modes (default: all; 60 for models over 600 DOFs)")
    p.add_argument("--format", choices=("table", "json", "csv"), default="table", help="output (default table)")
    _add_label_rule(p, "mode labels")
    _add_blade_modes(p)
    p.set_defaults(func=_cmd_modes)

    from h9.reference.paper import TABLES

    p = sub.add_parser("compare", help="h9 beside one of the paper's tables (differences in %%, summary)")
    p.add_argument("table", choices=[f"table{n}" for n in TABLES])
    p.add_argument("--method", choices=METHODS, default=DEFAULTS["method"],
                   help="model side: fem (numpy, default), mbs (Exudyn, rigid-segment blades) or fembs (Exudyn, "
                        "modally reduced flexible blades)")
    p.add_argument("--analysis", choices=ANALYSES, default="frozen",
                   help="frozen only (the default): the paper's tables are frozen-time results")
    p.add_argument("--format", choices=("markdown", "csv"), default="markdown", help="output (default markdown)")
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("campbell", help="Campbell and damping fans over rotor speed (and parameter cases)")
    _add_model_options(p)
    p.add_argument("--speeds", help="rotor speeds in Hz: START:STOP:STEP (STOP included) or a comma list")
    p.add_argument("--n", type=int, default=None, help="modes tracked (default 30; 60 for the helicopter)")
    p.add_argument("--jobs", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--scheduler", default=None,
                   help="dask.distributed scheduler ADDRESS (instead of --jobs; needs the dist extra)")
    p.add_argument("--out", default="campbell",
                   help="output directory (campbell.csv, campbell.json, fan_lines.csv, bands.csv, PNGs; "
                        "default ./campbell)")
    p.add_argument("--no-cache", action="store_true", help="do not read or write OUT/.h9cache")
    p.add_argument("--follow", choices=("label", "shape"), default="label",
                   help="a track keeps one label, handed over between branches at veerings (label, default), "
                        "or is one continuous eigenvalue branch (shape)")
    _add_fan_options(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_label_rule(p, "the label column")
    _add_blade_modes(p)
    p._negative_number_matcher = _NEGATIVE_LIST  # "--speeds -1:1:0.5" is a (bad) value, not an option
    p.set_defaults(func=_cmd_campbell)

    p = sub.add_parser("plot", help="redraw the fans and bands.csv of a finished h9 campbell (no model, no sweep)")
    p.add_argument("dir", metavar="DIR", help="output directory of h9 campbell (campbell.json, fan_lines.csv)")
    _add_fan_options(p)
    p.set_defaults(func=_cmd_plot)

    p = sub.add_parser("mode-shape", help="PNG, animated GIF and GLB of one mode shape")
    _add_model_options(p)
    p.add_argument("--speed", type=_speed_hz, default=None,
                   help="main-rotor speed n in Hz (default: a .bmi file's rot_rpm x rpm_mult, else 0)")
    p.add_argument("--mode", type=int, required=True, help="mode number K (1 = lowest, as in h9 modes)")
    p.add_argument("--out", default="mode_shape", help="output directory (default ./mode_shape)")
    p.add_argument("--frames", type=int, default=24, help=f"frames of the animation (default 24, at most {MAX_FRAMES})")
    _add_blade_modes(p)
    p.set_defaults(func=_cmd_mode_shape)

    p = sub.add_parser("flap", help="flap-response derivatives (NASA TN D-7856 harmonic balance)")
    p.add_argument("--P", help="flap frequencies per rev: LIST (a,b,c or START:STOP:STEP), inf allowed")
    p.add_argument("--gamma", help="Lock numbers: LIST (with --model: one value, default from the blade)")
    p.add_argument("--mu", required=True, help="advance ratios: LIST")
    p.add_argument("--theta-q", dest="theta_q", default=None,
                   help="pitch-flap coupling of mode 1: LIST (-inf allowed; default 0; not with --model)")
    p.add_argument("--modes", type=int, default=2, help="elastic flap modes J (default 2)")
    p.add_argument("--harmonics", type=int, default=3, help="harmonics N (default 3)")
    p.add_argument("--alpha-c", dest="alpha_c", choices=("report", "uniform"), default="report",
                   help="alpha_c forcing: report (reproduces Appendix C) or uniform (inflow -mu alpha_c, Table 1)")
    p.add_argument("--model", help="instead of the report's uniform blade: the blade of this model file, own modes")
    p.add_argument("--speed", type=_speed_hz, default=None, help="main-rotor speed in Hz (with --model)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a model value (with --model)")
    p.add_argument("--format", choices=("json", "csv"), default="json",
                   help="what is printed (without --out; default json)")
    p.add_argument("--out", help="write flap.json, flap.csv and the figure flap.png into this directory instead")
    p._negative_number_matcher = _NEGATIVE_LIST  # LIST values such as -inf or -1.1:0.8:0.1
    p.set_defaults(func=_cmd_flap)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``h9`` console script; returns the exit code."""
    parser = build_parser()
    _WARNINGS.clear()
    try:
        args, extra = parser.parse_known_args(argv)
        if extra:  # argparse would name the top-level parser ("h9"), not the subcommand
            raise UsageError(f"h9 {args.command}: unrecognized arguments: {' '.join(extra)}")
        with threadpool_limits(1, user_api="blas"), warnings.catch_warnings():  # BLAS: processes parallelise
            for category in SHOWN_WARNINGS:  # once each per command: _show_warning
                warnings.simplefilter("always", category)
            warnings.showwarning = _show_warning
            return args.func(args)
    except (UsageError, config.ConfigError) as err:
        print(f"h9: error: {err}", file=sys.stderr)
        return 2
    except NotFinite as err:  # physically impossible data that passed the configuration checks
        print(f"h9: error: {getattr(args, 'model', 'the model')}: {err}", file=sys.stderr)
        return 2
    except NotApplicable as err:  # the analysis does not apply to this model (e.g. MBC on one blade)
        print(f"h9: error: --analysis {getattr(args, 'analysis', '')}: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("h9: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

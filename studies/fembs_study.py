"""FEMBS study: mode-count convergence, the paper's tables, what the paper's FEMBS column neglected, the
interface choice and the cost of one point. Writes results/fembs/*.md and *.csv.

    OPENBLAS_NUM_THREADS=1 python studies/fembs_study.py [--only convergence|tables|paper|interface|timing]
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from h9 import config
from h9.analysis import analyse
from h9.build import linear_system
from h9.canonical import ZERO_RAD_S
from h9.compare import JUDGED_MODES, Comparison, signed
from h9.linear import Dofs
from h9.modes import solve
from h9.reference.paper import TABLES, paper_table
from h9.structure import sections
from h9.structure.assembly import rotor_blade

OUT = Path(__file__).resolve().parents[1] / "results" / "fembs"
MODES = 40
"""blade.n_modes of the tables (chosen by the convergence table)."""
COUNTS = (10, 20, 40, 80, 120)
KAPPA = 5.0 / 6.0
"""Timoshenko shear coefficient of a rectangle."""


def write_csv(name: str, rows: list[dict]) -> None:
    with open(OUT / name, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def table_config(number: int, **extra) -> tuple[config.ModelConfig, float]:
    model, speed, over, _ = TABLES[number]
    return config.load(model, {**over, **extra}), speed


def max_rel(f: np.ndarray, ref: np.ndarray, band: np.ndarray) -> float:
    """Largest |f / ref - 1| over the band (modes in frequency order); inf if ``f`` lacks modes of the band."""
    if len(f) < np.flatnonzero(band).max() + 1:
        return math.inf
    n = min(len(f), len(band))
    return float(np.max(np.abs(f[:n][band[:n]] / ref[:n][band[:n]] - 1.0)))


# ---- convergence ---------------------------------------------------------------------------------


def labels_agree(md, ref, band: np.ndarray) -> bool:
    """Whether the modes of the band have the reference's labels (False if some are missing)."""
    n = np.flatnonzero(band).max() + 1
    return len(md.labels) >= n and md.labels[:n] == ref.labels[:n]


def convergence() -> None:
    """Max |f_FEMBS / f_FEM - 1| against blade.n_modes on Tables 3-5's blades and the H9 at 6 Hz."""
    rows = []
    cases = [(f"table{t}", *table_config(t), "frozen", 100.0) for t in (3, 4, 5)]
    cases.append(("h9 6 Hz mbc", config.load("h9"), 6.0, "mbc", 60.0))
    for name, cfg, speed, analysis, top in cases:
        ref = analyse(linear_system(cfg, speed, "fem"), analysis, n_modes=70)
        band = (ref.frequency_hz >= (1.0 if cfg.kind == "helicopter" else 1e-6)) & (ref.frequency_hz <= top)
        wide = (ref.frequency_hz > 1e-6) & (ref.frequency_hz <= 240.0)
        for n in COUNTS:
            c = cfg.replace(**{"blade.n_modes": n})
            t0 = time.process_time()
            system = linear_system(c, speed, "fembs")
            seconds = time.process_time() - t0
            md = analyse(system, analysis, n_modes=70)
            f = md.frequency_hz
            rows.append({"case": name, "n_modes": n, "coordinates_per_blade": system.meta["n_modal"],
                         "n_dof": system.n_dof, "band_hz": f"{band.sum()} modes up to {top:g} Hz",
                         "max_rel_band": max_rel(f, ref.frequency_hz, band),
                         "max_rel_240hz": max_rel(f, ref.frequency_hz, wide) if cfg.kind == "blade" else "",
                         "labels_equal": labels_agree(md, ref, band), "build_cpu_s": round(seconds, 2)})
            print(rows[-1])
    write_csv("convergence.csv", rows)
    lines = ["# FEMBS mode-count convergence towards the FEM side (same elements)", "",
             "Max |f_FEMBS / f_FEM - 1| over the band: Tables 3-5's blades (modes up to 100 Hz; and the tables' "
             "range, up to 240 Hz) and the H9 at 6 Hz (MBC, modes 1-60 Hz). `n_modes`: cantilever modes of the "
             "blade's outer piece; `coordinates`: their family parts (docs/fembs.md). CPU seconds of build and "
             "linearization (one thread).", "",
             "| case | n_modes | coordinates | DOFs | max rel, band | max rel, <= 240 Hz | band labels = FEM | CPU s |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        wide = f"{r['max_rel_240hz']:.2e}" if r["max_rel_240hz"] != "" else ""
        lines.append(f"| {r['case']} ({r['band_hz']}) | {r['n_modes']} | {r['coordinates_per_blade']} | {r['n_dof']} "
                     f"| {r['max_rel_band']:.2e} | {wide} | {r['labels_equal']} | {r['build_cpu_s']} |")
    (OUT / "convergence.md").write_text("\n".join(lines) + "\n")


# ---- the paper's tables --------------------------------------------------------------------------


def tables() -> None:
    """h9 FEMBS (MODES modes) beside GYRBLAD, SIMPACK and the paper's NASTRAN-SIMPACK FEMBS (Tables 3-8)."""
    summary = ["# h9 FEMBS beside the paper's tables", "",
               f"`blade.n_modes = {MODES}`, frozen analysis (as the paper's). Per table the judged modes of "
               "`h9.compare.JUDGED_MODES`; max |diff| in % to GYRBLAD (FEM) and to the paper's FEMBS column, and "
               "the paper's own FEMBS against GYRBLAD.", "",
               "| table | modes | h9 FEMBS vs GYRBLAD, max % (rms) | paper FEMBS vs GYRBLAD, max % (rms) | "
               "h9 FEM vs GYRBLAD, max % |", "|---|---|---|---|---|"]
    for number in sorted(TABLES):
        cfg, speed = table_config(number, **{"blade.n_modes": MODES})
        paper = paper_table(number)
        comparisons = {}
        for method in ("fem", "fembs"):
            modes = analyse(linear_system(cfg, speed, method), "frozen", n_modes=len(paper))
            comparisons[method] = Comparison(number, method, TABLES[number][3], paper, modes.take(slice(0, len(paper))))
        comp = comparisons["fembs"]
        (OUT / f"table{number}.md").write_text(comp.markdown())
        first, last, _ = JUDGED_MODES[number]
        idx = [i for i in range(first - 1, last) if paper[i].freq_hz["fem"] > 0]
        own = np.array([100 * (paper[i].freq_hz["fembs"] / paper[i].freq_hz["fem"] - 1) for i in idx])
        s, f = comp.summary("fem"), comparisons["fem"].summary("fem")
        summary.append(f"| {number} | {first}-{last} | {s.max_abs_pct:.4f} ({s.rms_pct:.4f}) | "
                       f"{np.max(np.abs(own)):.4f} ({math.sqrt(float(np.mean(own**2))):.4f}) | {f.max_abs_pct:.4f} |")
        print(summary[-1])
    (OUT / "tables.md").write_text("\n".join(summary) + "\n")


# ---- what the paper's FEMBS column neglected -----------------------------------------------------


@contextmanager
def without_trapeze():
    """The FE elements without the trapeze term N (Iyy + Izz) / A phi'^2 (the tension's torsional stiffness)."""
    saved = sections.Section.trapeze_ratio_m2
    sections.Section.trapeze_ratio_m2 = property(lambda self: 0.0)
    try:
        yield
    finally:
        sections.Section.trapeze_ratio_m2 = saved


def shear_stiffness(cfg: config.ModelConfig) -> np.ndarray:
    """First-order Timoshenko correction (reduced FE DOFs): -sum_e h V^T (kappa G A)^-1 V with the elements'
    shear force V = EI (v''', w''') of the Hermite deflection (v' = rz, w' = -ry), kappa = 5/6."""
    bm = rotor_blade(cfg)
    blade, x, cx = cfg.blade, bm.node_x, bm.copy_x
    K = np.zeros((len(cx) * 6, len(cx) * 6))
    for a, b in zip(x[:-1], x[1:]):
        h = b - a
        left = int(np.flatnonzero(np.isclose(cx, a))[-1])
        right = int(np.flatnonzero(np.isclose(cx, b))[0])
        sec = sections.section_at(blade, cfg.rotor.pitch_deg, 0.5 * (a + b))
        B = np.zeros((2, 12))  # v''' and w''' of the element
        B[0, [1, 5, 7, 11]] = [12 / h**3, 6 / h**2, -12 / h**3, 6 / h**2]
        B[1, [2, 4, 8, 10]] = [12 / h**3, -6 / h**2, -12 / h**3, -6 / h**2]
        EI = np.array([[sec.EIzz, sec.EIyz], [sec.EIyz, sec.EIyy]])
        V = EI @ B
        ga = KAPPA * blade.shear_modulus_pa * blade.area_m2 * (sec.EA / (blade.youngs_modulus_pa * blade.area_m2))
        idx = np.r_[6 * left: 6 * left + 6, 6 * right: 6 * right + 6]
        K[np.ix_(idx, idx)] -= h * V.T @ V / ga
    return bm.T.T @ K @ bm.T


def shifted_frequencies(cfg: config.ModelConfig, speed: float, dK: np.ndarray, n: int) -> np.ndarray:
    """FEM frequencies (Hz) moved to first order by the stiffness dK on the blade DOFs (one blade)."""
    system = linear_system(cfg, speed, "fem")
    lam, vec = np.linalg.eig(system.state_matrix())
    keep = lam.imag > ZERO_RAD_S  # not the free hinges' zero modes
    lam, x = lam[keep], vec[: system.n_dof, keep]
    order = np.argsort(lam.imag)[:n]
    lam, x = lam[order], x[:, order]
    num = np.einsum("ij,ij->j", x.conj(), dK @ x)
    den = np.einsum("ij,ij->j", x.conj(), 2 * lam * (system.M @ x) + system.D @ x)
    return (lam - num / den).imag / (2 * math.pi)


def first(f: np.ndarray, n: int, drop_zero: bool) -> np.ndarray:
    """The first ``n`` frequencies, those at 0 Hz left out if ``drop_zero``."""
    return (f[f > 1e-6] if drop_zero else f)[:n]


def paper_fembs() -> None:
    """The paper's FEMBS deviations from GYRBLAD (Tables 3-5) beside what neglecting things does to h9's FEM."""
    rows = []
    lines = ["# What the paper's FEMBS column must have neglected", "",
             "Deviation from GYRBLAD in % of: the paper's NASTRAN-SIMPACK FEMBS; h9 FEMBS (40 modes); h9 without "
             "geometric stiffening (`blade.geometric_stiffening = false`; 0 Hz = diverged, a real eigenvalue); "
             "and three changes of the FE model (FEMBS = FEM to < 1e-4 here, so the FEM side stands for a FEMBS "
             "built from it): the exact tension N(x) instead of GYRBLAD's element-midpoint one, no trapeze term "
             "(tension's torsional stiffness N (Iyy + Izz) / A), and the first-order Timoshenko shear flexibility "
             "(kappa = 5/6). Modes in the paper's order (frequency order of each model).", ""]
    for number in (3, 4, 5):
        cfg, speed = table_config(number, **{"blade.n_modes": MODES})
        paper = paper_table(number)
        n = len(paper)
        gyr = np.array([p.freq_hz["fem"] for p in paper])

        moving = gyr > 0
        drop = not moving.all()  # Table 3 lists the free hinges at 0 Hz: compare the moving modes

        def freqs(c, method="fem", speed=speed, n=n, drop=drop):
            return first(solve(linear_system(c, speed, method)).frequency_hz, n, drop)

        variants = {"h9 FEMBS": freqs(cfg, "fembs"),
                    "no stiffening": freqs(cfg.replace(**{"blade.geometric_stiffening": False}), "fembs"),
                    "exact tension": freqs(cfg.replace(**{"blade.tension": "exact"}))}
        with without_trapeze():
            variants["no trapeze"] = freqs(cfg)
        variants["shear"] = first(shifted_frequencies(cfg, speed, shear_stiffness(cfg), n + 2), n, drop)
        lines += [f"## Table {number} ({TABLES[number][3]})", "",
                  "| mode | GYRBLAD Hz | paper FEMBS | " + " | ".join(variants) + " |",
                  "|---|---|---|" + "---|" * len(variants)]
        g = gyr[moving]
        for i, p in enumerate(np.array(paper)[moving]):
            cells = [p.mode, f"{g[i]:.4f}", signed(100 * (p.freq_hz["fembs"] / g[i] - 1), 3)]
            row = {"table": number, "mode": p.mode, "gyrblad_hz": g[i],
                   "paper_fembs_pct": 100 * (p.freq_hz["fembs"] / g[i] - 1)}
            for name, f in variants.items():
                d = 100 * (f[i] / g[i] - 1)
                cells.append(signed(d, 3))
                row[name.replace(" ", "_") + "_pct"] = d
            rows.append(row)
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        print(f"table {number} done")
    write_csv("paper_fembs.csv", rows)
    lines += fit(rows)
    (OUT / "paper_fembs.md").write_text("\n".join(lines) + "\n")


def fit(rows: list[dict]) -> list[str]:
    """Least-squares weights of the candidate changes that best reproduce the paper's FEMBS deviations."""
    names = ("exact_tension_pct", "no_trapeze_pct", "shear_pct")
    y = np.array([r["paper_fembs_pct"] for r in rows])
    X = np.array([[r[n] for n in names] for r in rows])
    out = ["## Fit", "", "paper FEMBS deviation ~ sum of weight x candidate deviation, least squares over the "
           f"{len(rows)} modes of Tables 3-5:", "", "| candidates | weights | rms left, % (paper's own: "
           f"{math.sqrt(float(np.mean(y**2))):.3f}) | max left, % |", "|---|---|---|---|"]
    for cols in ((2,), (1,), (1, 2), (0, 1, 2)):
        w, *_ = np.linalg.lstsq(X[:, cols], y, rcond=None)
        r = y - X[:, cols] @ w
        label = " + ".join(names[c].removesuffix("_pct").replace("_", " ") for c in cols)
        out.append(f"| {label} | {', '.join(f'{v:.3f}' for v in w)} | {math.sqrt(float(np.mean(r**2))):.3f} | "
                   f"{np.max(np.abs(r)):.3f} |")
    return out


# ---- the interface -------------------------------------------------------------------------------


def interface() -> None:
    """Rigid blade root (x < 0.5 m, the hinges' pieces) instead of the exact Craig-Bampton pieces: the FE
    blade projected on rigid root pieces (every other FE DOF kept), against the FE blade."""
    lines = ["# The blade root as rigid bodies", "",
             "The FE blade with the pieces inboard of the lag hinge (0-0.25 m, 0.25-0.5 m, stiffness x100) "
             "rigid: nodes 0.25 m fixed, 0.5 m moving with the flap hinge only, every other DOF kept. "
             "Relative change of the first 14 frequencies:", ""]
    for number in (3, 4):
        cfg, speed = table_config(number)
        bm = rotor_blade(cfg)
        M, D, K = bm.at(2 * math.pi * speed)
        names, x = bm.dofs.labels, bm.dofs.position_m
        keep = [i for i, lab in enumerate(names) if lab.startswith("n") and x[i] > 0.5 + 1e-9]
        Q = np.zeros((len(names), len(keep) + 2))
        Q[keep, np.arange(len(keep))] = 1.0
        Q[names.index("flap_hinge"), -2] = Q[names.index("lag_hinge"), -1] = 1.0
        d3 = math.radians(cfg.rotor.delta3_deg)
        axis = np.array([math.sin(d3), math.cos(d3), 0.0])
        field = np.concatenate([np.cross(axis, [0.25, 0.0, 0.0]), axis])
        for d, value in zip(("u", "v", "w", "rx", "ry", "rz"), field):
            Q[names.index(f"n2.{d}"), -2] = value
        system = linear_system(cfg, speed, "fem")
        n = Q.shape[1]
        rigid = system.with_matrices(Q.T @ M @ Q, Q.T @ D @ Q, Q.T @ K @ Q,
                                     dofs=Dofs.blade([f"q{i}" for i in range(n)], ["F"] * n, np.zeros(n)))
        f0, f1 = (first(solve(s).frequency_hz, 14, True) for s in (system, rigid))
        rel = f1 / f0 - 1
        lines.append(f"* Table {number}: " + ", ".join(f"{100 * r:+.4f} %" for r in rel))
    (OUT / "interface.md").write_text("\n".join(lines) + "\n")


# ---- cost of one point ---------------------------------------------------------------------------


def timing(repeat: int = 3) -> None:
    """CPU seconds of one H9 point at 6 Hz (build and linearize; 60 modes), MBS and FEMBS, best of ``repeat``."""
    lines = ["# One H9 point at 6 Hz: CPU seconds (best of 3, one BLAS thread)", "",
             "| method | n_modes | DOFs | build + linearize | 60 modes | total |", "|---|---|---|---|---|---|"]
    for method, n in (("mbs", None), ("fembs", 20), ("fembs", MODES), ("fembs", 80)):
        cfg = config.load("h9", {} if n is None else {"blade.n_modes": n})
        best = [math.inf, math.inf]
        for _ in range(repeat):
            t0 = time.process_time()
            system = linear_system(cfg, 6.0, method)
            t1 = time.process_time()
            solve(system, 60)
            t2 = time.process_time()
            best = [min(best[0], t1 - t0), min(best[1], t2 - t1)]
        lines.append(f"| {method} | {n or ''} | {system.n_dof} | {best[0]:.2f} | {best[1]:.2f} | {sum(best):.2f} |")
        print(lines[-1])
    (OUT / "timing.md").write_text("\n".join(lines) + "\n")


STEPS = {"convergence": convergence, "tables": tables, "paper": paper_fembs, "interface": interface,
         "timing": timing}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=sorted(STEPS), action="append")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    for name in args.only or STEPS:
        STEPS[name]()


if __name__ == "__main__":
    main()

"""Regenerate results/mbs/: the Exudyn model against the paper's Tables 3-5, 7, 8, the GYRBLAD/SIMPACK
disagreement of Table 8 and nominal vs deformed equilibrium (the timing of one H9 point: studies/bench_point.py).

Run: ``OPENBLAS_NUM_THREADS=1 python studies/mbs_tables.py`` (about 3 minutes on 2 cores).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import h9.mbs.tree as tree
from h9.compare import signed
from h9.config import load
from h9.mbs.assembly import linear_system
from h9.modes import solve
from h9.reference.paper import TABLES, paper_table

OUT = Path(__file__).resolve().parents[1] / "results" / "mbs"


def case(number: int, **overrides):
    name, speed, table_overrides, caption = TABLES[number]
    return load(name, {**table_overrides, **overrides}), speed, caption


def pct(a: float, b: float) -> str:
    return signed(100.0 * (a / b - 1.0), 3) if b > 0 else ""


def blade_table(number: int) -> str:
    cfg, speed, caption = case(number)
    modes = solve(linear_system(cfg, speed))
    rows = paper_table(number)
    ours = [(f, lab) for f, lab in zip(modes.frequency_hz, modes.labels) if f > 1e-3]
    lines = [f"# Table {number}: {caption}", "",
             f"h9 MBS: Exudyn kinematic tree, {cfg.blade.n_segments} segments, tension '{cfg.blade.tension}'.", "",
             "| mode | GYRBLAD Hz | SIMPACK Hz | SIMPACK % | h9 MBS Hz | h9 label | h9 % |",
             "|---|---|---|---|---|---|---|"]
    worst_100 = worst = 0.0
    k = 0
    for r in rows:
        g = r.freq_hz["fem"]
        if g == 0.0:
            lines.append(f"| {r.mode} | 0 | {r.freq_hz['mbs']:.4f} | | {modes.frequency_hz[k]:.4f} | "
                         f"{modes.labels[k]} | |")
            k += 1
            continue
        f, lab = ours.pop(0)
        e = abs(f / g - 1)
        worst = max(worst, e)
        worst_100 = max(worst_100, e) if g <= 100 else worst_100
        lines.append(f"| {r.mode} | {g:.4f} | {r.freq_hz['mbs']:.4f} | {pct(r.freq_hz['mbs'], g)} | "
                     f"{f:.4f} | {lab} | {pct(f, g)} |")
    lines += ["", f"Largest |difference| to GYRBLAD: {100 * worst_100:.3f} % up to 100 Hz (target 0.1 %), "
              f"{100 * worst:.3f} % over all modes (target 0.3 %; SIMPACK up to 0.37 %)."]
    return "\n".join(lines) + "\n"


def helicopter_table(number: int, modes, fem=None) -> tuple[str, np.ndarray]:
    cfg, speed, caption = case(number)
    rows = paper_table(number)
    n = len(rows)
    f, z = modes.frequency_hz[:n], modes.damping_ratio[:n]
    head = "| mode | GYRBLAD Hz | GYRBLAD damp | SIMPACK Hz | SIMPACK % | h9 MBS Hz | h9 damp | h9 label | h9 % |"
    sep = "|---|---|---|---|---|---|---|---|---|"
    if fem is not None:
        head += " h9 FEM Hz | FEM % |"
        sep += "---|---|"
    lines = [f"# Table {number}: {caption}", "",
             f"h9 MBS: Exudyn kinematic tree, {cfg.blade.n_segments} segments per blade, tension "
             f"'{cfg.blade.tension}', frozen linearization at blade-1 azimuth {cfg.rotor.azimuth_deg:g} deg.",
             "h9 FEM: the project's finite-element H9 (h9.structure) where available.", "", head, sep]
    rel = np.zeros(n)
    for i, r in enumerate(rows):
        g = r.freq_hz["fem"]
        rel[i] = f[i] / g - 1 if g > 0 else 0.0
        line = (f"| {r.mode} | {g:.4f} | {signed(r.damping['fem'])} | {r.freq_hz['mbs']:.4f} | "
                f"{pct(r.freq_hz['mbs'], g)} | {f[i]:.4f} | {signed(z[i])} | {modes.labels[i]} | {pct(f[i], g)} |")
        if fem is not None:
            line += f" {fem.frequency_hz[i]:.4f} | {pct(fem.frequency_hz[i], g)} |"
        lines.append(line)
    return "\n".join(lines) + "\n", rel


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for number in (3, 4, 5):
        (OUT / f"table{number}.md").write_text(blade_table(number))
        print(f"table {number} written")

    h9 = load("h9")
    try:
        from h9.structure.assembly import linear_system as fem_system

        fem7 = solve(fem_system(h9, 0.0), 60)
        fem8 = solve(fem_system(h9, 6.0), 60)
    except (ImportError, NotImplementedError, ValueError) as err:  # the FEM H9 may be missing
        print("no FEM H9:", err)
        fem7 = fem8 = None
    m7 = solve(linear_system(h9, 0.0), 60)
    text7, rel7 = helicopter_table(7, m7, fem7)
    text7 += (f"\nModes 17-49: max |diff| {100 * np.max(np.abs(rel7[16:49])):.3f} % (target 0.05 %); "
              f"all modes above 1 Hz: {100 * np.max(np.abs(rel7[16:])):.3f} % (target 0.2 %); "
              f"free-body modes 11-16: {100 * np.max(np.abs(rel7[10:16])):.3f} % (target 1 %).\n")
    (OUT / "table7.md").write_text(text7)
    m8 = solve(linear_system(h9, 6.0), 60)
    text8, rel8 = helicopter_table(8, m8, fem8)
    r = rel8[7:54]
    text8 += (f"\nModes 8-54: max |diff| {100 * np.max(np.abs(r)):.3f} % (target 0.2 %), rms "
              f"{100 * np.sqrt(np.mean(r**2)):.3f} % (target 0.06 %); pair 14/15 damping "
              f"{signed(m8.damping_ratio[13])} / {signed(m8.damping_ratio[14])} (GYRBLAD -0.0182 / +0.0182).\n")
    (OUT / "table8.md").write_text(text8)
    print("tables 7, 8 written")

    # Table 8's disputed modes: robustness of the frozen answer to every numerical choice.
    variants = {"64 segments, step 1e-5 (default)": m8}
    saved = tree.RELATIVE_EPSILON
    tree.RELATIVE_EPSILON = saved * 10.0
    variants["Jacobian step x10"] = solve(linear_system(h9, 6.0), 60)
    tree.RELATIVE_EPSILON = saved
    variants["32 segments"] = solve(linear_system(h9.replace(**{"blade.n_segments": 32}), 6.0), 60)
    variants["rotor turned 36 deg"] = solve(linear_system(h9.replace(**{"rotor.azimuth_deg": 36.0}), 6.0), 60)
    variants["exact tension"] = solve(linear_system(h9.replace(**{"blade.tension": "exact"}), 6.0), 60)
    variants["deformed steady state"] = solve(linear_system(h9, 6.0, equilibrium="deformed"), 60)
    if fem8 is not None:
        variants["h9 FEM (independent)"] = fem8
    rows = paper_table(8)
    disputed = [0, 1, 2, 3, 4, 5, 6, 19, 20, 21, 22, 29, 30, 31, 32]
    lines = ["# Table 8: where GYRBLAD and SIMPACK disagree", "",
             "Frequencies in Hz. Columns: the paper's GYRBLAD and SIMPACK values, then h9 variants.", "",
             "| mode | GYRBLAD | SIMPACK | " + " | ".join(variants) + " |",
             "|---|---|---|" + "---|" * len(variants)]
    for i in disputed:
        lines.append(f"| {i + 1} | {rows[i].freq_hz['fem']:.4f} | {rows[i].freq_hz['mbs']:.4f} | "
                     + " | ".join(f"{v.frequency_hz[i]:.4f}" for v in variants.values()) + " |")
    lines.append("")
    lines.append("Damping ratios of the same modes:")
    lines.append("")
    lines.append("| mode | GYRBLAD | SIMPACK | " + " | ".join(variants) + " |")
    lines.append("|---|---|---|" + "---|" * len(variants))
    for i in disputed:
        lines.append(f"| {i + 1} | {signed(rows[i].damping['fem'])} | {signed(rows[i].damping['mbs'])} | "
                     + " | ".join(f"{signed(v.damping_ratio[i])}" for v in variants.values()) + " |")
    (OUT / "table8_disputed_modes.md").write_text("\n".join(lines) + "\n")
    print("disputed modes written")

    # Nominal (undeformed) vs centrifugally deformed equilibrium.
    lines = ["# Nominal-force (undeformed) vs centrifugally deformed equilibrium", "",
             "Relative frequency change (deformed / nominal - 1) in %, first 30 non-zero modes.", ""]
    for label, cfg, speed in (("Table 4 blade", *case(4)[:2]), ("Table 5 blade", *case(5)[:2]),
                              ("Table 8 H9", h9, 6.0)):
        a = solve(linear_system(cfg, speed), 40)
        b = solve(linear_system(cfg, speed, equilibrium="deformed"), 40)
        keep = a.frequency_hz > 1.0
        d = 100 * (b.frequency_hz[keep] / a.frequency_hz[keep] - 1)[:30]
        lines.append(f"- {label}: max |change| {np.max(np.abs(d)):.4f} %, rms {np.sqrt(np.mean(d**2)):.4f} %; "
                     f"per mode: " + ", ".join(f"{signed(x)}" for x in d))
    (OUT / "equilibrium.md").write_text("\n".join(lines) + "\n")
    print("equilibrium written")



if __name__ == "__main__":
    main()

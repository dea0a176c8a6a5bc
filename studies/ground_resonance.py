"""Ground resonance of models/ground_resonance.toml: frozen vs exact (MBC, Floquet), bands, growth rate.

Writes to results/stability/:
  ground_resonance_bands.csv / .md   unstable bands of rotor speed (MBC, refined to 1e-6 rad/s,
                                     every edge confirmed by Floquet 0.05 rad/s either side)
  ground_resonance_fan.png           frequencies and max growth rate over rotor speed, three analyses
  ground_resonance_growth.md         nonlinear Exudyn simulation's growth rate against Re lambda

Run: .venv/bin/python studies/ground_resonance.py   (about 30 s)
"""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from h9 import config  # noqa: E402
from h9.analysis import analyse, stability  # noqa: E402
from h9.build import linear_system  # noqa: E402
from h9.mbs.ground_resonance_sim import growth_rate, simulate  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "stability"
SPEEDS_RAD_S = (1.0, 80.0, 0.25)
SIM_SPEED_HZ = 5.0


def bands(cfg: config.ModelConfig) -> list[dict]:
    def build(omega: float):
        return linear_system(cfg, omega / (2 * math.pi))

    exact = stability.growth_function(build, lambda s: analyse(s, "mbc").eigenvalues)
    floquet = stability.growth_function(build, lambda s: analyse(s, "floquet").eigenvalues)
    frozen = stability.growth_function(build, lambda s: analyse(s, "frozen").eigenvalues)
    rows = []
    for k, (lo, hi) in enumerate(stability.instability_bands(exact, *SPEEDS_RAD_S), start=1):
        confirmed = floquet(lo - 0.05) < 0 < floquet(lo + 0.05) and floquet(hi - 0.05) > 0 > floquet(hi + 0.05)
        peak = max(np.linspace(lo, hi, 41), key=exact)
        rows.append({"band": k, "start_rad_s": f"{lo:.4f}", "end_rad_s": f"{hi:.4f}",
                     "start_hz": f"{lo / 2 / math.pi:.5f}", "end_hz": f"{hi / 2 / math.pi:.5f}",
                     "peak_growth_1_s": f"{exact(peak):.4f}", "at_rad_s": f"{peak:.2f}",
                     "floquet_confirms_edges": confirmed})
    frozen_bands = stability.instability_bands(frozen, *SPEEDS_RAD_S)
    return rows, frozen_bands


def fan(cfg: config.ModelConfig, path: Path) -> None:
    omegas = np.arange(2.0, 60.0, 0.5)
    fig, (ax_f, ax_g) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    styles = {"frozen": ("tab:gray", "o", 9), "mbc": ("tab:blue", ".", 16), "floquet": ("tab:red", "x", 9)}
    for name, (color, marker, size) in styles.items():
        g = []
        for w in omegas:
            modes = analyse(linear_system(cfg, w / (2 * math.pi)), name)
            ax_f.scatter(np.full(len(modes), w), modes.frequency_hz * 2 * math.pi, s=size, c=color,
                         marker=marker, label=name if w == omegas[0] else None, linewidths=0.8)
            g.append(stability.growth_rate(modes.eigenvalues))
        ax_g.plot(omegas, g, color=color, marker=marker, ms=4, lw=1, label=name)
    ax_f.plot(omegas, omegas, "k:", lw=0.8, label="1/rev")
    ax_f.set_ylabel("frequency (rad/s)")
    ax_f.set_ylim(0, 70)
    ax_f.legend(loc="upper left")
    ax_f.set_title("Ground resonance, 5 blades, anisotropic support (fixed-frame frequencies)")
    ax_g.axhline(0.0, color="k", lw=0.8)
    ax_g.set_xlabel("rotor speed Omega (rad/s)")
    ax_g.set_ylabel("max Re lambda (1/s)")
    ax_g.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def growth_check(cfg: config.ModelConfig) -> str:
    modes = analyse(linear_system(cfg, SIM_SPEED_HZ), "floquet")
    lam = modes.eigenvalues[np.argmax(modes.eigenvalues.real)]
    lam_mbc = analyse(linear_system(cfg, SIM_SPEED_HZ), "mbc").eigenvalues
    lam_mbc = lam_mbc[np.argmax(lam_mbc.real)]
    q0 = np.zeros(2 + cfg.rotor.n_blades)
    q0[0] = 1e-7
    lines = [f"# Ground resonance: nonlinear simulation vs exact linear analysis at {SIM_SPEED_HZ} Hz "
             f"(Omega = {2 * math.pi * SIM_SPEED_HZ:.4f} rad/s)", "",
             "Exudyn KinematicTree (full nonlinear equations), generalized-alpha (spectral radius 0.9), "
             "start: hub x = 1e-7 m, everything else at rest; fit of "
             "e^{sigma t}(a cos wt + b sin wt) to the hub displacement for t > 3 s (other modes decayed).", "",
             f"Floquet: lambda = {lam.real:.6f} + {lam.imag:.6f} i;  MBC: {lam_mbc.real:.6f} + {lam_mbc.imag:.6f} i",
             "", "| step (s) | DOF | sigma (1/s) | rel. error vs Re lambda | w (rad/s) | rel. error vs Im lambda |",
             "|---|---|---|---|---|---|"]
    for step in (2e-3, 1e-3, 5e-4):
        traj = simulate(cfg, SIM_SPEED_HZ, q0, np.zeros_like(q0), end_time_s=8.0, step_s=step)
        late = traj.time_s > 3.0
        for d, label in ((0, "hub.x"), (1, "hub.y")):
            sigma, w = growth_rate(traj.time_s[late], traj.q[late, d])
            lines.append(f"| {step:g} | {label} | {sigma:.6f} | {sigma / lam.real - 1:+.2e} | {w:.6f} | "
                         f"{w / lam.imag - 1:+.2e} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    cfg = config.load(ROOT / "models" / "ground_resonance.toml")
    t0 = time.perf_counter()
    rows, frozen_bands = bands(cfg)
    with open(OUT / "ground_resonance_bands.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    md = ["# Ground-resonance instability bands (models/ground_resonance.toml)", "",
          "Exact analysis (MBC; Floquet agrees, see tests), rotor speed scanned "
          f"{SPEEDS_RAD_S[0]}..{SPEEDS_RAD_S[1]} rad/s every {SPEEDS_RAD_S[2]} rad/s, edges refined by Brent's "
          "method to 1e-6 rad/s; each edge is confirmed by Floquet 0.05 rad/s either side.", "",
          "| band | start (rad/s) | end (rad/s) | start (Hz) | end (Hz) | peak max Re lambda (1/s) | at (rad/s) "
          "| Floquet confirms |", "|---|---|---|---|---|---|---|---|"]
    md += [f"| {r['band']} | {r['start_rad_s']} | {r['end_rad_s']} | {r['start_hz']} | {r['end_hz']} | "
           f"{r['peak_growth_1_s']} | {r['at_rad_s']} | {r['floquet_confirms_edges']} |" for r in rows]
    md += ["", f"Frozen analysis (the paper's method) on the same grid: unstable bands {frozen_bands or 'none'}.", ""]
    (OUT / "ground_resonance_bands.md").write_text("\n".join(md))
    print("\n".join(md))
    fan(cfg, OUT / "ground_resonance_fan.png")
    text = growth_check(cfg)
    (OUT / "ground_resonance_growth.md").write_text(text)
    print(text)
    print(f"done in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()

"""h9 beside the paper's tables: run the table's configuration and match modes in frequency order.

The paper's tables are frozen-time results (the matrices at one instant), so h9 is run with the frozen
analysis; the exact ones (``mbc``, ``floquet``) answer another question (``docs/paper_readings.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from h9 import config
from h9.analysis import analyse
from h9.build import linear_system
from h9.modes import Modes
from h9.reference.paper import TABLES, TOOL_NAMES, TOOLS, PaperRow, paper_table


def signed(x: float, digits: int = 4) -> str:
    """``x`` with an explicit sign and ``digits`` decimals; values that round to zero print as +0.000...
    (so round-off of either sign does not churn the committed tables)."""
    return f"{round(float(x), digits) + 0.0:+.{digits}f}"


def fixed(x: float, digits: int = 4) -> str:
    """``x`` with ``digits`` decimals; values that round to zero print as 0.000... (never -0.000...)."""
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


JUDGED_MODES: dict[int, tuple[int, int, str]] = {
    3: (1, 21, "every mode"),
    4: (1, 21, "every mode"),
    5: (1, 21, "every mode"),
    7: (17, 49, "not 1-10, the hinges at 0 Hz, nor 11-16, the free-body modes (within 1 %), nor 50-54 "
                "(within 0.2 %)"),
    8: (8, 54, "not 1-5, on the 0.01-0.06 Hz free-body springs, nor 6-7, where GYRBLAD and SIMPACK "
               "differ by 2 % and h9 sides with SIMPACK"),
}
"""Per table the modes h9 is judged on, (first, last) 1-based and inclusive, and which are left out: the
ones tests/test_fem_blade.py, tests/test_fem_helicopter.py and tests/test_mbs_helicopter.py hold to their
tightest tolerance and the README quotes. Modes whose paper frequency is 0 have no relative difference
and are left out of the summary's numbers."""


@dataclass(frozen=True)
class ToolSummary:
    """h9 against one of the paper's tools over a table's judged modes (JUDGED_MODES)."""

    tool: str
    n_modes: int
    """judged modes with a paper frequency > 0 (the ones the numbers cover)"""
    max_abs_pct: float
    """largest |h9 / paper - 1| in %"""
    max_mode: str
    """the paper's name of the mode where it occurs"""
    rms_pct: float
    """root mean square of h9 / paper - 1 in %"""
    max_abs_damping: float
    """largest |h9 damping ratio - paper damping ratio| (-)"""


@dataclass(frozen=True)
class Comparison:
    """One paper table beside h9's modes (same order: the paper lists modes by frequency)."""

    table: int
    method: str
    caption: str
    paper: list[PaperRow]
    modes: Modes

    def diff_pct(self, i: int, tool: str = "fem") -> float:
        """Difference of h9's mode i to the paper's tool in % (0 where the paper's frequency is 0)."""
        ref = self.paper[i].freq_hz[tool]
        return 100.0 * (self.modes.frequency_hz[i] / ref - 1.0) if ref > 0 else 0.0

    def rows(self) -> list[dict]:
        """One dict per paper row: h9's label, frequency (Hz) and damping ratio, and per tool of the paper
        its frequency (Hz), damping ratio and h9's difference to it (%)."""
        out = []
        for i, p in enumerate(self.paper):
            row = {"mode": p.mode, "h9_label": self.modes.labels[i],
                   "h9_freq_hz": float(self.modes.frequency_hz[i]),
                   "h9_damping": float(self.modes.damping_ratio[i])}
            for t in TOOLS:
                row[f"{t}_freq_hz"] = p.freq_hz[t]
                row[f"{t}_damping"] = p.damping[t]
                row[f"diff_{t}_pct"] = self.diff_pct(i, t)
            out.append(row)
        return out

    def judged(self) -> tuple[int, int, str]:
        """(first, last, what is left out) of the modes h9 is judged on in this table (JUDGED_MODES)."""
        return JUDGED_MODES[self.table]

    def summary(self, tool: str) -> ToolSummary:
        """h9 against ``tool`` over the judged modes that have a paper frequency (JUDGED_MODES)."""
        first, last, _ = self.judged()
        idx = [i for i in range(first - 1, last) if self.paper[i].freq_hz[tool] > 0]
        d = np.array([self.diff_pct(i, tool) for i in idx])
        dz = [abs(float(self.modes.damping_ratio[i]) - self.paper[i].damping[tool]) for i in idx]
        worst = idx[int(np.argmax(np.abs(d)))]
        return ToolSummary(tool, len(idx), float(np.max(np.abs(d))), self.paper[worst].mode,
                           math.sqrt(float(np.mean(d**2))), max(dz))

    def summary_lines(self) -> list[str]:
        """The summary in words: which modes, then one line per tool of the paper."""
        first, last, left_out = self.judged()
        n = self.summary(TOOLS[0]).n_modes
        lines = [f"Summary, modes {first}-{last} of {len(self.paper)}, the ones the tests judge "
                 f"(h9.compare.JUDGED_MODES: {left_out}); {n} of them with a paper frequency > 0:"]
        for t in TOOLS:
            s = self.summary(t)
            lines.append(f"* h9 vs {TOOL_NAMES[t]}: max |diff| {s.max_abs_pct:.4f} % (mode {s.max_mode}), "
                         f"rms {s.rms_pct:.4f} %, max |damping diff| {s.max_abs_damping:.4f}")
        return lines

    def markdown(self) -> str:
        """The comparison as a Markdown table (h9 and each of the paper's tools: frequency, damping ratio,
        h9's difference in %), then the summary."""
        head = ["mode", "h9 label", "h9 damping", "h9 [Hz]"]
        for t in TOOLS:
            head += [f"{TOOL_NAMES[t]} [Hz]", f"{TOOL_NAMES[t].split()[0]} damping", "h9 diff [%]"]
        lines = [f"**Table {self.table}** ({self.caption}); h9 method: {self.method}, analysis: frozen", "",
                 "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in self.rows():
            cells = [r["mode"], r["h9_label"], signed(r["h9_damping"]), f"{r['h9_freq_hz']:.4f}"]
            for t in TOOLS:
                cells += [f"{r[f'{t}_freq_hz']:.4f}", signed(r[f"{t}_damping"]), signed(r[f"diff_{t}_pct"])]
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines + [""] + self.summary_lines()) + "\n"


def compare_table(number: int, method: str = "fem") -> Comparison:
    """Compute the configuration of paper Table ``number`` (frozen analysis, as the paper's) and pair its
    modes with the paper's."""
    model, speed_hz, overrides, caption = TABLES[number]
    cfg = config.load(model, overrides)
    paper = paper_table(number)
    modes = analyse(linear_system(cfg, speed_hz, method), "frozen", n_modes=len(paper))
    if len(modes) < len(paper):
        raise RuntimeError(f"h9 found {len(modes)} modes, the paper lists {len(paper)}")
    return Comparison(number, method, caption, paper, modes.take(slice(0, len(paper))))

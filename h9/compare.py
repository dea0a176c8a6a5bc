"""h9 beside the paper's tables: run the table's configuration and match modes in frequency order."""

from __future__ import annotations

from dataclasses import dataclass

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
        out = []
        for i, p in enumerate(self.paper):
            row = {"mode": p.mode, "h9_label": self.modes.labels[i],
                   "h9_freq_hz": float(self.modes.frequency_hz[i]),
                   "h9_damping": float(self.modes.damping_ratio[i])}
            for t in TOOLS:
                row[f"{t}_freq_hz"] = p.freq_hz[t]
                row[f"diff_{t}_pct"] = self.diff_pct(i, t)
            out.append(row)
        return out

    def markdown(self) -> str:
        """The comparison as a Markdown table (differences of h9 to each of the paper's tools, %)."""
        head = ["mode", "h9 label", "h9 damping", "h9 [Hz]"]
        for t in TOOLS:
            head += [f"{TOOL_NAMES[t]} [Hz]", "h9 diff [%]"]
        lines = [f"**Table {self.table}** ({self.caption}); h9 method: {self.method}", "",
                 "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in self.rows():
            cells = [r["mode"], r["h9_label"], signed(r["h9_damping"]), f"{r['h9_freq_hz']:.4f}"]
            for t in TOOLS:
                cells += [f"{r[f'{t}_freq_hz']:.4f}", signed(r[f"diff_{t}_pct"])]
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines) + "\n"


def compare_table(number: int, method: str = "fem", analysis: str = "frozen") -> Comparison:
    """Compute the configuration of paper Table ``number`` and pair its modes with the paper's."""
    model, speed_hz, overrides, caption = TABLES[number]
    cfg = config.load(model, overrides)
    paper = paper_table(number)
    modes = analyse(linear_system(cfg, speed_hz, method), analysis, n_modes=len(paper))
    if len(modes) < len(paper):
        raise RuntimeError(f"h9 found {len(modes)} modes, the paper lists {len(paper)}")
    return Comparison(number, method, caption, paper, modes.take(slice(0, len(paper))))

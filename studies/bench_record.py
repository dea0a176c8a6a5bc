"""The benchmark scripts' record files: dated sections, newest first, with the machine's load."""

from __future__ import annotations

import os
import time
from pathlib import Path


def record(path: Path, lines: list[str], script: str, options: str) -> None:
    """Insert a dated section with ``lines`` below the first line of ``path`` (created with a title naming
    ``script`` and the core count); the section's heading gives ``options`` and the load average."""
    old = path.read_text().splitlines() if path.exists() else [f"# studies/{script}, {os.cpu_count()} cores"]
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    section = [f"## {stamp}, {options}, load average {load}", *lines, ""]
    rest = "\n".join(old[1:]).strip("\n")
    path.write_text("\n".join([old[0], "", *section, rest]).rstrip("\n") + "\n")


class Report(list):
    """The printed lines of a benchmark run: ``report(line)`` prints ``line`` and keeps it for :func:`record`."""

    def __call__(self, line: str) -> None:
        print(line, flush=True)
        self.append(line)

"""Progress on standard error: a tqdm bar on a terminal; where standard error is a log or a pipe
and progress was asked for, a plain line per step (a bar's carriage returns make no log); quiet
by default off a terminal, so that piped library output stays clean."""
from __future__ import annotations

import sys
import time


class LineProgress:
    """One line per step on standard error: ``desc: k/total unit, t s``."""

    def __init__(self, total: int, desc: str, unit: str):
        self.total, self.desc, self.unit = total, desc, unit
        self.done = 0
        self.start = time.perf_counter()

    def update(self, n: int = 1) -> None:
        self.done += n
        print(f"{self.desc}: {self.done}/{self.total} {self.unit}s, "
              f"{time.perf_counter() - self.start:.1f} s", file=sys.stderr, flush=True)

    def close(self) -> None:
        pass


def progress_bar(total: int, desc: str, enabled=None, unit: str = "solve"):
    """Progress of ``total`` steps; ``enabled``: True, False, or None for 'stderr is a tty'.
    Enabled on a terminal: a tqdm bar; enabled elsewhere: LineProgress."""
    interactive = sys.stderr.isatty()
    if enabled is None:
        enabled = interactive
    if enabled and not interactive:
        return LineProgress(total, desc, unit)
    from tqdm import tqdm

    return tqdm(total=total, disable=not enabled, unit=unit, desc=desc, leave=False)

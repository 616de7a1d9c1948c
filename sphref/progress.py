"""Progress of a run on stderr: a bar on a terminal, plain lines in a log.

On a terminal (``stderr.isatty()``) a tqdm bar redraws in place; when stderr
is redirected to a file, carriage returns would fill it with thousands of
bar frames, so :class:`Progress` prints one line each time the run passes
another :data:`LOG_EVERY_PERCENT` per cent of its simulated time instead.

Cost: O(1) per step.
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

#: A redirected log gets a line each time this many per cent of the run's time passed.
LOG_EVERY_PERCENT = 5.0


class Progress:
    """Progress from ``start`` to ``end`` (simulated seconds) on ``stream``
    (default ``sys.stderr``): a bar if it is a terminal, else a line every
    :data:`LOG_EVERY_PERCENT` per cent."""

    def __init__(self, start: float, end: float, *, stream: TextIO | None = None) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.start, self.end = float(start), float(end)
        self._wall = time.perf_counter()
        self._bar: Any = None
        self._next_percent = 0.0
        isatty = getattr(self.stream, "isatty", None)
        if isatty is not None and isatty():
            from tqdm import tqdm

            self._bar = tqdm(
                total=self.end,
                initial=self.start,
                unit="t",
                unit_scale=False,
                file=self.stream,
                bar_format="{l_bar}{bar}| t={n:.3f}/{total:.3f} [{elapsed}<{remaining}]{postfix}",
            )
        else:
            self._next_percent = self._percent(self.start) + LOG_EVERY_PERCENT

    def _percent(self, t: float) -> float:
        span = self.end - self.start
        return 100.0 if span <= 0 else 100.0 * (t - self.start) / span

    def update(self, t: float) -> None:
        """The run reached simulated time ``t``."""
        if self._bar is not None:
            self._bar.update(t - self._bar.n)
            return
        percent = self._percent(t)
        if percent + 1e-9 >= self._next_percent:
            elapsed = time.perf_counter() - self._wall
            print(
                f"t = {t:.6g} / {self.end:.6g} ({percent:.0f} %), {elapsed:.1f} s",
                file=self.stream,
                flush=True,
            )
            while self._next_percent <= percent + 1e-9:
                self._next_percent += LOG_EVERY_PERCENT

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

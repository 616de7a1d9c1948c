"""Ctrl-C at a step boundary: a run stops cleanly instead of dying mid-step.

Inside :func:`stop_at_step_boundary` the first SIGINT (Ctrl-C) only sets a
flag; the run loop asks it after every step (``Simulation.run(stop=...)``)
and ends there, so the caller can write a final checkpoint and
``status.json`` saying ``interrupted``. A second Ctrl-C raises
``KeyboardInterrupt`` at once (the user insists). Outside the main thread
signals cannot be caught; the flag then never rises. :class:`RunInterrupted`
is what :func:`sphref.scenes.run_scene` raises afterwards: a
``KeyboardInterrupt``, so that code catching ``Exception`` (a study recording
a failed run) lets it through to the command line.

Cost: none per step (one attribute read).
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from types import FrameType
from typing import TYPE_CHECKING, Iterator

if TYPE_CHECKING:
    from .solver import RunResult


class StopRequest:
    """Set by the first Ctrl-C; ``request()`` is the run loop's ``stop``."""

    def __init__(self) -> None:
        self.requested = False

    def __call__(self) -> bool:
        return self.requested


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C at a step boundary; its outputs and final
    checkpoint are written. ``result``: the run so far; ``out_dir``: where."""

    def __init__(self, result: RunResult, out_dir: str) -> None:
        super().__init__(f"interrupted at t={result.t:.6g} (step {result.steps})")
        self.result = result
        self.out_dir = out_dir


@contextmanager
def stop_at_step_boundary() -> Iterator[StopRequest]:
    """Defer the first SIGINT to the next step boundary (module docstring)."""
    request = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield request
        return

    def on_sigint(signum: int, frame: FrameType | None) -> None:
        if request.requested:
            raise KeyboardInterrupt
        request.requested = True

    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield request
    finally:
        signal.signal(signal.SIGINT, previous)

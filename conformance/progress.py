"""A progress line on standard error for a person watching, and nothing at all in a log or a pipe.

The runner ships with the standard library alone, so its progress display
is this one line, redrawn in place: what is counted, how many of how many,
and how fast.  It is drawn only when the stream is a terminal, and erased
when the work is done, so that the report (or the next line) starts clean.

    for case in progress(cases, "soak", "case"):           # an iterable
        ...
    with progress(total, "vectors", "case") as bar:         # a count
        bar.update(1)
"""
import shutil
import sys
import time

REDRAW_SECONDS = 0.1    # at most ten redraws a second: a terminal is slow, the work is not


class Progress:
    """A count of `unit`s done (of `total`, if known) under `desc`, drawn on `stream` if it is a
    terminal and `enabled`; iterating it iterates `iterable` and counts each item."""

    def __init__(self, iterable=None, total=None, desc="", unit="item", enabled=True, stream=None):
        self.iterable = iterable
        if total is None and hasattr(iterable, "__len__"):
            total = len(iterable)
        self.total, self.desc, self.unit = total, desc, unit
        self.stream = stream or sys.stderr
        self.enabled = enabled and self.stream.isatty()
        self.done = 0
        self.started = time.monotonic()
        self.drawn_at = None        # when the line was last drawn; None: never

    def update(self, n=1):
        """Count `n` more done; redraw if the last drawing is old enough (safe from one thread
        while another waits)."""
        self.done += n
        if self.enabled and (self.drawn_at is None or time.monotonic() - self.drawn_at >= REDRAW_SECONDS):
            self._draw(self._line())

    def close(self):
        """Erase the line, if one was drawn."""
        if self.drawn_at is not None:
            self._draw("")
            self.drawn_at = None

    def _line(self):
        rate = self.done / max(time.monotonic() - self.started, 1e-9)
        count = f"{self.done}/{self.total}" if self.total else f"{self.done}"
        share = f" {100 * self.done / self.total:3.0f}%" if self.total else ""
        return f"{self.desc}: {count} {self.unit}s{share}, {rate:,.0f} {self.unit}s/s"

    def _draw(self, line):
        width = shutil.get_terminal_size().columns - 1
        self.stream.write("\r" + line[:width].ljust(width) + "\r")
        self.stream.flush()
        self.drawn_at = time.monotonic()

    def __iter__(self):
        try:
            for item in self.iterable:
                yield item
                self.update()
        finally:
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def progress(iterable_or_total=None, desc="", unit="item", enabled=True, stream=None, total=None):
    """A Progress over an iterable (iterate it; `total` if it has no len) or a total (call
    .update(n)); it draws nothing unless `stream` (standard error by default) is a terminal
    and `enabled`."""
    if isinstance(iterable_or_total, int):
        return Progress(total=iterable_or_total, desc=desc, unit=unit, enabled=enabled, stream=stream)
    return Progress(iterable_or_total, total=total, desc=desc, unit=unit, enabled=enabled, stream=stream)

"""A progress line on standard error for a person watching, and nothing at all in a log or a pipe.

The runner ships with the standard library alone, so its progress display
is this one line, redrawn in place: how many of how many, how fast, and
what is counted.  The count leads and the label (a command's path, which
may be long) is shortened in its middle to fit the terminal's width, so
that a narrow terminal or a driver deep in a build tree still shows the
count.  It is drawn only when the stream is a terminal, and erased when the
work is done, so that the report (or the next line) starts clean.

    for case in progress(cases, "soak", "case"):           # an iterable
        ...
    with progress(total, "vectors", "case") as bar:         # a count
        bar.update(1)
"""
import os
import shutil
import sys
import time

REDRAW_SECONDS = 0.1    # at most ten redraws a second: a terminal is slow, the work is not
ELISION = "..."         # what stands for the middle of a label cut to fit: ASCII, for any locale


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
            self._draw()

    def close(self):
        """Erase the line, if one was drawn."""
        if self.drawn_at is not None:
            self._draw("")
            self.drawn_at = None

    def _line(self, width):
        """The line in `width` columns: the count, the rate, then as much of the label as fits."""
        rate = self.done / max(time.monotonic() - self.started, 1e-9)
        count = f"{self.done}/{self.total}" if self.total else f"{self.done}"
        share = f" {100 * self.done / self.total:3.0f}%" if self.total else ""
        line = f"{count} {self.unit}s{share}, {rate:,.0f} {self.unit}s/s"
        room = width - len(line) - 2
        if self.desc and room > len(ELISION):
            line += "  " + fit(self._printable(self.desc), room)
        return line[:width]

    def _printable(self, text):
        """`text` with '?' for what the stream cannot encode or a terminal cannot show, so that
        each character is one column (a label under LC_ALL=C is written as it is measured)."""
        encoding = getattr(self.stream, "encoding", None) or "utf-8"
        return "".join(c if c.isprintable() and c.encode(encoding, "ignore") else "?" for c in text)

    def _width(self):
        """The columns the line may use: COLUMNS if set (as shutil reads it), else the stream's
        terminal's, else shutil's guess; less one, so that the cursor never wraps."""
        try:
            columns = int(os.environ.get("COLUMNS", 0))
        except ValueError:
            columns = 0
        if columns <= 0:
            try:
                columns = os.get_terminal_size(self.stream.fileno()).columns
            except (AttributeError, ValueError, OSError):    # no file under it: a test's stream
                columns = 0
        if columns <= 0:        # a terminal that says no size (a new pty)
            columns = shutil.get_terminal_size().columns
        return max(columns - 1, 1)

    def _draw(self, text=None):
        """Draw the line (`text`: this instead, "" to erase)."""
        width = self._width()
        line = self._line(width) if text is None else text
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


def fit(text, width):
    """`text` in at most `width` characters: whole if it fits, else its start and its end
    with ELISION between (a path's directory and its program's name, a soak's failures)."""
    if len(text) <= width:
        return text
    keep = width - len(ELISION)
    head = keep // 3
    return text[:head] + ELISION + text[len(text) - (keep - head):]


def progress(iterable_or_total=None, desc="", unit="item", enabled=True, stream=None, total=None):
    """A Progress over an iterable (iterate it; `total` if it has no len) or a total (call
    .update(n)); it draws nothing unless `stream` (standard error by default) is a terminal
    and `enabled`."""
    if isinstance(iterable_or_total, int):
        return Progress(total=iterable_or_total, desc=desc, unit=unit, enabled=enabled, stream=stream)
    return Progress(iterable_or_total, total=total, desc=desc, unit=unit, enabled=enabled, stream=stream)

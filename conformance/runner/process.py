"""Running the implementation under test: feed its standard input, collect its output.

The command may crash, hang, stop reading, or print without end; none of
that may take the runner down.  Input is written and output read on
separate threads (so neither pipe can fill and deadlock the other), the
whole run has a deadline, and the process group is killed when it passes.
"""
import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass


@dataclass
class Run:
    stdout: str = ""
    stderr: str = ""
    status: int = None          # exit status; negative: killed by that signal
    timed_out: bool = False
    truncated: bool = False     # output passed the cap and the process was stopped
    start_error: str = ""       # the command could not be started at all
    stopped_reading: bool = False
    seconds: float = 0.0


def run(command, text, timeout, output_cap, on_lines=None):
    """Run `command` with `text` on its stdin; never raises for the command's sake.

    `on_lines(n)`, if given, is called from the reading thread as answer lines arrive.
    """
    result = Run()
    started = time.monotonic()
    try:
        process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, start_new_session=True)
    except (OSError, ValueError) as exc:
        result.start_error = str(exc)
        return result
    chunks, errors = [], []
    cap_hit = threading.Event()

    def feed():
        try:
            process.stdin.write(text.encode())
            process.stdin.close()
        except (BrokenPipeError, OSError, ValueError):
            result.stopped_reading = True

    def collect(stream, into, cap, on_lines=None):
        size = 0
        while True:
            block = stream.read1(65536)
            if not block:
                return
            if on_lines:
                on_lines(block.count(b"\n"))
            size += len(block)
            if size > cap:
                cap_hit.set()
                into.append(block[: max(0, cap - size + len(block))])
                _kill(process)
                return
            into.append(block)

    threads = [threading.Thread(target=feed, daemon=True),
               threading.Thread(target=collect, args=(process.stdout, chunks, output_cap, on_lines), daemon=True),
               threading.Thread(target=collect, args=(process.stderr, errors, 1 << 20), daemon=True)]
    for thread in threads:
        thread.start()
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        result.timed_out = True
        _kill(process)
        process.wait()
    for thread in threads[1:]:
        thread.join(timeout=5)
    result.status = process.returncode
    result.truncated = cap_hit.is_set()
    result.stdout = b"".join(chunks).decode("utf-8", errors="replace")
    result.stderr = b"".join(errors).decode("utf-8", errors="replace")
    result.seconds = time.monotonic() - started
    return result


def _kill(process):
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def describe_status(status):
    if status is None or status == 0:
        return ""
    if status < 0:
        try:
            name = signal.Signals(-status).name
        except ValueError:
            name = f"signal {-status}"
        return f"killed by {name}"
    return f"exited with status {status}"

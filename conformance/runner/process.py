"""Running the implementation under test: feed its standard input, collect its output.

The command may crash, hang, stop reading, or print without end; none of
that may take the runner down.  Input is written and output read on
separate threads (so neither pipe can fill and deadlock the other), the
whole run has a deadline, and the process group is killed when it passes.
Two limits stop the command: the deadline and a cap on its standard
output.  Its standard error never does: it is read to the end however much
the command writes there (debug output is no fault), and only its last
STDERR_KEPT bytes are kept, for the report.
"""
import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass

STDERR_KEPT = 64 << 10      # bytes of the command's standard error kept: its tail


@dataclass
class Run:
    stdout: str = ""
    stderr: str = ""            # the last STDERR_KEPT bytes of its standard error
    stderr_bytes: int = 0       # how many it wrote there in all
    status: int = None          # exit status; negative: killed by that signal
    timed_out: bool = False
    truncated: bool = False     # standard output passed the cap and the process was stopped
    start_error: str = ""       # why the command could not be started at all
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
    except OSError as exc:      # not found, not executable: say it as the system does
        result.start_error = exc.strerror or str(exc)
        return result
    except ValueError as exc:
        result.start_error = str(exc)
        return result
    chunks, tail = [], bytearray()
    cap_hit = threading.Event()

    def feed():
        try:
            process.stdin.write(text.encode())
            process.stdin.close()
        except (BrokenPipeError, OSError, ValueError):
            result.stopped_reading = True

    def collect():
        size = 0
        while True:
            block = process.stdout.read1(65536)
            if not block:
                return
            if on_lines:
                on_lines(block.count(b"\n"))
            size += len(block)
            if size > output_cap:
                cap_hit.set()
                chunks.append(block[: max(0, output_cap - size + len(block))])
                kill(process)
                return
            chunks.append(block)

    def drain():
        while block := process.stderr.read1(65536):
            result.stderr_bytes += len(block)
            tail.extend(block)
            del tail[:-STDERR_KEPT]

    threads = [threading.Thread(target=feed, daemon=True),
               threading.Thread(target=collect, daemon=True),
               threading.Thread(target=drain, daemon=True)]
    try:
        for thread in threads:
            thread.start()
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        result.timed_out = True
        kill(process)
        process.wait()
    except KeyboardInterrupt:   # Ctrl-C reaches us alone (its own session): take it down too
        kill(process)
        raise
    for thread in threads[1:]:
        thread.join(timeout=5)
    result.status = process.returncode
    result.truncated = cap_hit.is_set()
    result.stdout = b"".join(chunks).decode("utf-8", errors="replace")
    result.stderr = tail.decode("utf-8", errors="replace")
    result.seconds = time.monotonic() - started
    return result


def kill(process):
    """Kill the program and its process group (it was started in a session of its own)."""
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

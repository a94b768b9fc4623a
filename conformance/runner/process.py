"""Running the implementation under test: feed its standard input, hand on its answer lines.

The command may crash, hang, stop reading, or print without end; none of
that may take the runner down.  Input is written and output read on
separate threads (so neither pipe can fill and deadlock the other), each
line of output is handed on as it arrives (so that a soak of any length is
graded in constant memory), and the process group is killed when a limit
passes.  Two limits stop the command: the time (the whole run's, or, for a
stream of fresh cases, the longest it may neither read a case nor write an
answer) and a cap on the bytes of its standard output.  Its standard error
never does: it is read to the end however much the command writes there
(debug output is no fault), and only its last STDERR_KEPT bytes are kept,
for the report.

The command runs in a session of its own, so that a Ctrl-C at the terminal
reaches the runner alone, which then stops the command and keeps what was
read (`Run.interrupted`: the report of what was graded is printed); a
SIGTERM or SIGHUP to the runner (`kill`, `timeout`, a closed terminal)
takes the command's process group down first, then the runner, by that
signal, as it would have died without a handler.
"""
import errno
import os
import queue
import shlex
import signal
import subprocess
import threading
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass

from . import text

STDERR_KEPT = 64 << 10      # bytes of the command's standard error kept: its tail
LINE_LIMIT = 1 << 16        # bytes read as one line at most: a longer one is cut in pieces
TICK = 0.25                 # seconds between the watcher's looks at the clock


@dataclass
class Run:
    output: bytes = b""         # its standard output, up to the cap, when asked to keep it
    stderr: str = ""            # the last STDERR_KEPT bytes of its standard error
    stderr_bytes: int = 0       # how many it wrote there in all
    status: int = None          # exit status; negative: killed by that signal
    timed_out: bool = False
    truncated: bool = False     # standard output passed the cap and the process was stopped
    start_error: str = ""       # why the command could not be started at all
    stopped_reading: bool = False
    internal_error: str = ""    # a bug of ours: drawing a case or grading an answer raised
    interrupted: bool = False   # SIGINT (Ctrl-C) stopped the run; what was read is handled
    found: str = None           # what its output's first bytes say of its encoding (text.detect)
    seconds: float = 0.0


def run(command, chunks, on_line, timeout, output_cap, idle=False, keep_output=False, buffered=None):
    """Run `command`, writing the texts of the iterable `chunks` to its standard input (each
    flushed at once: the command may answer before it reads more) and calling
    `on_line(number, text)` with each line of its standard output, in order, on a thread of
    its own.  `timeout`: seconds for the whole run, or with `idle` the longest the command
    may neither read nor write.  The output is read and counted against the cap apart from
    the lines' handling, so that a flood of output meets the cap however slow the handling:
    up to `buffered` blocks of 64 KiB wait to be handled (None: any number, which the cap
    bounds), and past that the reading waits.  Never raises for the command's sake; a
    KeyboardInterrupt (SIGINT) kills it, the lines read by then are handled, and the Run says
    `interrupted`; SIGTERM and SIGHUP kill it and then the runner (the module's docstring)."""
    result = Run()
    started = time.monotonic()
    with taken_down_with_us() as running:      # from before it starts: no moment unguarded
        try:
            with ctrl_c_held():     # started and listed whole: never running and unlisted
                try:
                    process = subprocess.Popen(command, stdin=subprocess.PIPE,
                                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                               start_new_session=True)
                except OSError as exc:      # not found, not executable: said with its likely fix
                    result.start_error = start_error(command, exc)
                    return result
                except ValueError as exc:
                    result.start_error = str(exc)
                    return result
                running.append(process)
            return _watch(process, result, started, chunks, on_line, timeout, output_cap, idle,
                          keep_output, buffered)
        except BaseException:   # whatever ends the run early (a Ctrl-C outside _watch's own
            for process in running:     # handling, a second one within it): the command
                kill(process)           # must not outlive us
            raise


def _watch(process, result, started, chunks, on_line, timeout, output_cap, idle, keep_output,
           buffered):
    """run's work once the command is started: the threads, the limits, the Run."""
    kept, tail = [], bytearray()
    stop = threading.Event()
    moved = [time.monotonic()]          # when either side last moved
    blocks = queue.Queue(maxsize=buffered or 0)

    def failed():               # a bug of ours: said in the report, the command stopped
        result.internal_error = result.internal_error or traceback.format_exc()
        stop.set()
        kill(process)

    def feed():
        try:
            for chunk in chunks:
                if stop.is_set():
                    break
                process.stdin.write(chunk.encode())
                process.stdin.flush()
                moved[0] = time.monotonic()
        except (BrokenPipeError, OSError, ValueError):
            result.stopped_reading = True
        except Exception:               # a case that cannot be drawn
            failed()
        finally:
            try:
                process.stdin.close()
            except OSError:
                pass

    def hand_on(block):
        while not stop.is_set() or block is None:
            try:
                blocks.put(block, timeout=TICK)
                return
            except queue.Full:
                continue

    def collect():
        size = 0
        while block := process.stdout.read1(65536):
            moved[0] = time.monotonic()
            size += len(block)
            if size > output_cap:       # the lines that end within the cap are still handled
                block = block[: len(block) - (size - output_cap)]
                result.truncated = True
            if keep_output:
                kept.append(block)
            hand_on(block)
            if result.truncated:
                kill(process)
                break
        hand_on(None)

    def handle():
        number, partial, decoder = 0, "", text.Decoder()
        try:
            while (block := blocks.get()) is not None:
                if stop.is_set():
                    continue            # drained, not handled: the run has failed already
                lines = (partial + decoder.decode(block)).split("\n")
                partial = lines.pop()
                if len(partial) > LINE_LIMIT:       # a line without end is read in pieces
                    lines.append(partial)
                    partial = ""
                for line in lines:
                    number += 1
                    on_line(number, line)
            partial += decoder.decode(b"", final=True)
            result.found = decoder.found
            if stop.is_set():
                return
            rest = partial.split("\n")             # more than one line if all was held back
            for line in rest if rest[-1] else rest[:-1]:
                number += 1
                on_line(number, line)
        except Exception:               # the grader failed
            failed()
            while blocks.get() is not None:
                pass

    def drain():
        while block := process.stderr.read1(65536):
            result.stderr_bytes += len(block)
            tail.extend(block)
            del tail[:-STDERR_KEPT]

    threads = [threading.Thread(target=f, daemon=True) for f in (feed, collect, drain, handle)]
    try:
        with ctrl_c_held():     # every thread started once, or (a Ctrl-C after) none missing
            for thread in threads:
                thread.start()
        reader = threads[1]
        while reader.is_alive():
            reader.join(TICK)
            since = moved[0] if idle else started
            if reader.is_alive() and time.monotonic() - since > timeout:
                result.timed_out = True
                break
        if result.timed_out:
            kill(process)
        since = moved[0] if idle else started
        try:
            process.wait(timeout=max(1.0, timeout - (time.monotonic() - since)))
        except subprocess.TimeoutExpired:
            result.timed_out = True
            kill(process)
            process.wait()
        for thread in threads[1:3]:
            thread.join(timeout=5)
        threads[3].join()               # our own grading of what was read: no time limit
        stop.set()
    except KeyboardInterrupt:   # Ctrl-C reaches us alone (its own session): take it down too,
        result.interrupted = True       # and grade what it wrote before
        kill(process)
        process.wait()
        reading, draining, handling = threads[1:]      # all started: ctrl_c_held
        for thread in (reading, draining):
            thread.join(timeout=5)
        handling.join()         # bounded: what was read before the kill (buffered, or the cap)
        stop.set()
    threads[0].join(timeout=5)
    result.status = process.returncode
    result.output = b"".join(kept)
    result.stderr = tail.decode("utf-8", errors="replace")
    result.seconds = time.monotonic() - started
    return result


@contextmanager
def ctrl_c_held():
    """Hold a Ctrl-C back until the block ends, then raise its KeyboardInterrupt there.  A
    KeyboardInterrupt raised inside Thread.start or subprocess.Popen leaves no way to tell
    whether the thread runs (starting it again runs a second one, whose bootstrap fails on
    the first's bookkeeping) or whether the command was started (it runs on, in its own
    session, unkilled).  Python runs signal handlers on the main thread whichever thread the
    signal reaches, so swapping the handler holds it back however many threads the process
    has (a signal mask would not: numpy's and Dr.Jit's threads would take it), and nothing
    inherits it.  Only the default handler is swapped: SIG_IGN (a background job) and a
    caller's own handler are left as they are, and off the main thread nothing changes."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    held = []
    signal.signal(signal.SIGINT, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if held:
        raise KeyboardInterrupt


INTERPRETERS = {".js": "node", ".mjs": "node", ".py": "python3", ".sh": "sh", ".rb": "ruby",
                ".pl": "perl", ".lua": "lua", ".php": "php"}
"""What runs a script by its name's ending, for the advice to a script with no '#!' line."""


def start_error(command, exc):
    """Why `command` could not be started (the OSError `exc` of starting it), as the system
    says it and then what most likely fixes it: a directory, a script with no '#!' line, a
    file without the run bit, a bare name that is in the current directory but not on PATH,
    a '#!' line naming an interpreter that is not there."""
    program = command[0]
    said = exc.strerror or str(exc)
    if os.path.isdir(program):
        return f"{said}: it is a directory; give the program in it (a driver, not its folder)"
    if exc.errno == errno.ENOEXEC:
        runner = INTERPRETERS.get(os.path.splitext(program)[1].lower())
        as_run = (f"run it as `{runner} {program}`" if runner
                  else "run it with its interpreter (`node x.js`, `python3 x.py`)")
        return (f"{said}: the system cannot run it as it is; if it is a script, add a `#!` line "
                f"first (`#!/usr/bin/env {runner or 'node'}`) or {as_run}")
    if exc.errno == errno.EACCES and os.path.isfile(program) and not os.access(program, os.X_OK):
        return f"{said}: it has no run bit; `chmod +x {shlex.quote(program)}` makes it a program"
    if exc.errno == errno.ENOENT:
        if os.sep not in program and os.path.isfile(program):
            return (f"{said}: a name without a '/' is looked up on PATH, and it is not there; did "
                    f"you mean ./{program}?")
        interpreter = shebang(program)
        if interpreter and not os.path.exists(interpreter):
            return f"{said}: its `#!` line names {interpreter}, which does not exist here"
    return said


def shebang(path):
    """The interpreter a script's '#!' line names, or None (not a file, no such line)."""
    try:
        with open(path, "rb") as f:
            first = f.readline(4096)
    except OSError:
        return None
    if not first.startswith(b"#!"):
        return None
    words = first[2:].decode("utf-8", errors="replace").split()
    return words[0] if words else None


TAKEN_DOWN = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))
"""The signals that end the runner and, first, the command under test."""


@contextmanager
def taken_down_with_us():
    """A list to put the process started in: while inside, SIGTERM and SIGHUP to the runner
    kill its group, then the runner by the same signal (its default action, so that the exit
    status says which).  Handlers can only be set on the main thread; elsewhere (a test's
    thread) nothing is changed."""
    running = []

    def take_down(signum, frame):
        for process in running:
            kill(process)
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)

    before = {}
    if threading.current_thread() is threading.main_thread():
        for signum in TAKEN_DOWN:
            before[signum] = signal.signal(signum, take_down)
    try:
        yield running
    finally:
        for signum, handler in before.items():
            signal.signal(signum, handler)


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

"""A submission's functions, defined and run in a process of their own; the checkers, which
decide the points, run in the grader and call them from there.

`Answers(code, timeout, forbids=...)` starts the process: a fresh interpreter, in the sandbox
of `dimrig.course.sandbox` where it is available, that puts the library functions of `forbids`
and the teacher's answers out of order for good, runs the kept code (imports, constants,
`def`s) and then serves calls. `answers.function(name)` is what a checker gets in place of the
student's function: calling it sends the arguments over a pipe and brings back the outcome
(`dimrig.exercises.feedback.run_answer`'s). Nothing the student's code does can reach the
checker's memory or the grade: what comes back is parsed as JSON and numpy's own format
(never unpickled), and counts only as the function's return value. The process is started
again when one ends (a crash, a time limit), so that each exercise gets its chance.
"""

import ast
import io
import json
import os
import pickle
import resource
import select
import signal
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ..exercises.feedback import AnswerElsewhere
from ..infra.lifetime import child_environment
from . import sandbox

ROOT = str(Path(__file__).resolve().parents[2])  # the folder that holds `dimrig`
SCRATCH = "dimrig-grade-"  # each submission's scratch folder, under the system's temporary one
MEMORY_LIMIT = 4 * 2**30  # bytes of address space the process may map
FILE_LIMIT = 256 * 2**20  # bytes in any one file it writes
REPLY_LIMIT = 64 * 2**20  # bytes of one reply: larger is refused
START_LIMIT = 120.0  # seconds to start and run the kept code
HEADER = struct.Struct("!Q")  # each message: its length, then its bytes


def _limits(cpu_seconds):
    def apply():
        for limit, value in (
            (resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 5)),
            (resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT)),
            (resource.RLIMIT_FSIZE, (FILE_LIMIT, FILE_LIMIT)),
        ):
            try:
                resource.setrlimit(limit, value)
            except (ValueError, OSError):
                pass  # a system that cannot lower it

    return apply


class Answers:
    """The process holding one submission's functions. Use it in `with`, which ends it."""

    def __init__(self, code, timeout, cpu_seconds=600, forbids=()):
        self.code, self.timeout, self.cpu_seconds = code, float(timeout), int(cpu_seconds)
        self.forbids = [str(name) for name in forbids]  # "module:name", out of order for good
        self.defined, self.notes, self.process = [], [], None
        self._functions = {}
        sweep_scratch()
        self._folder = tempfile.TemporaryDirectory(prefix=f"{SCRATCH}{os.getpid()}-")
        self._start()

    def _start(self):
        scratch = Path(self._folder.name) / f"run-{time.monotonic_ns()}"
        (scratch / "tmp").mkdir(parents=True)
        env = {
            "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
            "HOME": str(scratch),
            "TMPDIR": str(scratch / "tmp"),
            "MPLBACKEND": "Agg",
            "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
        }
        if not sandbox.available():  # in the sandbox, bwrap ends it with the grader
            env = child_environment(env)  # this process's PID to watch
        boot = (
            "import sys; sys.path[:] = [p for p in sys.path if p];"
            f" sys.path.insert(0, {ROOT!r}); from dimrig.course.answers import serve; serve()"
        )
        self._log = open(Path(self._folder.name) / "stderr.txt", "wb")  # the student's prints
        python = [sys.executable, "-I", "-c", boot]
        self.process = subprocess.Popen(
            sandbox.command(python, scratch, scratch),
            cwd=scratch,
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self._log,
            preexec_fn=_limits(self.cpu_seconds),
            start_new_session=True,
        )
        self._send(json.dumps({"forbids": self.forbids, "code": self.code}).encode())
        ready = self._receive(START_LIMIT)
        if ready is None:
            self.defined, self.notes = [], [f"the code could not be run ({self._last_error()})"]
            return
        header = _json(ready)
        self.defined = [n for n in header.get("defined", []) if isinstance(n, str)]
        self.notes = [str(n)[:300] for n in header.get("notes", [])]

    def function(self, name):
        """The stand-in for the student's function `name`, to give a checker."""
        if name not in self._functions:
            self._functions[name] = RemoteFunction(self, name)
        return self._functions[name]

    def call(self, name, args, timeout):
        """The outcome of the student's `name(*args)`, as `feedback.run_answer` gives it."""
        if self.process.poll() is not None:
            self._stop()
            self._start()
        self._send(pickle.dumps((name, args)))
        reply = self._receive(timeout)
        if reply is None:
            alive = self.process.poll() is None
            self._stop()
            return ("timeout",) if alive else ("died", self.process.returncode)
        return _outcome(reply)

    def _send(self, data):
        try:
            self.process.stdin.write(HEADER.pack(len(data)) + data)
            self.process.stdin.flush()
        except (BrokenPipeError, OSError):
            pass  # it ended: the reply will say so

    def _receive(self, timeout):
        """One reply, or None when the process ends or `timeout` passes first."""
        deadline = time.monotonic() + timeout
        data = b""
        need = HEADER.size
        length = None
        stream = self.process.stdout
        while True:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([stream], [], [], left)[0]:
                return None
            chunk = os.read(stream.fileno(), min(need - len(data), 2**20))
            if not chunk:
                return None
            data += chunk
            if len(data) < need:
                continue
            if length is None:
                (length,) = HEADER.unpack(data)
                if length > REPLY_LIMIT:
                    return None
                data, need = b"", length
                if length == 0:
                    return b""
                continue
            return data

    def _last_error(self):
        self._log.flush()
        lines = Path(self._log.name).read_bytes()[-2000:].decode(errors="replace").splitlines()
        return lines[-1][:200] if lines else f"exit code {self.process.poll()}"

    def _stop(self):
        try:
            os.killpg(self.process.pid, signal.SIGKILL)  # it and whatever it started
        except (ProcessLookupError, PermissionError):
            pass
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout):
            try:
                stream.close()
            except OSError:
                pass
        self._log.close()

    def close(self):
        self._stop()
        self._folder.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def sweep_scratch(root=None):
    """Remove the scratch folders that graders killed before they could (SIGKILL leaves no
    time to clean up): each is named after its grader's process id, and one whose grader no
    longer runs is left over. Returns the folders removed."""
    import shutil

    removed = []
    for folder in Path(root or tempfile.gettempdir()).glob(f"{SCRATCH}*-*"):
        owner = folder.name[len(SCRATCH) :].split("-", 1)[0]
        if not owner.isdigit() or _running(int(owner)):
            continue
        shutil.rmtree(folder, ignore_errors=True)
        removed.append(folder)
    return removed


def _running(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: running
        return True
    return True


class RemoteFunction(AnswerElsewhere):
    """A student's function that lives in an `Answers` process."""

    def __init__(self, answers, name):
        self.answers, self.__name__ = answers, name

    def outcome(self, args, timeout, forbids):
        # `forbids` were put out of order when the process started (the Answers' own)
        return self.answers.call(self.__name__, args, timeout)


def _json(data):
    try:
        value = json.loads(data.decode())
    except (UnicodeDecodeError, ValueError):
        return {}
    return value if isinstance(value, dict) else {}


def _outcome(reply):
    """The outcome from a reply: a JSON header line, then numpy's .npy bytes for an array."""
    head, _, payload = reply.partition(b"\n")
    header = _json(head)
    kind = header.get("kind")
    if kind == "returned":
        changed = [int(i) for i in header.get("changed", []) if isinstance(i, int)]
        value = header.get("value")
        if value == "array":
            try:
                result = np.load(io.BytesIO(payload), allow_pickle=False)
            except (ValueError, OSError, EOFError):
                return ("unsendable", "reply that could not be read")
        elif value == "text":
            result = b"" if header.get("type") == "bytes" else ""
        elif value == "none":
            result = None
        else:
            return ("unsendable", "reply that could not be read")
        return ("returned", result, changed)
    if kind == "raised":
        return ("raised", str(header.get("text", ""))[:500])
    if kind == "forbidden":
        return ("forbidden",)
    return ("unsendable", str(header.get("type", "reply that could not be read"))[:60])


# ---- in the answers' process ----


def _read(stream):
    header = stream.read(HEADER.size)
    if len(header) < HEADER.size:
        return None
    (length,) = HEADER.unpack(header)
    return stream.read(length)


def _write(stream, data):
    stream.write(HEADER.pack(len(data)) + data)
    stream.flush()


def _reply(outcome):
    kind = outcome[0]
    if kind != "returned":
        text = outcome[1] if kind == "raised" else ""
        return json.dumps({"kind": kind, "text": text}).encode() + b"\n"
    _, result, changed = outcome
    header = {"kind": "returned", "changed": changed}
    if result is None:
        return json.dumps({**header, "value": "none"}).encode() + b"\n"
    if isinstance(result, (str, bytes)):
        kind_of_text = type(result).__name__
        return json.dumps({**header, "value": "text", "type": kind_of_text}).encode() + b"\n"
    try:
        array = np.asarray(result)
        numeric = array.dtype.kind in "biufc"
    except Exception:  # whatever it is, it is not numbers
        numeric = False
    if not numeric:
        return json.dumps({"kind": "unsendable", "type": type(result).__name__}).encode() + b"\n"
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return json.dumps({**header, "value": "array"}).encode() + b"\n" + buffer.getvalue()


def serve():
    """The answers' process: run the kept code, report what it defines, then answer calls
    until the grader closes the pipe."""
    from ..exercises import feedback
    from ..infra.lifetime import PARENT, die_with_parent

    die_with_parent(os.environ.get(PARENT))
    requests = sys.stdin.buffer
    replies = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)  # whatever the submission prints goes to the log, not the replies
    sys.stdout = sys.stderr
    start = json.loads(_read(requests).decode())
    feedback.block_for_good(start["forbids"])  # before any of the submission's code runs
    code = start["code"]
    namespace = {"__name__": "__submission__"}
    notes = []
    for node in ast.parse(code).body:
        try:
            exec(compile(ast.Module([node], []), "<submission>", "exec"), namespace)
        except BaseException as error:  # the submission's code: a failed import is a note
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                notes.append(f"`{ast.unparse(node)[:60]}` failed: {type(error).__name__}: {error}")
    defined = sorted(name for name, value in namespace.items() if callable(value))
    _write(replies, json.dumps({"defined": defined, "notes": notes}).encode())
    while (request := _read(requests)) is not None:
        name, args = pickle.loads(request)  # from the grader: trusted
        outcome = feedback.outcome_of(namespace[name], args)
        try:
            reply = _reply(outcome)
        except Exception as error:  # a result numpy cannot write
            reply = json.dumps({"kind": "unsendable", "type": type(error).__name__}).encode()
        _write(replies, reply)
